#pragma once
/// @file One optimisation step of LiStereo: forward pass, the weighted losses, backward pass,
/// gradient averaging over the data-parallel ranks, Adam update at the scheduled rate.

#include <torch/torch.h>

#include "listereo/net/listereo_net.h"
#include "listereo/net/losses.h"
#include "listereo/train/batch.h"
#include "listereo/train/data_parallel.h"
#include "listereo/train/train_config.h"

namespace listereo::train {

/// Loss terms of one step (means over all ranks' batches) and whether any rank asked to stop.
struct StepLosses {
  double total = 0, depth = 0, photometric = 0, smooth = 0;
  double validity = 0;  ///< the validity head's loss (0 without a head)
  bool stop = false;
};

/// The loss weights of a configuration (gamma_supervised in supervised mode).
net::LossWeights lossWeights(const TrainConfig& config);

class TrainingStep {
 public:
  /// Adam over all parameters of `model` with the configuration's betas, eps and weight decay.
  /// `parallel` must outlive this object.
  /// @throws std::invalid_argument for train_only_validity on a model without a validity head
  TrainingStep(net::LiStereoNet model, const TrainConfig& config, DataParallel& parallel);

  /// Zeroes the gradients, runs forward and backward on `batch` (already on the model's device)
  /// and averages the gradients over the ranks. The model must be in train mode.
  /// Where the network's disparity is not finite (diverged weights) no gradient is computed and the
  /// losses are NaN.
  /// @param stop_requested this rank's stop request, shared with all ranks in the same all-reduce
  StepLosses computeGradients(const Batch& batch, bool stop_requested = false);

  /// Adam update with learning rate `lr` (the schedule is the caller's).
  void apply(double lr);

  net::LiStereoNet& model() { return model_; }
  torch::optim::Adam& optimizer() { return optimizer_; }
  /// Whether the forward runs under bfloat16 autocast (TrainConfig::precision resolved for this CPU).
  bool mixedPrecision() const { return mixed_precision_; }

 private:
  net::LiStereoNet model_;
  net::LossWeights weights_;        ///< the network's output (the paper's L_depth: L1)
  net::LossWeights fused_weights_;  ///< a fill fusion's output (fusion_depth_loss)
  DataParallel& parallel_;
  torch::optim::Adam optimizer_;
  bool channels_last_ = true;
  bool mixed_precision_ = false;
  double validity_weight_ = 0, validity_sky_weight_ = 1;  ///< TrainConfig's; weight 0 without a head
  bool only_validity_ = false;                            ///< TrainConfig::train_only_validity
};

}  // namespace listereo::train
