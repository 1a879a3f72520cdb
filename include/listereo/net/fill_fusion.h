#pragma once
/// @file FillFusion (not in the paper; fill_fusion_channels > 0): a full-resolution stage that
/// chooses, pixel by pixel, between the network's upsampled disparity and two classical fills of
/// the LiDAR (lidar_fill.h), with weights a small convolutional net computes at half resolution from the
/// image, the three candidates and how far the pixel is from a return. Why: the network predicts at 1/4 and
/// blurs the edges that a fill keeps next to dense returns; with this stage the output is never
/// bound to that blur where the LiDAR is dense, and uses stereo between the rings (docs/network.md).

#include <torch/torch.h>

#include "listereo/net/layers.h"
#include "listereo/net/lidar_fill.h"

namespace listereo::net {

struct FillFusionOutput {
  torch::Tensor disparity;  ///< [B,1,H,W] [px] the weighted sum of the candidates
  torch::Tensor weights;    ///< [B,3,H,W] per pixel: network, mean fill, nearest fill; sum 1
};

struct FillFusionImpl : torch::nn::Module {
  /// @param width channels of the two hidden convolutions;  @param levels lidarFill's pyramid levels
  FillFusionImpl(int width, int levels, float max_disparity, float slope);

  /// @param network [B,1,H,W] the network's disparity [px];  @param image [B,3,H,W] the left image in [-1, 1]
  /// @param lidar_disparity [B,1,H,W] [px] at the returns, 0 elsewhere
  FillFusionOutput forward(const torch::Tensor& network, const torch::Tensor& image,
                           const torch::Tensor& lidar_disparity);

  ConvLayer conv1{nullptr}, conv2{nullptr}, logits{nullptr};
  int levels;
  float max_disparity;
};
TORCH_MODULE(FillFusion);

}  // namespace listereo::net
