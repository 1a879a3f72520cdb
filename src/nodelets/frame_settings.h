#pragma once
/// @file The frame processor (pipeline/frame_processor.h) as the node's parameters make it: the
/// nodelet builds it here, and test_nodelets_evaluator_equals_node holds listereo_eval to it.

#include <memory>

#include "listereo/net/engine.h"
#include "listereo/pipeline/frame_processor.h"
#include "node_parameters.h"

namespace listereo::nodelets {

/// The Engine's options: model settings, the anchoring, double buffering for the online adaptation.
net::EngineOptions engineOptionsOf(const NodeParameters& p);
/// What a frame's outputs hold: the pipeline keys, mask_saturated, min_confidence (run-time parameters).
pipeline::FrameOptions frameOptionsOf(const NodeParameters& p);
/// @throws what net::Engine throws for a model it cannot load
std::unique_ptr<pipeline::FrameProcessor> makeFrameProcessor(const NodeParameters& p);

}  // namespace listereo::nodelets
