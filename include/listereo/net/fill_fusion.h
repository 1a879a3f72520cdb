#pragma once
/// @file FillFusion (not in the paper; fill_fusion_channels > 0): a full-resolution stage that
/// chooses, pixel by pixel, between the network's upsampled disparity and two classical fills of
/// the LiDAR (lidar_fill.h: nearest fill and IP-Basic), with weights a small convolutional net computes at half
/// resolution from the image, the three candidates and how far the pixel is from a return. Why: the network predicts at 1/4 and
/// blurs the edges that a fill keeps next to dense returns; with this stage the output is never
/// bound to that blur where the LiDAR is dense, and uses stereo between the rings (docs/network.md).

#include <string>
#include <vector>

#include <torch/torch.h>

#include "listereo/net/layers.h"
#include "listereo/net/lidar_fill.h"

namespace listereo::net {

/// The candidates in the order of FillFusionOutput::weights' channels: "network", "nearest", "ip_basic".
const std::vector<std::string>& fillFusionCandidates();

struct FillFusionOutput {
  torch::Tensor disparity;  ///< [B,1,H,W] [px] the weighted sum of the candidates
  torch::Tensor weights;    ///< [B,3,H,W] per pixel: network, nearest fill, IP-Basic; sum 1
};

struct FillFusionImpl : torch::nn::Module {
  /// @param width channels of the two hidden convolutions
  /// @param levels the distance to a return [px] the stage tells apart saturates at 2^levels
  /// @param d_max [m] the network's D_max (the sparse input's inversion)
  FillFusionImpl(int width, int levels, float max_disparity, float d_max, float slope);

  /// @param network [B,1,H,W] the network's disparity [px];  @param image [B,3,H,W] the left image in [-1, 1]
  /// @param sparse_inverted [B,1,H,W] the network's sparse input (D_max - d at the returns, 0 elsewhere)
  /// @param focal_baseline [B] f*B [px*m]
  FillFusionOutput forward(const torch::Tensor& network, const torch::Tensor& image,
                           const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline);

  ConvLayer conv1{nullptr}, conv2{nullptr}, logits{nullptr};
  int levels;
  float max_disparity, d_max;
};
TORCH_MODULE(FillFusion);

}  // namespace listereo::net
