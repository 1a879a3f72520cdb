#include "listereo/net/correlation.h"

#include <stdexcept>
#include <vector>

#include "listereo/net/profiler.h"

namespace listereo::net {
namespace F = torch::nn::functional;

CorrelationLayerImpl::CorrelationLayerImpl(int d) : max_displacement(d) {
  if (d < 0) throw std::invalid_argument("CorrelationLayer: max_displacement must be >= 0");
}

torch::Tensor CorrelationLayerImpl::forward(const torch::Tensor& left, const torch::Tensor& right) {
  if (left.dim() != 4 || left.sizes() != right.sizes())
    throw std::invalid_argument("CorrelationLayer: left and right must be [B,C,h,w] of the same shape");
  const int64_t w = left.size(3);
  // Zero columns on the left of the right features: shifting by d is then one slice.
  const torch::Tensor padded = F::pad(right, F::PadFuncOptions({max_displacement, 0, 0, 0}));
  std::vector<torch::Tensor> planes;
  planes.reserve(max_displacement + 1);
  for (int d = 0; d <= max_displacement; ++d) {
    const torch::Tensor shifted = padded.narrow(3, max_displacement - d, w);  // right(x - d)
    planes.push_back((left * shifted).mean(1));
  }
  if (ForwardProfiler::active()) addMacs(static_cast<double>(left.numel()) * (max_displacement + 1));
  // Channels-last features give a channels-last cost volume ([B, h, w, D] seen as [B, D, h, w]), so the
  // concatenation after it stays NHWC; the mean over C is then over the innermost, contiguous dimension.
  if (left.suggest_memory_format() == torch::MemoryFormat::ChannelsLast)
    return torch::stack(planes, 3).permute({0, 3, 1, 2});
  return torch::stack(planes, 1);
}

}  // namespace listereo::net
