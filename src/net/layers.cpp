#include "listereo/net/layers.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "listereo/net/profiler.h"

namespace listereo::net {
namespace F = torch::nn::functional;

namespace {

torch::nn::Conv2d makeConv(int in, int out, int kernel, int stride, bool bias) {
  return torch::nn::Conv2d(
      torch::nn::Conv2dOptions(in, out, kernel).stride(stride).padding(kernel / 2).bias(bias));
}

// MACs of a convolution from its output shape: every output value is in/groups * kh * kw products.
void countConv(const torch::nn::Conv2d& conv, const torch::Tensor& y) {
  if (!ForwardProfiler::active()) return;
  const auto& o = conv->options;
  const auto k = *o.kernel_size();
  addMacs(static_cast<double>(y.numel()) * (o.in_channels() / o.groups()) * k[0] * k[1]);
}

// In place (one allocation less per layer) on the fresh tensors it is applied to; autograd
// supports in-place LeakyReLU for slopes > 0 only.
torch::Tensor leakyRelu(const torch::Tensor& y, float slope) {
  return F::leaky_relu(y, F::LeakyReLUFuncOptions().negative_slope(slope).inplace(slope > 0.f));
}

}  // namespace

ConvLayerImpl::ConvLayerImpl(const ConvSpec& s) : spec(s) {
  if (s.in <= 0 || s.out <= 0 || s.kernel <= 0 || s.kernel % 2 == 0 || s.stride <= 0)
    throw std::invalid_argument("ConvLayer: channels, stride and an odd kernel size must be > 0");
  conv = register_module("conv", makeConv(s.in, s.out, s.kernel, s.stride, !s.batch_norm));
  if (s.batch_norm) bn = register_module("bn", torch::nn::BatchNorm2d(s.out));
}

torch::Tensor ConvLayerImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = conv->forward(x);
  countConv(conv, y);
  if (bn) y = bn->forward(y);
  if (spec.activation) y = leakyRelu(y, spec.slope);
  return y;
}

void ConvLayerImpl::foldBatchNorm() {
  if (!bn) return;
  torch::NoGradGuard no_grad;
  // y = gamma * (conv(x) - mean) / sqrt(var + eps) + beta = conv_{W*s}(x) + (beta - mean*s), s = gamma / sqrt(var + eps)
  const torch::Tensor scale = bn->weight / torch::sqrt(bn->running_var + bn->options.eps());
  torch::nn::Conv2d folded = makeConv(spec.in, spec.out, spec.kernel, spec.stride, /*bias=*/true);
  folded->weight.copy_(conv->weight * scale.view({-1, 1, 1, 1}));
  folded->bias.copy_(bn->bias - bn->running_mean * scale);
  folded->to(conv->weight.device());
  conv = replace_module("conv", folded);
  unregister_module("bn");
  bn = nullptr;
}

SparseConvImpl::SparseConvImpl(int in, int out, int k, int s, bool act, float sl)
    : kernel(k), stride(s), activation(act), slope(sl) {
  conv = register_module("conv", makeConv(in, out, k, s, /*bias=*/false));
  bias = register_parameter("bias", torch::zeros({out}));
}

std::pair<torch::Tensor, torch::Tensor> SparseConvImpl::forward(const torch::Tensor& x, const torch::Tensor& mask) {
  torch::Tensor y = conv->forward(x * mask);
  countConv(conv, y);
  // Number of valid inputs under each kernel position (zero padding counts as invalid).
  const auto pool = F::AvgPool2dFuncOptions(kernel).stride(stride).padding(kernel / 2).count_include_pad(true);
  const torch::Tensor count = F::avg_pool2d(mask, pool) * static_cast<double>(kernel * kernel);
  if (ForwardProfiler::active()) addMacs(static_cast<double>(count.numel()) * kernel * kernel);
  y = y / (count + 1e-8) + bias.view({1, -1, 1, 1});
  if (activation) y = leakyRelu(y, slope);
  const torch::Tensor out_mask =
      F::max_pool2d(mask, F::MaxPool2dFuncOptions(kernel).stride(stride).padding(kernel / 2));
  return {y, out_mask};
}

UnitLayout basicBlockLayout(int out) { return {{out, out}, {3, 3}}; }
UnitLayout bottleneckLayout(int out) { return {{out / 4, out / 4, out}, {1, 3, 1}}; }
UnitLayout threeDeepLayout(int out) { return {{out, out, out}, {3, 3, 3}}; }

