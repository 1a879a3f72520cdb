#pragma once
/// @file ConvexUpsampling (not in the paper; an option, see docs/network.md): brings the disparity from the
/// distribution's scale to the input's with learned weights, each full-resolution pixel a convex combination
/// of the 3x3 coarse cells around its own (the upsampling of Teed & Deng, RAFT, 2020). Why: bilinear
/// upsampling averages foreground and background disparities across a depth edge, the largest part of the
/// lite model's error at 1/4 (listereo_bench net_lowres_cost_*); convex weights can take one side.

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// conv + BN + LeakyReLU on the decoder's features and the left image (its scale x scale pixels of each
/// cell as channels), then a 1x1 convolution to 9 weights per full-resolution pixel, softmax over the 9.
struct ConvexUpsamplingImpl : torch::nn::Module {
  ConvexUpsamplingImpl(int feature_channels, int width, int scale, float slope);

  /// @param features [B,C,h,w] decoder output;  @param image [B,3,h*scale,w*scale] left image in [-1, 1]
  /// @param disparity [B,1,h,w] [px];  @return [B,1,h*scale,w*scale] [px], within the 3x3 cells' range
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& image, const torch::Tensor& disparity);

  /// Sets the weights so that the output is bilinear upsampling (align_corners false, edges replicated), up to
  /// a 0.1 % leak to the cells bilinear does not use: a fresh model starts where the bilinear one starts.
  void startAsBilinear();

  ConvLayer hidden{nullptr}, weights{nullptr};
  int scale;
};
TORCH_MODULE(ConvexUpsampling);

}  // namespace listereo::net
