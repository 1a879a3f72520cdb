#include "frame_settings.h"

namespace listereo::nodelets {

net::EngineOptions engineOptionsOf(const NodeParameters& p) {
  net::EngineOptions o;
  o.device = p.device;
  o.threads = p.threads;
  o.precision = p.precision;
  o.anchoring.enabled = p.pipeline.anchoring.enabled;
  o.double_buffered = p.online_adaptation;  // off: the single-copy Engine
  return o;
}

pipeline::FrameOptions frameOptionsOf(const NodeParameters& p) {
  pipeline::FrameOptions o;
  o.pipeline = p.pipeline;
  o.mask_saturated = p.mask_saturated;
  o.min_confidence = p.min_confidence;
  return o;
}

std::unique_ptr<pipeline::FrameProcessor> makeFrameProcessor(const NodeParameters& p) {
  return std::make_unique<pipeline::FrameProcessor>(std::make_unique<net::Engine>(p.model, engineOptionsOf(p)),
                                                    frameOptionsOf(p));
}

}  // namespace listereo::nodelets
