#include "listereo/net/decoder.h"

#include <string>

namespace listereo::net {
namespace F = torch::nn::functional;

UpsamplingBlockImpl::UpsamplingBlockImpl(int in, int skip, int out, bool up, float slope)
    : upsample(up), skip_channels(skip) {
  conv = register_module("conv", ConvLayer(ConvSpec{in + skip, out, 3, 1, true, true, slope}));
}

torch::Tensor UpsamplingBlockImpl::forward(const torch::Tensor& x, const torch::Tensor& skip) {
  torch::Tensor y = x;
  if (upsample) {
    const std::vector<int64_t> size{2 * x.size(2), 2 * x.size(3)};
    y = F::interpolate(x, F::InterpolateFuncOptions().size(size).mode(torch::kBilinear).align_corners(false));
  }
  if (skip_channels > 0) y = torch::cat({y, skip}, 1);
  return conv->forward(y);
}

DecoderImpl::DecoderImpl(const ModelConfig& c, int in_channels) {
  const int skip_width[3] = {c.stage_channels[0] * (c.lidar_skip ? 2 : 1), c.stem_channels, 3};  // scales 4, 2, 1
  int scale = c.feature_stride, width = in_channels;
  bool used[3] = {false, false, false};
  for (int i = 0; i < c.upsampling_blocks; ++i) {
    const bool up = scale > c.output_stride;
    if (up) scale /= 2;
    const int slot = scale == 4 ? 0 : scale == 2 ? 1 : scale == 1 ? 2 : -1;
    const bool take = slot >= 0 && !used[slot];
    if (take) used[slot] = true;
    skip_scale.push_back(take ? scale : 0);
    blocks.push_back(register_module("block" + std::to_string(i),
                                     UpsamplingBlock(width, take ? skip_width[slot] : 0, c.decoder_channels[i], up,
                                                     c.leaky_relu_slope)));
    width = c.decoder_channels[i];
  }
}

torch::Tensor DecoderImpl::forward(const torch::Tensor& x, const DecoderSkips& skips) {
  torch::Tensor y = x;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const int s = skip_scale[i];
    torch::Tensor skip = s == 4 ? skips.quarter : s == 2 ? skips.half : s == 1 ? skips.image : torch::Tensor();
    if (s == 4 && skips.lidar_quarter.defined()) skip = torch::cat({skip, skips.lidar_quarter}, 1);
    y = blocks[i]->forward(y, skip);
  }
  return y;
}

}  // namespace listereo::net
