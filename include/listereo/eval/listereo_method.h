#pragma once
/// @file A LiStereo (or LiMono) checkpoint as an evaluation method, in one of three outputs.

#include <memory>
#include <string>

#include "listereo/core/lidar_anchoring.h"
#include "listereo/core/scan_coverage.h"
#include "listereo/eval/depth_method.h"

namespace listereo::eval {

inline AboveScanMaskOptions disabledMask() {
  AboveScanMaskOptions o;
  o.enabled = false;
  return o;
}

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
  LidarAnchoringOptions anchoring;  ///< of the Published output (the pipeline's); the others are never anchored
  /// Blanks (NaN) the depth above the LiDAR's top ring in every output, as the nodelet publishes it.
  AboveScanMaskOptions mask = disabledMask();
  /// The node's min_confidence (core/confidence_threshold.h): the Published output's depth is NaN where the
  /// confidence is below it; 0 = off (the node's default).
  double min_confidence = 0;  // the tool passes the node's default (kDefaultMinConfidence)
};

/// Loads `checkpoint` with the inference Engine. The method's name is outputName() then ":" and the file's
/// stem. The Network output reports the fill fusion's weights (DepthMethod::candidateWeights); the Published and
/// Fused outputs the Engine's confidence (DepthMethod::confidence, the node's confidence image).
/// @throws std::runtime_error when the checkpoint cannot be loaded (missing, corrupt, ...).
std::unique_ptr<DepthMethod> makeLiStereoMethod(const std::string& checkpoint, const LiStereoMethodOptions& options = {});

}  // namespace listereo::eval
