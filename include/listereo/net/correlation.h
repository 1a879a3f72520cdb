#pragma once
/// @file FlowNet-style horizontal correlation of left and right features: the cost volume.

#include <torch/torch.h>

namespace listereo::net {

/// For every left feature pixel (x, y) and displacement d = 0..max_displacement, the mean over
/// channels of left(x, y) * right(x - d, y); 0 where x - d falls outside the right features.
/// A left point at x appears at x - d in the right image, so d is the disparity at feature scale.
struct CorrelationLayerImpl : torch::nn::Module {
  explicit CorrelationLayerImpl(int max_displacement);
  /// @param left, right [B, C, h, w]; returns [B, max_displacement + 1, h, w]
  torch::Tensor forward(const torch::Tensor& left, const torch::Tensor& right);

  int max_displacement;
};
TORCH_MODULE(CorrelationLayer);

}  // namespace listereo::net
