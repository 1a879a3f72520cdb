#pragma once
// One unit for every CPU stage time of a frame (pipeline::StageTimes, the node's FusionStats); the Engine's
// device stages have net::StageClock, which waits for the device first.

#include <chrono>

namespace listereo::pipeline {

/// [ms] of the monotonic clock since `t0` (a stage time never jumps with the wall clock).
inline double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace listereo::pipeline
