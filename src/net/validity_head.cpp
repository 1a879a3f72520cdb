#include "listereo/net/validity_head.h"

#include <opencv2/imgproc.hpp>

namespace listereo::net {

ValidityHeadImpl::ValidityHeadImpl(int features, int width, bool fill_fusion_, float slope) : fill_fusion(fill_fusion_) {
  const int in = features + 1 + 3 + 1 + 1 + (fill_fusion ? 3 + 1 : 0);
  // 1x1 first: the wide input is mixed once per cell, the 3x3 then runs on `width` channels only.
  mix = register_module("mix", ConvLayer(ConvSpec{in, width, 1, 1, false, true, slope}));
  context = register_module("context", ConvLayer(ConvSpec{width, width, 3, 1, false, true, slope}));
  logit = register_module("logit", ConvLayer(ConvSpec{width, 1, 3, 1, false, false, slope}));
  // Starts at P = 1/2 everywhere: it knows nothing until it is fitted.
  torch::NoGradGuard no_grad;
  logit->conv->weight.zero_();
  logit->conv->bias.zero_();
}

torch::Tensor ValidityHeadImpl::forward(const ValidityInputs& in) {
  const auto dtype = mix->conv->weight.scalar_type();
  std::vector<torch::Tensor> maps = {in.features, in.spread_confidence, in.image, in.disparity, in.return_distance};
  if (fill_fusion) {
    maps.push_back(in.fill_weights);
    maps.push_back(in.fill_shift);
  }
  for (auto& m : maps) m = m.detach().to(dtype);
  const torch::Tensor x = torch::cat(maps, 1).contiguous(in.features.suggest_memory_format());
  return logit->forward(context->forward(mix->forward(x)));
}

torch::Tensor returnDistance(const torch::Tensor& sparse_inverted, int stride, double cap) {
  torch::NoGradGuard no_grad;
  namespace F = torch::nn::functional;
  torch::Tensor has = (sparse_inverted.detach() > 0).to(torch::kFloat32);
  if (stride > 1) has = F::max_pool2d(has, F::MaxPool2dFuncOptions(stride).stride(stride));
  has = has.to(torch::kCPU).contiguous();
  const int64_t B = has.size(0), h = has.size(2), w = has.size(3);
  torch::Tensor out = torch::full({B, 1, h, w}, cap, torch::kFloat32);
  for (int64_t b = 0; b < B; ++b) {
    const cv::Mat cell(static_cast<int>(h), static_cast<int>(w), CV_32FC1, has[b][0].data_ptr<float>());
    if (cv::countNonZero(cell) == 0) continue;
    cv::Mat empty, dist;
    cv::compare(cell, 0.f, empty, cv::CMP_EQ);
    cv::distanceTransform(empty, dist, cv::DIST_L2, cv::DIST_MASK_5);
    cv::Mat(cv::min(dist * stride, cap)).copyTo(cv::Mat(static_cast<int>(h), static_cast<int>(w), CV_32FC1,
                                                         out[b][0].data_ptr<float>()));
  }
  return out.to(sparse_inverted.device());
}

}  // namespace listereo::net
