#include "listereo/net/lidar_fill.h"

#include <stdexcept>

#include <opencv2/core.hpp>

#include "listereo/core/depth_conversions.h"
#include "listereo/core/ip_basic.h"
#include "listereo/core/nearest_fill.h"

namespace listereo::net {
namespace {

// A [H,W] float32 CPU tensor as a cv::Mat that shares its memory (the tensor must outlive the view).
cv::Mat view(const torch::Tensor& plane) {
  return cv::Mat(static_cast<int>(plane.size(0)), static_cast<int>(plane.size(1)), CV_32FC1, plane.data_ptr<float>());
}

// f*B / depth where there is depth, at most the network's ceiling, else 0; into `disparity`'s memory.
void toDisparity(const cv::Mat& depth, double focal_baseline, double max_disparity, cv::Mat& disparity) {
  cv::Mat(cv::min(depthToDisparity(depth, focal_baseline), max_disparity)).copyTo(disparity);
}

}  // namespace

LidarFill lidarFill(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                    double max_disparity) {
  if (!sparse_inverted.defined() || sparse_inverted.dim() != 4 || sparse_inverted.size(1) != 1)
    throw std::invalid_argument("lidarFill: the sparse input must be [B,1,H,W]");
  const int64_t B = sparse_inverted.size(0), H = sparse_inverted.size(2), W = sparse_inverted.size(3);
  if (!focal_baseline.defined() || focal_baseline.numel() != B)
    throw std::invalid_argument("lidarFill: one f*B per sample is needed");
  // No gradient flows into the LiDAR; the fills are fixed functions of the input. OpenCV runs on the host: on a
  // GPU this costs one copy of the sparse plane each way, small beside the network.
  const torch::NoGradGuard no_grad;
  const torch::Tensor inverted = sparse_inverted.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  const torch::Tensor fb = focal_baseline.detach().to(torch::kCPU, torch::kFloat64).reshape({B}).contiguous();
  const auto cpu = torch::TensorOptions().dtype(torch::kFloat32);
  torch::Tensor nearest = torch::zeros({B, 1, H, W}, cpu), ip_basic = torch::zeros({B, 1, H, W}, cpu),
                distance = torch::empty({B, 1, H, W}, cpu);
  IpBasicOptions ip_options;
  ip_options.max_depth = static_cast<float>(d_max);
  for (int64_t b = 0; b < B; ++b) {
    const cv::Mat inv = view(inverted[b][0]);
    const cv::Mat depth = uninvertDepth(inv, static_cast<float>(d_max));  // [m] at the returns
    cv::Mat dist;
    const cv::Mat nearest_depth = nearestFill(depth, &dist);
    dist.copyTo(view(distance[b][0]));
    cv::Mat out_nearest = view(nearest[b][0]), out_ip = view(ip_basic[b][0]);
    const double f_b = fb[b].item<double>();
    toDisparity(nearest_depth, f_b, max_disparity, out_nearest);
    toDisparity(ipBasicComplete(depth, ip_options), f_b, max_disparity, out_ip);
  }
  const auto options = sparse_inverted.options();
  return LidarFill{nearest.to(options), ip_basic.to(options), distance.to(options)};
}

}  // namespace listereo::net
