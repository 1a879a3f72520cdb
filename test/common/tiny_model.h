#pragma once
// The smallest network the tests build: every component, as few channels as the config allows.

#include "listereo/net/model_config.h"

namespace listereo::test {

/// Every component of the network, as small as the config allows (fast on 2 cores).
inline net::ModelConfig tinyModel() {
  net::ModelConfig m;
  m.name = "tiny";
  m.backbone = net::Backbone::resnet18;
  m.stem_channels = 8;
  m.stage_channels = {8, 16};
  m.stage_blocks = {1, 1};
  m.feature_channels = 16;
  m.max_displacement = 8;
  m.transform_channels = 8;
  m.psp_bins = {1, 2};
  m.context_channels = 8;
  m.fusion_channels = 16;
  m.residual_blocks = 1;
  m.upsampling_blocks = 1;
  m.decoder_channels = {8};
  m.disparity_bins = 17;
  m.output_stride = 4;
  m.validate();
  return m;
}

}  // namespace listereo::test