namespace {

// Index of the convolution that carries the unit's stride: the first 3x3 (else the first).
std::size_t strideIndex(const UnitLayout& layout) {
  for (std::size_t i = 0; i < layout.kernels.size(); ++i)
    if (layout.kernels[i] == 3) return i;
  return 0;
}

void checkLayout(const UnitLayout& layout) {
  if (layout.widths.empty() || layout.widths.size() != layout.kernels.size())
    throw std::invalid_argument("residual unit: widths and kernels must be non-empty and of equal length");
}

}  // namespace

ResidualUnitImpl::ResidualUnitImpl(int in, const UnitLayout& layout, int stride, float sl) : slope(sl) {
  checkLayout(layout);
  const std::size_t strided = strideIndex(layout);
  int c = in;
  for (std::size_t i = 0; i < layout.widths.size(); ++i) {
    const bool last = i + 1 == layout.widths.size();
    convs->push_back(ConvLayer(ConvSpec{c, layout.widths[i], layout.kernels[i], i == strided ? stride : 1,
                                        /*batch_norm=*/true, /*activation=*/!last, slope}));
    c = layout.widths[i];
  }
  register_module("convs", convs);
  if (stride != 1 || in != c)
    shortcut = register_module("shortcut", ConvLayer(ConvSpec{in, c, 1, stride, true, false, slope}));
}

torch::Tensor ResidualUnitImpl::forward(const torch::Tensor& x) {
  torch::Tensor y = x;
  for (auto& m : *convs) y = m->as<ConvLayerImpl>()->forward(y);
  y = y + (shortcut ? shortcut->forward(x) : x);
  return leakyRelu(y, slope);
}

SparseResidualUnitImpl::SparseResidualUnitImpl(int in, const UnitLayout& layout, int stride, float sl) : slope(sl) {
  checkLayout(layout);
  const std::size_t strided = strideIndex(layout);
  int c = in;
  for (std::size_t i = 0; i < layout.widths.size(); ++i) {
    const bool last = i + 1 == layout.widths.size();
    convs.push_back(register_module(
        "conv" + std::to_string(i),
        SparseConv(c, layout.widths[i], layout.kernels[i], i == strided ? stride : 1, !last, slope)));
    c = layout.widths[i];
  }
  if (stride != 1 || in != c) shortcut = register_module("shortcut", SparseConv(in, c, 1, stride, false, slope));
}

std::pair<torch::Tensor, torch::Tensor> SparseResidualUnitImpl::forward(const torch::Tensor& x,
                                                                        const torch::Tensor& mask) {
  torch::Tensor y = x, m = mask;
  for (auto& conv : convs) std::tie(y, m) = conv->forward(y, m);
  torch::Tensor sy = x, sm = mask;
  if (shortcut) std::tie(sy, sm) = shortcut->forward(x, mask);
  y = leakyRelu(y + sy, slope);
  return {y, torch::max(m, sm)};
}

void truncatedNormal_(torch::Tensor& t, double std) {
  torch::NoGradGuard no_grad;
  // Inverse-CDF sampling: uniform in [Phi(-2), Phi(2)], mapped through sqrt(2)*erfinv(2u-1).
  const double lo = std::erf(-2.0 / std::sqrt(2.0)), hi = std::erf(2.0 / std::sqrt(2.0));
  t.uniform_(lo, hi).erfinv_().mul_(std * std::sqrt(2.0)).clamp_(-2.0 * std, 2.0 * std);
}

void initialiseWeights(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  for (const auto& m : module.modules(/*include_self=*/false)) {
    if (auto* conv = m->as<torch::nn::Conv2dImpl>()) {
      const double fan_in = static_cast<double>(conv->weight[0].numel());
      truncatedNormal_(conv->weight, std::sqrt(2.0 / fan_in));
      if (conv->bias.defined()) conv->bias.zero_();
    } else if (auto* bn = m->as<torch::nn::BatchNorm2dImpl>()) {
      bn->weight.fill_(1.0);
      bn->bias.zero_();
    } else if (auto* sparse = m->as<SparseConvImpl>()) {
      sparse->bias.zero_();
    }
  }
}

}  // namespace listereo::net
