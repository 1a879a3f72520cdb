#pragma once
/// @file Self-supervised adaptation: fine-tunes a trained network on a vehicle's own frames with
/// the training loss (L_depth on the frames' own LiDAR, photometric, smoothness) and the trainer's
/// step and batches (training_step.h, batch.h), guarded against divergence.
///
/// The guard: a fixed probe (a few of the frames, cropped once, no augmentation) is scored every
/// `check_every` steps with the L1 [m] of the network's depth (no LiDAR anchoring) on the probe's own
/// LiDAR returns. When that grows past `divergence_ratio` times the starting weights' value, or a loss
/// is not finite, the adapter puts back the best weights it has seen (the starting ones at worst),
/// stops and says why. Needs no ground truth, so it runs on any recording.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <torch/torch.h>

#include "listereo/data/training_sample.h"
#include "listereo/eval/depth_method.h"
#include "listereo/net/listereo_net.h"
#include "listereo/train/train_config.h"
#include "listereo/train/training_step.h"

namespace listereo::train {

/// The frames to adapt on, read one at a time (a bag's sample cache, or frames held in memory).
struct AdaptationData {
  std::size_t size = 0;
  std::function<data::TrainingSample(std::size_t)> read;
  std::string description;  ///< stored in the adapted file's metadata ("drive.bag (120 frames)")

  static AdaptationData inMemory(std::vector<data::TrainingSample> samples, std::string description);
};

/// An adaptation sample from what an evaluated method is given (the pair, its LiDAR input after
/// the hold-out, the rig) and nothing else: a frame's ground truth and held-out returns cannot reach
/// the adapter through it. The images and the depth are copied (a reader may reuse its buffers).
data::TrainingSample adaptationSample(const eval::MethodInput& input);

/// `base` (its topics, projection and sync) with the fine-tuning settings: the paper's loss (alpha,
/// beta, gamma 1 / 0.5 / 0.01) and Adam betas, batch 2 of the paper's 1024x256 bottom crops, LoS 1,
/// learning rate 5e-5 (the paper's rate after its schedule halves 1e-4: the network is already
/// trained, and a batch of 2 instead of 10 gives noisier gradients, which the smaller step offsets),
/// self-supervised, no hold-out, no augmentation (the frames are the ones the network will see).
/// A model with a fill fusion is adapted as fillFusionAdaptation says.
TrainConfig adaptationConfig(TrainConfig base = {});

/// `config` for a model with a fill fusion: at an input return the fused output is the nearest fill's, so the
/// input returns alone teach the stage only to trust that fill. The stage therefore keeps the weights it learnt
/// on dense ground truth (freeze_fill_fusion) and the network below it adapts. Every second sample withholds every
/// second ring of the input (aug_ring_keep [1, 2]) and L_depth scores the whole input (depth_target scan), with
/// the fused output's L_depth as RMSE (fusion_depth_loss), as the shipped model was trained. Still only the
/// frames' input: a return held out by an evaluation never reaches it.
TrainConfig fillFusionAdaptation(TrainConfig config);

/// The guard's verdict after `step`: why the weights diverged (`l1_m`, the L1 [m] on the frames' own
/// LiDAR returns, is not finite or exceeds `ratio` x the starting weights' `start_l1_m`), or nullopt when
/// they did not. One wording for listereo_adapt and the node's online adapter.
std::optional<std::string> divergence(std::int64_t step, double l1_m, double start_l1_m, double ratio);

struct AdaptationOptions {
  TrainConfig train = adaptationConfig();  ///< loss, Adam, batch, crop (clamped to the images), precision, threads
  std::int64_t steps = 100;       ///< optimiser steps; 0 = until max_seconds
  double max_seconds = 0;         ///< [s] wall-clock budget, probe checks included; 0 = none
  int check_every = 10;           ///< steps between divergence checks (and one after the last step)
  double divergence_ratio = 1.5;  ///< revert when the probe's L1 exceeds this times the starting weights'
  int probe_samples = 2;          ///< frames in the probe (evenly spaced over the data)
  /// Training keys the user set (listereo_adapt --set, listereo_eval --adapt-set): applied last, over `train`
  /// and fillFusionAdaptation's choices.
  std::vector<std::pair<std::string, std::string>> overrides;
};

struct AdaptationOutcome {
  std::int64_t steps = 0;      ///< optimiser steps taken
  std::int64_t kept_step = 0;  ///< the step whose weights the model holds at the end (0 = the starting ones)
  double seconds = 0;          ///< [s] wall clock of the steps and checks
  double start_l1_m = 0;       ///< [m] the probe's L1 with the starting weights
  double final_l1_m = 0;       ///< [m] ... with the weights kept
  bool reverted = false;       ///< the guard put earlier weights back
  std::string reason;          ///< why (empty when not reverted)
  double secondsPerStep() const { return steps > 0 ? seconds / static_cast<double>(steps) : 0; }
};

class Adapter {
 public:
  /// `model` (on the CPU or options.train.device) is fine-tuned in place: keep a copy for the
  /// starting weights. Its BatchNorm statistics stay as trained (a batch of 2 crops of one scene
  /// would replace them with that scene's); their affine weights adapt like every parameter.
  /// @throws std::invalid_argument for no data or bad options
  Adapter(net::LiStereoNet model, AdaptationData data, AdaptationOptions options, std::ostream& log);
  ~Adapter();

  /// Runs the steps (or the time budget) unless `stop_requested` returns true between steps.
  AdaptationOutcome run(const std::function<bool()>& stop_requested = {});

  /// The probe's L1 [m]: the network's depth (eval mode, no anchoring) against the probe's own returns.
  double probeError();
  /// One optimiser step on `frame` alone (cropped as the options say; `index` seeds the crop like a
  /// sample's index), e.g. a frame a node just received. No guard: the caller checks (errorOn).
  StepLosses step(const data::TrainingSample& frame, std::int64_t index);
  /// The L1 [m] as probeError() on `frame`'s probe crop, of the adapted network or of `other` (a
  /// network of the same config on the same device, e.g. the starting weights).
  double errorOn(const data::TrainingSample& frame);
  double errorOn(const data::TrainingSample& frame, net::LiStereoNet& other);
  net::LiStereoNet& model();
  const AdaptationOptions& options() const { return options_; }

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
  AdaptationOptions options_;  ///< with the crop and batch as clamped to the data
  std::ostream& log_;
};

/// @throws std::invalid_argument when `out` is `init` or the same file through a link: adapted
///         weights never overwrite the weights they started from (the shipped model).
void refuseOverwritingTheStartingWeights(const std::string& init, const std::string& out);

/// Loads the network of `init` (a checkpoint or a weights-only file) onto `device`, adapts it on
/// `data` and writes it to `out` with net::saveWeights (atomically: a failed write leaves a previous
/// `out` as it was). The metadata's first line says what was done ("adapted from ... on ...: N steps,
/// ... s/step, L1 ... -> ... m"), followed by `init`'s own.
/// @throws std::invalid_argument when `out` is `init` (the starting weights are never overwritten),
///         net::CheckpointError when `init` cannot be read or `out` not written
AdaptationOutcome adaptCheckpoint(const std::string& init, const std::string& out, AdaptationData data,
                                  const AdaptationOptions& options, const std::string& device, std::ostream& log,
                                  const std::function<bool()>& stop_requested = {});

}  // namespace listereo::train
