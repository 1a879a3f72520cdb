#include "listereo/net/fill_fusion.h"

#include <algorithm>

namespace listereo::net {

FillFusionImpl::FillFusionImpl(int width, int levels_, float max_d, float slope) : levels(levels_), max_disparity(max_d) {
  // Inputs: the image (3), the three candidates, the level that filled the pixel and whether one did,
  // and the fills' differences to the network (where they disagree is where the choice matters).
  // The weights are computed at half resolution (conv1 has stride 2) and upsampled: a quarter of the cost
  // of thin full-resolution convolutions, which run at ~10 GFLOP/s here; the candidates stay full-resolution.
  conv1 = register_module("conv1", ConvLayer(ConvSpec{3 + 3 + 2 + 2, width, 3, 2, false, true, slope}));
  conv2 = register_module("conv2", ConvLayer(ConvSpec{width, width, 3, 1, false, true, slope}));
  logits = register_module("logits", ConvLayer(ConvSpec{width, 3, 3, 1, false, false, slope}));
  // Starts as an even choice of the three where the LiDAR reaches, the network elsewhere.
  torch::NoGradGuard no_grad;
  logits->conv->weight.zero_();
  logits->conv->bias.zero_();
}

FillFusionOutput FillFusionImpl::forward(const torch::Tensor& network, const torch::Tensor& image,
                                         const torch::Tensor& lidar_disparity) {
  const LidarFill fill = lidarFill(lidar_disparity.to(network.scalar_type()), levels);
  // Disparities enter in [0, 1] (/ max_disparity), as the image does.
  const double unit = 1.0 / max_disparity;
  const auto format = image.suggest_memory_format();
  const torch::Tensor x = torch::cat({image.to(network.scalar_type()), network * unit, fill.mean * unit,
                                      fill.nearest * unit, fill.level / std::max(levels, 1), fill.filled,
                                      (fill.mean - network) * fill.filled * unit,
                                      (fill.nearest - network) * fill.filled * unit},
                                     1)
                               .to(conv1->conv->weight.scalar_type())
                               .contiguous(format);
  namespace F = torch::nn::functional;
  torch::Tensor z = F::interpolate(logits->forward(conv2->forward(conv1->forward(x))).to(network.scalar_type()),
                                   F::InterpolateFuncOptions()
                                       .size(std::vector<int64_t>{network.size(2), network.size(3)})
                                       .mode(torch::kBilinear)
                                       .align_corners(false));
  // A fill that reached no return is no candidate.
  const torch::Tensor none = (fill.filled <= 0).expand({-1, 2, -1, -1});
  z = torch::cat({z.narrow(1, 0, 1), z.narrow(1, 1, 2).masked_fill(none, -1e4)}, 1);
  FillFusionOutput out;
  out.weights = torch::softmax(z, 1);
  out.disparity = (out.weights * torch::cat({network, fill.mean, fill.nearest}, 1)).sum(1, true);
  return out;
}

}  // namespace listereo::net
