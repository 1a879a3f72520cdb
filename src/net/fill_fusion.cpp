#include "listereo/net/fill_fusion.h"

namespace listereo::net {

const std::vector<std::string>& fillFusionCandidates() {
  static const std::vector<std::string> names = {"network", "nearest", "ip_basic"};
  return names;
}

FillFusionImpl::FillFusionImpl(int width, int levels_, float max_d, float d_max_, float slope)
    : levels(levels_), max_disparity(max_d), d_max(d_max_) {
  // Inputs: the image (3), the three candidates, the distance to the nearest return and where IP-Basic filled,
  // and the fills' differences to the network (where they disagree is where the choice matters).
  // The weights are computed at half resolution (conv1 has stride 2) and upsampled: a quarter of the cost
  // of thin full-resolution convolutions, which run at ~10 GFLOP/s here; the candidates stay full-resolution.
  conv1 = register_module("conv1", ConvLayer(ConvSpec{3 + 3 + 2 + 2, width, 3, 2, false, true, slope}));
  conv2 = register_module("conv2", ConvLayer(ConvSpec{width, width, 3, 1, false, true, slope}));
  logits = register_module("logits", ConvLayer(ConvSpec{width, 3, 3, 1, false, false, slope}));
  // Starts as an even choice of the three where the fills reach, the network elsewhere.
  torch::NoGradGuard no_grad;
  logits->conv->weight.zero_();
  logits->conv->bias.zero_();
}

FillFusionOutput FillFusionImpl::forward(const torch::Tensor& network, const torch::Tensor& image,
                                         const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline) {
  const auto dtype = network.scalar_type();
  const LidarFill fill = lidarFill(sparse_inverted, focal_baseline, d_max, max_disparity);
  const torch::Tensor nearest = fill.nearest.to(dtype), ip_basic = fill.ip_basic.to(dtype);
  const torch::Tensor has_nearest = (nearest > 0).to(dtype), has_ip_basic = (ip_basic > 0).to(dtype);
  // Disparities enter in [0, 1] (/ max_disparity), as the image does; the distance in [0, 1] up to 2^levels px.
  const double unit = 1.0 / max_disparity, reach = static_cast<double>(int64_t{1} << levels);
  const auto format = image.suggest_memory_format();
  const torch::Tensor x = torch::cat({image.to(dtype), network * unit, nearest * unit, ip_basic * unit,
                                      fill.distance.to(dtype).clamp_max(reach) / reach, has_ip_basic,
                                      (nearest - network) * has_nearest * unit,
                                      (ip_basic - network) * has_ip_basic * unit},
                                     1)
                               .to(conv1->conv->weight.scalar_type())
                               .contiguous(format);
  namespace F = torch::nn::functional;
  torch::Tensor z = F::interpolate(logits->forward(conv2->forward(conv1->forward(x))).to(dtype),
                                   F::InterpolateFuncOptions()
                                       .size(std::vector<int64_t>{network.size(2), network.size(3)})
                                       .mode(torch::kBilinear)
                                       .align_corners(false));
  // A fill that reached no return is no candidate.
  const torch::Tensor none = torch::cat({torch::zeros_like(network, torch::kBool), nearest <= 0, ip_basic <= 0}, 1);
  z = z.masked_fill(none, -1e4);
  FillFusionOutput out;
  out.weights = torch::softmax(z, 1);
  out.disparity = (out.weights * torch::cat({network, nearest, ip_basic}, 1)).sum(1, true);
  return out;
}

}  // namespace listereo::net
