#pragma once
/// @file DisparityRefinement (not in the paper; the lite model's): a residual correction of the
/// soft-argmax disparity at the output scale, from the decoder's features, that disparity and the
/// LiDAR at the same scale. Why: in the paper's layout the LiDAR enters only through its branch at
/// 1/8, and a small network then cannot reproduce its own input (docs/network.md); the lite model's
/// 4 px bins are also coarse where the disparity is a few pixels (40-80 m).

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// The LiDAR at 1/scale of the (padded) input.
struct LidarAtScale {
  torch::Tensor disparity;  ///< [B,1,h,w] mean f*B/d [px] of the returns in each cell, 0 where none
  torch::Tensor fraction;   ///< [B,1,h,w] share of the cell's pixels that hold a return, [0, 1]
};

/// @param sparse_inverted [B,1,H,W] D_max - d where there is a return, else 0 (H, W multiples of scale)
/// @param focal_baseline [B] f*B [px*m];  @param max_disparity the network's ceiling [px]
LidarAtScale lidarAtScale(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                          int scale, double max_disparity);

/// conv + BN + LeakyReLU twice, then a plain convolution to one channel, the correction in bins.
/// The last convolution starts at zero, so an untrained refinement returns the soft argmax.
struct DisparityRefinementImpl : torch::nn::Module {
  DisparityRefinementImpl(int feature_channels, int width, float max_disparity, float bin_spacing, float slope);
  /// @param features [B,C,h,w] decoder output;  @param disparity [B,1,h,w] soft argmax [px]
  /// @return disparity + correction, clamped to [0, max_disparity] [px]
  torch::Tensor forward(const torch::Tensor& features, const torch::Tensor& disparity, const LidarAtScale& lidar);

  ConvLayer conv1{nullptr}, conv2{nullptr}, correction{nullptr};
  float max_disparity, bin_spacing;
};
TORCH_MODULE(DisparityRefinement);

}  // namespace listereo::net
