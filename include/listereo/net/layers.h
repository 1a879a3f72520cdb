#pragma once
/// @file The building blocks: the paper's "convolution layer" (conv + BN + LeakyReLU, or a plain
/// conv), sparsity-invariant convolution, residual units, and truncated-normal initialisation.

#include <utility>
#include <vector>

#include <torch/torch.h>

namespace listereo::net {

/// One convolution layer. The paper's default is conv + BatchNorm + LeakyReLU; the output layers
/// of the branches and of the network are plain convolutions (batch_norm = activation = false).
struct ConvSpec {
  int in = 0, out = 0;
  int kernel = 3;
  int stride = 1;
  bool batch_norm = true;  ///< the conv has a bias only without BatchNorm (BN's shift replaces it)
  bool activation = true;  ///< LeakyReLU
  float slope = 0.2f;      ///< LeakyReLU negative slope
};

struct ConvLayerImpl : torch::nn::Module {
  explicit ConvLayerImpl(const ConvSpec& spec);
  torch::Tensor forward(const torch::Tensor& x);
  /// Folds the BatchNorm's running statistics and affine into the convolution's weight and a bias
  /// (the same function in eval mode, one pass over the activations less); bn becomes null. For
  /// inference copies only: a folded layer no longer trains as the paper's and is not a checkpoint's layout.
  void foldBatchNorm();

  ConvSpec spec;
  torch::nn::Conv2d conv{nullptr};
  torch::nn::BatchNorm2d bn{nullptr};
};
TORCH_MODULE(ConvLayer);

/// Sparsity-invariant convolution (Uhrig et al. 2017): the convolution of x*mask divided by the
/// number of valid inputs under the kernel, plus a bias; the mask propagates by max-pooling.
/// No BatchNorm (the paper's ablation removes it).
struct SparseConvImpl : torch::nn::Module {
  SparseConvImpl(int in, int out, int kernel, int stride, bool activation, float slope);
  /// @param x [B,C,H,W]; @param mask [B,1,H,W] in {0,1}; returns (y, mask of y)
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x, const torch::Tensor& mask);

  int kernel, stride;
  bool activation;
  float slope;
  torch::nn::Conv2d conv{nullptr};
  torch::Tensor bias;
};
TORCH_MODULE(SparseConv);

/// Widths and kernel sizes of the convolutions of one residual unit; the stride sits on the
/// first 3x3 (as in torchvision's ResNet v1.5).
struct UnitLayout {
  std::vector<int> widths;
  std::vector<int> kernels;
};
/// ResNet-18 basic block {3,3}, ResNet-50 bottleneck {1,3,1} (middle width out/4), or the
/// fusion stage's three-deep block {3,3,3}.
UnitLayout basicBlockLayout(int out);
UnitLayout bottleneckLayout(int out);
UnitLayout threeDeepLayout(int out);

/// A residual unit: convolution layers (the last without activation), a shortcut (identity, or
/// 1x1 conv + BN where the shape changes), sum, LeakyReLU.
struct ResidualUnitImpl : torch::nn::Module {
  ResidualUnitImpl(int in, const UnitLayout& layout, int stride, float slope);
  torch::Tensor forward(const torch::Tensor& x);

  torch::nn::ModuleList convs;
  ConvLayer shortcut{nullptr};
  float slope;
};
TORCH_MODULE(ResidualUnit);

/// The same unit built from sparsity-invariant convolutions; masks of the two paths are merged by max.
struct SparseResidualUnitImpl : torch::nn::Module {
  SparseResidualUnitImpl(int in, const UnitLayout& layout, int stride, float slope);
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& x, const torch::Tensor& mask);

  std::vector<SparseConv> convs;
  SparseConv shortcut{nullptr};
  float slope;
};
TORCH_MODULE(SparseResidualUnit);

/// Fills `t` with N(0, std^2) samples truncated to +-2 std (TensorFlow's truncated_normal), in place.
void truncatedNormal_(torch::Tensor& t, double std);

/// Truncated-normal initialisation of every convolution below `module` (std = sqrt(2 / fan_in),
/// He et al.; biases 0) and BatchNorm to the identity (weight 1, bias 0).
void initialiseWeights(torch::nn::Module& module);

}  // namespace listereo::net
