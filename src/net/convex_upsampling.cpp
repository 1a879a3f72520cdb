#include "listereo/net/convex_upsampling.h"

#include <algorithm>
#include <cmath>

namespace listereo::net {
namespace F = torch::nn::functional;

ConvexUpsamplingImpl::ConvexUpsamplingImpl(int feature_channels, int width, int s, float slope) : scale(s) {
  hidden = register_module("hidden", ConvLayer(ConvSpec{feature_channels + 3 * s * s, width, 3, 1, true, true, slope}));
  weights = register_module("weights", ConvLayer(ConvSpec{width, 9 * s * s, 1, 1, false, false, slope}));
}

torch::Tensor ConvexUpsamplingImpl::forward(const torch::Tensor& features, const torch::Tensor& image,
                                            const torch::Tensor& disparity) {
  const int64_t B = disparity.size(0), h = disparity.size(2), w = disparity.size(3), s = scale;
  // The image's pixels inside each cell as channels: where in the cell an edge runs.
  const torch::Tensor x = torch::cat({features, torch::pixel_unshuffle(image, s)}, 1);
  // [B, 9 neighbours, s, s, h, w]: for each of the s x s pixels of a cell, weights over its 3x3 cells.
  // The weights' softmax in the disparity's precision (float32), whatever the layers' (bfloat16 at inference).
  const torch::Tensor w9 = torch::softmax(
      weights->forward(hidden->forward(x)).to(disparity.scalar_type()).reshape({B, 9, s, s, h, w}), 1);
  const torch::Tensor padded = F::pad(disparity, F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReplicate));
  const torch::Tensor cells = F::unfold(padded, F::UnfoldFuncOptions({3, 3})).view({B, 9, 1, 1, h, w});
  // [B, sy, sx, h, w] -> [B, 1, h*sy, w*sx]
  return (w9 * cells).sum(1).permute({0, 3, 1, 4, 2}).reshape({B, 1, h * s, w * s});
}

void ConvexUpsamplingImpl::startAsBilinear() {
  torch::NoGradGuard no_grad;
  const int s = scale;
  // Bilinear (align_corners false) weight of the cell at offset -1, 0, +1 for the pixel i of a cell.
  auto weight1d = [s](int i, int offset) {
    const double o = (i + 0.5) / s - 0.5;  // the pixel's position in cells, from the cell's centre
    return offset == 0 ? 1.0 - std::abs(o) : std::max(0.0, offset * o);
  };
  constexpr double kLeak = 1e-3;
  auto bias = weights->conv->bias.view({9, s, s});
  for (int ky = 0; ky < 3; ++ky)
    for (int kx = 0; kx < 3; ++kx)
      for (int iy = 0; iy < s; ++iy)
        for (int ix = 0; ix < s; ++ix)
          bias[ky * 3 + kx][iy][ix] = std::log(weight1d(iy, ky - 1) * weight1d(ix, kx - 1) + kLeak);
  weights->conv->weight.zero_();
}

}  // namespace listereo::net
