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
  // Only a tensor that is not NCHW-contiguous is reordered: a [B,C,1,1] (or [B,1,h,w]) tensor is
  // contiguous in both layouts and reports ChannelsLast after .contiguous(), so testing the suggested
  // format alone would recurse without end on images of 8x8 px or less.
  if (!left.is_contiguous() || !right.is_contiguous()) {
    // NCHW inside: the mean over C of NHWC features is a strided reduction per pixel, 5x slower here (vm2,
    // net_forward_lite_1242x375_t1_nhwc) than over whole planes; the features and the volume are small
    // (32 and 25 channels at 1/8), so the two reorders cost less. The volume goes back to the input's layout for the concatenation.
    return forward(left.contiguous(), right.contiguous()).contiguous(left.suggest_memory_format());
  }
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
  return torch::stack(planes, 1);
}

}  // namespace listereo::net
