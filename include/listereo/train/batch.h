#pragma once
/// @file A batch of prepared training samples as network inputs and loss targets, built once per
/// step with the inference path's preprocessing (net/preprocessing.h), so training and the
/// Engine see identical tensors.

#include <cstddef>
#include <vector>

#include <torch/torch.h>

#include "listereo/data/training_sample.h"

namespace listereo::train {

struct TrainConfig;

struct Batch {
  torch::Tensor left, right;       ///< [B, 3, H, W] RGB in [-1, 1]
  torch::Tensor sparse_inverted;   ///< [B, 1, H, W] D_max - d where the LiDAR input has a return, else 0
  torch::Tensor depth_target;      ///< [B, 1, H, W] [m] in (0, D_max], 0 = none: L_depth's target
  torch::Tensor focal_baseline;    ///< [B] f*B [px*m]
  /// [B, 1, H, W] 1 where the target says there is no surface (sky: +Inf in a sample's ground truth), else 0
  torch::Tensor no_surface;
  std::size_t size() const { return left.defined() ? static_cast<std::size_t>(left.size(0)) : 0; }
  /// The same batch on `device` (a no-op copy on the CPU).
  Batch to(const torch::Device& device) const;
};

/// L_depth's target per sample.
enum class Supervision {
  kSelf,         ///< the sample's sparse_target, else its LiDAR input (self-supervised, the paper)
  kGroundTruth,  ///< the ground truth; each sample must have one (supervised)
  kMixed,        ///< the ground truth where a sample has one, else as kSelf (synthetic + real batches)
};
// A sample without returns and without ground truth (a real stereo pair, a frame without LiDAR) has an
// all-zero target under kSelf and kMixed: it adds nothing to L_depth (net/losses.h: no valid pixel, no
// error), only to the photometric and smoothness terms. Under kGroundTruth it is refused.

/// Stacks prepared samples (same size, e.g. crops) into one batch. Targets beyond d_max are
/// dropped: the input inversion drops such returns and the network's depth is at most d_max, so
/// they would be errors it can never reduce.
/// @param d_max [m] the model's inversion constant
/// @throws std::invalid_argument for an empty list, samples of different sizes, or a ground truth
///         missing under Supervision::kGroundTruth
Batch makeBatch(const std::vector<data::TrainingSample>& samples, float d_max, Supervision supervision);

/// L_depth's target under a configuration: the ground truth (gt_topic set), that mixed with
/// self-supervised bags, or the samples' own LiDAR (the paper).
Supervision supervisionOf(const TrainConfig& config);

/// A stored sample as one training input under `config`: its hold-out, crop, LoS and augmentation
/// (data/sampling.h, data/augmentation.h), their randomness from (config.seed, epoch, index) alone,
/// so that a resumed run, every rank and the adapter draw the same crops and pixels.
data::TrainingSample prepareSample(const data::TrainingSample& stored, const TrainConfig& config, int epoch,
                                   std::size_t index);

}  // namespace listereo::train
