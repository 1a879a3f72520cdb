#pragma once
/// @file The PSP context module (Zhao et al. 2017) on the left features.

#include <vector>

#include <torch/torch.h>

#include "listereo/net/layers.h"

namespace listereo::net {

/// Average-pools the input to each bin grid (1x1, 2x2, 3x3, 6x6), projects each with a 1x1
/// convolution to in/len(bins) channels, upsamples back bilinearly, concatenates with the
/// input and fuses with a 3x3 convolution layer.
///
/// The 1x1 projections have a bias and LeakyReLU but no BatchNorm: a 1x1 pooled map at batch 1
/// gives BatchNorm a single value per channel, which it cannot normalise in training.
struct PyramidPoolingImpl : torch::nn::Module {
  PyramidPoolingImpl(int in, const std::vector<int>& bins, int out, float slope);
  /// @param x [B, in, h, w]; returns [B, out, h, w]
  torch::Tensor forward(const torch::Tensor& x);

  std::vector<int> bins;
  std::vector<ConvLayer> projections;
  ConvLayer fuse{nullptr};
};
TORCH_MODULE(PyramidPooling);

}  // namespace listereo::net
