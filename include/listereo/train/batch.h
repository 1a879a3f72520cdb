#pragma once
/// @file A batch of prepared training samples as network inputs and loss targets, built once per
/// step with the inference path's preprocessing (net/preprocessing.h), so training and the
/// Engine see identical tensors.

#include <vector>

#include <torch/torch.h>

#include "listereo/data/training_sample.h"

namespace listereo::train {

struct Batch {
  torch::Tensor left, right;       ///< [B, 3, H, W] RGB in [-1, 1]
  torch::Tensor sparse_inverted;   ///< [B, 1, H, W] D_max - d where the LiDAR input has a return, else 0
  torch::Tensor depth_target;      ///< [B, 1, H, W] [m], 0 = none: L_depth's target
  torch::Tensor focal_baseline;    ///< [B] f*B [px*m]
  std::size_t size() const { return left.defined() ? static_cast<std::size_t>(left.size(0)) : 0; }
  /// The same batch on `device` (a no-op copy on the CPU).
  Batch to(const torch::Device& device) const;
};

/// Stacks prepared samples (same size, e.g. crops) into one batch.
/// @param d_max [m] the model's inversion constant
/// @param supervised L_depth on the ground truth (each sample must have one) instead of the sparse input
/// @throws std::invalid_argument for an empty list, samples of different sizes, or a missing ground truth
Batch makeBatch(const std::vector<data::TrainingSample>& samples, float d_max, bool supervised);

}  // namespace listereo::train
