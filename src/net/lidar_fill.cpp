#include "listereo/net/lidar_fill.h"

#include <stdexcept>

namespace listereo::net {
namespace F = torch::nn::functional;

LidarFill lidarFill(const torch::Tensor& lidar_disparity, int levels) {
  if (!lidar_disparity.defined() || lidar_disparity.dim() != 4 || lidar_disparity.size(1) != 1)
    throw std::invalid_argument("lidarFill: the LiDAR disparity must be [B,1,H,W]");
  if (levels < 0) throw std::invalid_argument("lidarFill: levels must be >= 0");
  // No gradient flows into the LiDAR; the fill is a fixed function of the input.
  const torch::NoGradGuard no_grad;
  const torch::Tensor d = lidar_disparity.contiguous();
  const int64_t H = d.size(2), W = d.size(3);
  const auto bilinear =
      F::InterpolateFuncOptions().size(std::vector<int64_t>{H, W}).mode(torch::kBilinear).align_corners(false);
  const auto nearest_up = F::InterpolateFuncOptions().size(std::vector<int64_t>{H, W}).mode(torch::kNearest);
  torch::Tensor count = (d > 0).to(d.dtype()), sum = d, nearest = d;
  LidarFill fill;
  fill.mean = torch::zeros_like(d);
  fill.nearest = torch::zeros_like(d);
  fill.level = torch::full_like(d, static_cast<double>(levels));
  torch::Tensor filled = torch::zeros_like(d, d.options().dtype(torch::kBool));
  for (int l = 0; l <= levels; ++l) {
    if (l > 0) {
      // Means of the 2x2 cells: the ratio sum/count is that of the sums; ceil mode keeps odd borders.
      const auto pool = F::AvgPool2dFuncOptions(2).stride(2).ceil_mode(true);
      sum = F::avg_pool2d(sum, pool);
      count = F::avg_pool2d(count, pool);
      nearest = F::max_pool2d(nearest, F::MaxPool2dFuncOptions(2).stride(2).ceil_mode(true));
    }
    const torch::Tensor s = l == 0 ? sum : F::interpolate(sum, bilinear);
    const torch::Tensor c = l == 0 ? count : F::interpolate(count, bilinear);
    const torch::Tensor n = l == 0 ? nearest : F::interpolate(nearest, nearest_up);
    const torch::Tensor fresh = (c > 1e-6) & (n > 0) & filled.logical_not();
    fill.mean = torch::where(fresh, s / c.clamp_min(1e-6), fill.mean);
    fill.nearest = torch::where(fresh, n, fill.nearest);
    fill.level = torch::where(fresh, torch::full_like(d, static_cast<double>(l)), fill.level);
    filled = filled.logical_or(fresh);
  }
  fill.filled = filled.to(d.dtype());
  return fill;
}

}  // namespace listereo::net
