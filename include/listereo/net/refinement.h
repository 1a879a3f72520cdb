#pragma once
/// @file DisparityRefinement (not in the paper; an option, off in the shipped configs): a residual
/// correction of the soft-argmax disparity at its own scale, from the decoder's features, the left
/// image and the LiDAR at that scale. Why: in the paper's layout the LiDAR reaches the output only
/// through its branch at 1/8, and the lite model, predicting at 1/4, does not reproduce its own
/// LiDAR input. What it gave in training: docs/network.md.

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// The LiDAR as disparity at 1/scale of its input.
struct LidarDisparity {
  torch::Tensor disparity;  ///< [B,1,h,w] mean f*B/d [px] of the returns in each cell (each clamped to the
                            ///< network's ceiling); 0 where none
  torch::Tensor fraction;   ///< [B,1,h,w] share of the cell's pixels that hold a return, [0, 1]
};

/// @param sparse_inverted [B,1,H,W] D_max - d where there is a return, else 0 (H, W multiples of scale)
/// @param focal_baseline [B] f*B [px*m];  @param max_disparity the network's ceiling [px]
LidarDisparity lidarDisparity(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                              double max_disparity, int scale);

/// conv + BN + LeakyReLU twice, then a plain 3x3 convolution to one channel: the correction, in bins. The last
/// convolution starts at zero, so an untrained refinement corrects nothing.
struct DisparityRefinementImpl : torch::nn::Module {
  DisparityRefinementImpl(int decoder_channels, int width, float max_disparity, float bin_spacing, float slope);
  /// @param features [B,C,h,w] decoder output;  @param disparity [B,1,h,w] soft argmax [px]
  /// @param image [B,3,h,w] the left image in [-1, 1] and @param lidar, both at the same scale
  /// @return [B,1,h,w] the correction to add to the soft argmax [px]
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& disparity, const torch::Tensor& image,
                        const LidarDisparity& lidar);

  ConvLayer conv1{nullptr}, conv2{nullptr}, correction{nullptr};
  float max_disparity, bin_spacing;
};
TORCH_MODULE(DisparityRefinement);

}  // namespace listereo::net
