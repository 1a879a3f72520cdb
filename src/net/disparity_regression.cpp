#include "listereo/net/disparity_regression.h"

#include "listereo/net/profiler.h"

namespace listereo::net {

torch::Tensor disparityBins(const ModelConfig& c, const torch::Device& device) {
  return torch::arange(c.disparity_bins, torch::TensorOptions().dtype(torch::kFloat32).device(device)) *
         c.binSpacing();
}

torch::Tensor softArgmax(const torch::Tensor& probabilities, const torch::Tensor& bins) {
  if (ForwardProfiler::active()) addMacs(static_cast<double>(probabilities.numel()));
  return (probabilities * bins.view({1, -1, 1, 1})).sum(1, /*keepdim=*/true);
}

torch::Tensor disparityToDepth(const torch::Tensor& disparity, const torch::Tensor& focal_baseline, double d_max) {
  const torch::Tensor fb = focal_baseline.to(disparity.options()).view({-1, 1, 1, 1});
  return fb / torch::max(disparity, fb / d_max);
}

torch::Tensor depthSpreadConfidence(const torch::Tensor& probabilities, const torch::Tensor& bins,
                                    const torch::Tensor& focal_baseline, double d_max) {
  const torch::Tensor fb = focal_baseline.to(probabilities.options()).view({-1, 1, 1, 1});
  const torch::Tensor z = fb / torch::max(bins.to(probabilities.options()).view({1, -1, 1, 1}), fb / d_max);  // [m]
  const torch::Tensor mean = (probabilities * z).sum(1, /*keepdim=*/true);
  const torch::Tensor spread = (probabilities * (z - mean).square()).sum(1, /*keepdim=*/true).clamp_min(0).sqrt();
  return 1.0 / (1.0 + spread / kConfidenceSpread);
}

torch::Tensor invertSparseDepth(const torch::Tensor& depth, double d_max) {
  return torch::where(depth > 0, d_max - depth.clamp_max(d_max), torch::zeros_like(depth));
}

}  // namespace listereo::net
