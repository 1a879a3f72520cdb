#pragma once
/// @file From the output distribution to disparity [px], depth [m] and confidence.

#include <torch/torch.h>

#include "listereo/net/model_config.h"

namespace listereo::net {

/// The disparity of each output channel [px]: k * binSpacing(), k = 0..disparity_bins-1. [K]
torch::Tensor disparityBins(const ModelConfig& config, const torch::Device& device = torch::kCPU);

/// Soft argmax (Kendall et al. 2017): sum_k p_k * d_k.
/// @param probabilities [B, K, h, w], summing to 1 over K;  @param bins [K] [px]
/// @return [B, 1, h, w] [px]
torch::Tensor softArgmax(const torch::Tensor& probabilities, const torch::Tensor& bins);

/// depth [m] = f*B / disparity, with the disparity clamped below at f*B / d_max so that depth
/// stays finite and at most d_max (as the input inversion assumes).
/// @param disparity [B, 1, H, W] [px];  @param focal_baseline [B] f*B [px*m] per sample
torch::Tensor disparityToDepth(const torch::Tensor& disparity, const torch::Tensor& focal_baseline, double d_max);

/// [m] the depth spread at which depthSpreadConfidence is 1/2.
constexpr double kConfidenceSpread = 1.0;

/// The published confidence: c = 1 / (1 + sigma_z / kConfidenceSpread), in (0, 1], from the spread
/// sigma_z [m] (standard deviation) of the depth the output distribution puts on its bins,
/// z_k = f*B / max(d_k, f*B / d_max). 1 for one depth, 1/2 at 1 m, towards 0 for a wide or multi-modal
/// distribution. In metres, not pixels or bins: a bin (4 px for the lite model) is centimetres near
/// the car and tens of metres far away, so the mass near the soft argmax (the earlier confidence) is
/// highest far away, where the error is largest; the spread in metres ranks the error
/// (test_eval_confidence_synthetic: the MAE falls over its quartiles).
/// @param probabilities [B, K, h, w];  @param bins [K] [px];  @param focal_baseline [B] f*B [px*m]
/// @return [B, 1, h, w]
torch::Tensor depthSpreadConfidence(const torch::Tensor& probabilities, const torch::Tensor& bins,
                                    const torch::Tensor& focal_baseline, double d_max);

/// IP-Basic inversion of a sparse depth tensor: D_max - min(d, D_max) where d > 0, 0 elsewhere.
/// @param depth [B, 1, H, W] [m], 0 = no measurement
torch::Tensor invertSparseDepth(const torch::Tensor& depth, double d_max);

}  // namespace listereo::net
