#pragma once
/// @file The image branch (Siamese, shared by the left and right image) and the LiDAR branch:
/// a ResNet cut at 1/8 (conv1 /2, max-pool /2, stage 1 at 1/4, stage 2 /2 at 1/8) and a plain
/// output convolution.

#include <torch/torch.h>

#include "listereo/net/layers.h"
#include "listereo/net/model_config.h"

namespace listereo::net {

/// Features of one branch; the decoder takes the 1/2 and 1/4 ones of the left image as skips.
struct BranchFeatures {
  torch::Tensor half;      ///< [B, stem_channels, H/2, W/2] after conv1
  torch::Tensor quarter;   ///< [B, stage_channels[0], H/4, W/4] after stage 1
  torch::Tensor features;  ///< [B, feature_channels, H/8, W/8] the branch output (plain conv)
};

/// The residual layout of `config.backbone` for a unit of output width `out`.
UnitLayout backboneUnit(const ModelConfig& config, int out);

/// Image branch (in_channels 3, first kernel 7) or regular LiDAR branch (1, 5).
struct FeatureBranchImpl : torch::nn::Module {
  FeatureBranchImpl(const ModelConfig& config, int in_channels, int first_kernel);
  /// @param x [B, in_channels, H, W], H and W multiples of 8
  BranchFeatures forward(const torch::Tensor& x);

  ConvLayer stem{nullptr};
  torch::nn::Sequential stage1, stage2;
  ConvLayer output{nullptr};
};
TORCH_MODULE(FeatureBranch);

/// The LiDAR branch of the sparsity-invariant variant: the same layout (first kernel 5) with
/// sparsity-invariant convolutions and no BatchNorm. Validity = inverted depth > 0.
struct SparseFeatureBranchImpl : torch::nn::Module {
  explicit SparseFeatureBranchImpl(const ModelConfig& config);
  /// @param x [B, 1, H, W] inverted sparse depth, 0 = no measurement; returns [B, feature_channels, H/8, W/8]
  torch::Tensor forward(const torch::Tensor& x);

  SparseConv stem{nullptr};
  std::vector<SparseResidualUnit> units;
  SparseConv output{nullptr};
};
TORCH_MODULE(SparseFeatureBranch);

}  // namespace listereo::net
