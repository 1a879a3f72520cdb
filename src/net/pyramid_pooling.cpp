#include "listereo/net/pyramid_pooling.h"

#include <algorithm>
#include <string>

namespace listereo::net {
namespace F = torch::nn::functional;

PyramidPoolingImpl::PyramidPoolingImpl(int in, const std::vector<int>& b, int out, float slope) : bins(b) {
  const int per_bin = std::max(1, in / static_cast<int>(bins.size()));
  for (std::size_t i = 0; i < bins.size(); ++i)
    projections.push_back(register_module("bin" + std::to_string(bins[i]),
                                          ConvLayer(ConvSpec{in, per_bin, 1, 1, false, true, slope})));
  const int cat = in + per_bin * static_cast<int>(bins.size());
  fuse = register_module("fuse", ConvLayer(ConvSpec{cat, out, 3, 1, true, true, slope}));
}

torch::Tensor PyramidPoolingImpl::forward(const torch::Tensor& x) {
  const std::vector<int64_t> size{x.size(2), x.size(3)};
  std::vector<torch::Tensor> parts{x};
  for (std::size_t i = 0; i < bins.size(); ++i) {
    const torch::Tensor pooled = F::adaptive_avg_pool2d(x, F::AdaptiveAvgPool2dFuncOptions(bins[i]));
    parts.push_back(F::interpolate(projections[i]->forward(pooled),
                                   F::InterpolateFuncOptions().size(size).mode(torch::kBilinear).align_corners(false)));
  }
  return fuse->forward(torch::cat(parts, 1));
}

}  // namespace listereo::net
