#pragma once
/// @file A LiStereo (or LiMono) checkpoint as an evaluation method, in one of three outputs.

#include <memory>
#include <string>

#include "listereo/eval/depth_method.h"
#include "listereo/pipeline/frame_processor.h"

namespace listereo::eval {

/// Which output of a checkpoint is scored.
enum class LiStereoOutput {
  Published,  ///< "listereo": as the node publishes it (its anchoring, when the pipeline has it on)
  Fused,      ///< "listereo_fused": the network's final output (after its fill fusion, if it has one), not anchored
  Network,    ///< "listereo_net": the network's own depth before the fill fusion, not anchored (= Fused without the stage)
};

/// The name of an output in --methods and the report: "listereo", "listereo_fused", "listereo_net"
/// ("limono..." for a checkpoint whose config has stereo = false).
std::string outputName(LiStereoOutput output, bool stereo = true);

struct LiStereoMethodOptions {
  std::string device = "auto";  ///< as net::EngineOptions
  int threads = 0;              ///< as net::EngineOptions; 0 = all cores
  std::string precision = "auto";  ///< as net::EngineOptions (auto: bfloat16 where the CPU has it, as the node)
  LiStereoOutput output = LiStereoOutput::Published;
  /// The node's frame settings (its pipeline keys, mask_saturated, min_confidence); each output runs them through
  /// the node's pipeline::FrameProcessor. The Published output takes them all, as the node publishes; the Fused
  /// and Network outputs only the mask above the scan (with its sky fallback): never anchored, nothing blanked
  /// at d_max or below a confidence. The projection is the evaluator's (EvalOptions::pipeline), not read here.
  pipeline::FrameOptions frame;
};

/// Loads `checkpoint` with the inference Engine into the node's frame processor. The method's name is outputName()
/// then ":" and the file's stem. The Network output reports the fill fusion's weights (DepthMethod::candidateWeights);
/// the Published and Fused outputs the processor's confidence and disparity (DepthMethod::confidence, ::disparity:
/// the node's confidence image and disparity message).
/// @throws std::runtime_error when the checkpoint cannot be loaded (missing, corrupt, ...).
std::unique_ptr<DepthMethod> makeLiStereoMethod(const std::string& checkpoint, const LiStereoMethodOptions& options = {});

}  // namespace listereo::eval
