#pragma once
/// @file ValidityHead (not in the paper; validity_channels > 0): per pixel, the probability that the published
/// depth is right, |error| < max(1 m, 5 % of the depth) (core/depth_tolerance.h), "no surface" (sky) being
/// wrong wherever a depth is given (#34). It reads what the network already has, at the distribution's scale
/// (1/output_stride: a sixteenth of the pixels for the lite model, a few ms on two cores): the decoder's
/// features, the distribution's depth spread, the image, the published disparity, the distance to the nearest
/// return and, with a fill fusion, its weights and how far its output moved from the network's. Its inputs are
/// detached: the head reads the network, it never steers its depth (so it can be fitted to a trained model
/// alone, TrainConfig::train_only_validity). Its logit is upsampled bilinearly to the input.

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// What the head reads, every map at the distribution's scale [B, C, h, w] (the padded input / output_stride).
struct ValidityInputs {
  torch::Tensor features;          ///< the decoder's output
  torch::Tensor spread_confidence; ///< [B,1] depthSpreadConfidence of the distribution, in (0, 1]
  torch::Tensor image;             ///< [B,3] the left image in [-1, 1], averaged over each cell
  torch::Tensor disparity;         ///< [B,1] the published disparity / the largest disparity, in [0, 1]
  torch::Tensor return_distance;   ///< [B,1] distance to the nearest return / 2^levels px, at most 1
  torch::Tensor fill_weights;      ///< [B,3] the fill fusion's weights; undefined without the stage
  torch::Tensor fill_shift;        ///< [B,1] |fused - network disparity| / the largest disparity; with the stage
};

struct ValidityHeadImpl : torch::nn::Module {
  /// @param features the decoder's width;  @param width the hidden width;  @param fill_fusion whether the
  /// model has a fill fusion (its weights and shift are then inputs)
  ValidityHeadImpl(int features, int width, bool fill_fusion, float slope);

  /// @return [B,1,h,w] the logit of P(the published depth is right)
  torch::Tensor forward(const ValidityInputs& in);

  ConvLayer mix{nullptr}, context{nullptr}, logit{nullptr};
  bool fill_fusion;
};
TORCH_MODULE(ValidityHead);

/// [B,1,h,w] [px] distance from each cell of a 1/stride grid to the nearest cell that holds a return of
/// `sparse_inverted` ([B,1,Hp,Wp], > 0 at a return; Hp, Wp multiples of stride), in full-resolution pixels;
/// `cap` where a sample has no return. On the CPU (OpenCV), returned on the input's device.
torch::Tensor returnDistance(const torch::Tensor& sparse_inverted, int stride, double cap);

}  // namespace listereo::net
