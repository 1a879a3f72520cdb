#pragma once
/// @file Wall time of consecutive stages of work on a device. CUDA kernels run asynchronously: a
/// clock read right after a stage measures its launches, and its work is charged to whichever later
/// stage first waits for it. Each reading here waits for the device first (a no-op on the CPU).

#include <chrono>

#include <c10/core/Device.h>

namespace listereo::net {

/// Waits until the device has finished the work queued so far: torch::cuda::synchronize on a CUDA
/// device, nothing on the CPU (its ops are synchronous).
void synchronizeDevice(const c10::Device& device);

/// Laps of one frame's stages: construct at the first stage's start, lap() at each stage's end.
class StageClock {
 public:
  explicit StageClock(const c10::Device& device);
  /// [ms] since the construction or the previous lap(), read after synchronizeDevice.
  double lap();

 private:
  c10::Device device_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace listereo::net
