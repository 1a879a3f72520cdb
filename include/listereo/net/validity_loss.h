#pragma once
/// @file The validity head's label and loss (net/validity_head.h; #34): binary cross-entropy against
/// "the depth is right", |depth - truth| < max(1 m, 5 % of the truth) (core/depth_tolerance.h), on frames
/// with a target; "no surface" (sky) is a negative wherever a depth is given (the network always gives one).

#include <torch/torch.h>

namespace listereo::net {

struct ValidityTarget {
  torch::Tensor label;   ///< [B,1,H,W] 1 = right, 0 = wrong or no surface
  torch::Tensor weight;  ///< [B,1,H,W] 0 where there is no label (no target, no sky), 1 on a surface, sky_weight on sky
};

/// @param depth [B,1,H,W] [m] the depth the head judges (the network's output);  @param target [B,1,H,W] [m],
/// 0 = none;  @param no_surface [B,1,H,W] non-zero where there is no surface (may be undefined: none)
/// @param sky_weight how many surface pixels one sky pixel counts as (1: a plain, calibrated mean)
ValidityTarget validityTarget(const torch::Tensor& depth, const torch::Tensor& target, const torch::Tensor& no_surface,
                              double sky_weight = 1.0);

/// The weighted mean of the binary cross-entropy of `logit` ([B,1,H,W]) against the label; 0 (with a gradient
/// path) where no pixel has a label.
torch::Tensor validityLoss(const torch::Tensor& logit, const ValidityTarget& target);

}  // namespace listereo::net
