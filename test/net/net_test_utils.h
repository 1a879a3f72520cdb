#pragma once
// Helpers shared by the net tests: the shipped model configs and a synthetic stereo pair.

#include <string>

#include <torch/torch.h>

#include "listereo/net/model_config.h"

namespace listereo::net::test {

inline ModelConfig shippedConfig(const std::string& name) {
  return loadModelConfig(std::string(LISTEREO_CONFIG_DIR) + "/model_" + name + ".yaml");
}

/// The lite config with few channels: every module, small files, fast steps.
inline ModelConfig tinyConfig() {
  ModelConfig c = shippedConfig("lite");
  c.stem_channels = 8;
  c.stage_channels = {8, 16};
  c.feature_channels = 16;
  c.fusion_channels = 16;
  return c;
}

/// A textured fronto-parallel plane seen by a rectified pair: right(x) = left(x + disparity).
struct SyntheticPair {
  torch::Tensor left, right;  ///< [1, 3, H, W] in [-1, 1]
  torch::Tensor sparse;       ///< [1, 1, H, W] depth [m] on a random `density` of pixels, 0 elsewhere
  double focal_baseline = 0;  ///< f*B [px*m]
  double disparity = 0;       ///< [px]
};

/// Smooth random colour texture: noise at 1/4 resolution, upsampled bicubically, in [-1, 1].
inline torch::Tensor texture(int64_t h, int64_t w) {
  namespace F = torch::nn::functional;
  const torch::Tensor coarse = torch::rand({1, 3, (h + 3) / 4, (w + 3) / 4}) * 2 - 1;
  return F::interpolate(coarse, F::InterpolateFuncOptions()
                                    .size(std::vector<int64_t>{h, w})
                                    .mode(torch::kBicubic)
                                    .align_corners(false))
      .clamp(-1, 1);
}

/// An integer disparity keeps the right image an exact copy of (shifted) left pixels.
inline SyntheticPair syntheticPair(int64_t h, int64_t w, int disparity, double density = 0.05,
                                   double focal_baseline = 388.8) {
  SyntheticPair p;
  const torch::Tensor wide = texture(h, w + disparity);
  p.left = wide.narrow(3, 0, w).contiguous();
  p.right = wide.narrow(3, disparity, w).contiguous();
  p.focal_baseline = focal_baseline;
  p.disparity = disparity;
  const torch::Tensor keep = (torch::rand({1, 1, h, w}) < density).to(torch::kFloat32);
  p.sparse = keep * (focal_baseline / disparity);
  return p;
}

}  // namespace listereo::net::test
