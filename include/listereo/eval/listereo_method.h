#pragma once
/// @file A LiStereo (or LiMono) checkpoint as an evaluation method.

#include <memory>
#include <string>

#include "listereo/core/scan_coverage.h"
#include "listereo/eval/depth_method.h"

namespace listereo::eval {

inline AboveScanMaskOptions disabledMask() {
  AboveScanMaskOptions o;
  o.enabled = false;
  return o;
}

/// Loads `checkpoint` with the inference Engine. The method's name is "listereo" (or "limono"
/// for a checkpoint whose config has stereo = false), "_raw" appended when `anchored` is false (the
/// network's output without LiDAR anchoring, core/lidar_anchoring.h), then ":" and the file's stem.
/// `mask` blanks (NaN) the depth above the LiDAR's top ring, as the nodelet publishes it.
/// @throws std::runtime_error when the checkpoint cannot be loaded (missing, corrupt, ...).
std::unique_ptr<DepthMethod> makeLiStereoMethod(const std::string& checkpoint, const std::string& device = "auto",
                                                int threads = 0, bool anchored = true,
                                                const AboveScanMaskOptions& mask = disabledMask());

}  // namespace listereo::eval
