#pragma once
/// @file The decoder: upsampling blocks (bilinear interpolation + convolution layer, no transposed
/// convolutions, which make checkerboards) with skips from the left image branch.

#include <vector>

#include <torch/torch.h>

#include "listereo/net/layers.h"
#include "listereo/net/model_config.h"

namespace listereo::net {

/// Skip inputs of the decoder, from the left image branch (and the LiDAR branch, with lidar_skip).
struct DecoderSkips {
  torch::Tensor quarter;  ///< 1/4 scale: stage 1 output
  torch::Tensor half;     ///< 1/2 scale: conv1 output
  torch::Tensor image;    ///< full scale: the normalised left image
  torch::Tensor lidar_quarter;  ///< 1/4 scale: the LiDAR branch's stage 1 output; undefined without lidar_skip
};

/// Optional x2 bilinear upsampling, concatenation of a skip, then conv + BN + LeakyReLU.
struct UpsamplingBlockImpl : torch::nn::Module {
  UpsamplingBlockImpl(int in, int skip_channels, int out, bool upsample, float slope);
  /// @param skip undefined when skip_channels == 0
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& skip);

  bool upsample;
  int skip_channels;
  ConvLayer conv{nullptr};
};
TORCH_MODULE(UpsamplingBlock);

/// `upsampling_blocks` blocks from 1/feature_stride to 1/output_stride: each block doubles the
/// resolution until the output scale is reached, later ones refine there. The first block to
/// reach 1/4, 1/2 and 1 takes that scale's skip. Paper: 1/8 -> 1/4 -> 1/2 -> 1, then a refinement.
struct DecoderImpl : torch::nn::Module {
  DecoderImpl(const ModelConfig& config, int in_channels);
  /// @param x [B, in_channels, H/8, W/8]; returns [B, decoder_channels.back(), H/s, W/s], s = output_stride
  torch::Tensor forward(const torch::Tensor& x, const DecoderSkips& skips);

  std::vector<UpsamplingBlock> blocks;
  std::vector<int> skip_scale;  ///< per block: the scale whose skip it takes, or 0
};
TORCH_MODULE(Decoder);

}  // namespace listereo::net
