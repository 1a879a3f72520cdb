#pragma once
/// @file DisparityRefinement (not in the paper; the lite model's): a residual correction, at full
/// resolution, of the upsampled soft-argmax disparity, from the left image, the LiDAR at full
/// resolution and a projection of the decoder's features. Why: in the paper's layout the LiDAR
/// reaches the output only through its branch at 1/8, and the lite model predicts at 1/4; a small
/// network then reproduces neither its own LiDAR input nor depth edges (docs/network.md).

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// The LiDAR as disparity, at the resolution of its input.
struct LidarDisparity {
  torch::Tensor disparity;  ///< [B,1,H,W] f*B/d [px], clamped to the network's ceiling; 0 where no return
  torch::Tensor mask;       ///< [B,1,H,W] 1 where there is a return
};

/// @param sparse_inverted [B,1,H,W] D_max - d where there is a return, else 0
/// @param focal_baseline [B] f*B [px*m];  @param max_disparity the network's ceiling [px]
LidarDisparity lidarDisparity(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                              double max_disparity);

/// A 1x1 projection of the decoder features (upsampled), then conv + BN + LeakyReLU twice at full
/// resolution and a plain 3x3 convolution to one channel: the correction, in bins. The last
/// convolution starts at zero, so an untrained refinement returns the upsampled soft argmax.
struct DisparityRefinementImpl : torch::nn::Module {
  DisparityRefinementImpl(int decoder_channels, int width, float max_disparity, float bin_spacing, float slope);
  /// @param features [B,C,h,w] decoder output;  @param disparity [B,1,h,w] soft argmax [px]
  /// @param image [B,3,H,W] the left image in [-1, 1], H = h*s, W = w*s
  /// @return [B,1,H,W] upsampled disparity + correction, clamped to [0, max_disparity] [px]
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& disparity, const torch::Tensor& image,
                        const LidarDisparity& lidar);

  static constexpr int kContextChannels = 8;  ///< width of the features' projection
  ConvLayer context{nullptr}, conv1{nullptr}, conv2{nullptr}, correction{nullptr};
  float max_disparity, bin_spacing;
};
TORCH_MODULE(DisparityRefinement);

}  // namespace listereo::net
