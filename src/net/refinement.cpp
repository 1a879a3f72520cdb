#include "listereo/net/refinement.h"

namespace listereo::net {
namespace F = torch::nn::functional;

LidarDisparity lidarDisparity(const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline, double d_max,
                              double max_disparity, int scale) {
  const torch::Tensor mask = (sparse_inverted > 0).to(sparse_inverted.dtype());
  const torch::Tensor fb = focal_baseline.to(sparse_inverted.options()).view({-1, 1, 1, 1});
  // Where there is no return the depth is set to 1 m only to keep the division finite; the mask zeroes it.
  const torch::Tensor depth = torch::where(mask > 0, d_max - sparse_inverted, torch::ones_like(sparse_inverted));
  const torch::Tensor disparity = (fb / depth).clamp_max(max_disparity) * mask;
  if (scale == 1) return {disparity, mask};
  const auto pool = F::AvgPool2dFuncOptions(scale).stride(scale);
  const torch::Tensor fraction = F::avg_pool2d(mask, pool);
  return {F::avg_pool2d(disparity, pool) / fraction.clamp_min(1e-6), fraction};
}

DisparityRefinementImpl::DisparityRefinementImpl(int decoder_channels, int width, float max_d, float spacing,
                                                 float slope)
    : max_disparity(max_d), bin_spacing(spacing) {
  // Inputs: the decoder's features, the image, the soft argmax, the LiDAR disparity, its cell fraction,
  // and the LiDAR minus the soft argmax where there is a return (what a copy would add).
  conv1 = register_module("conv1", ConvLayer(ConvSpec{decoder_channels + 3 + 4, width, 3, 1, true, true, slope}));
  conv2 = register_module("conv2", ConvLayer(ConvSpec{width, width, 3, 1, true, true, slope}));
  correction = register_module("correction", ConvLayer(ConvSpec{width, 1, 3, 1, false, false, slope}));
}

torch::Tensor DisparityRefinementImpl::forward(const torch::Tensor& features, const torch::Tensor& disparity,
                                               const torch::Tensor& image, const LidarDisparity& lidar) {
  // Disparities enter in [0, 1] (/ max_disparity), as the image does; the LiDAR's difference to the soft
  // argmax in bins, the unit of the correction, so that copying the LiDAR starts as a gain of about 1.
  const double unit = 1.0 / max_disparity;
  const torch::Tensor has_return = (lidar.fraction > 0).to(disparity.dtype());
  const torch::Tensor x = torch::cat({features, image, disparity * unit, lidar.disparity * unit, lidar.fraction,
                                      (lidar.disparity - disparity) * has_return / bin_spacing},
                                     1);
  return correction->forward(conv2->forward(conv1->forward(x))) * bin_spacing;
}

}  // namespace listereo::net
