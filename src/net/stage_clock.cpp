#include "listereo/net/stage_clock.h"

#include <torch/cuda.h>

namespace listereo::net {

void synchronizeDevice(const c10::Device& device) {
  if (device.is_cuda()) torch::cuda::synchronize(device.has_index() ? device.index() : -1);
}

StageClock::StageClock(const c10::Device& device) : device_(device) {
  synchronizeDevice(device_);  // earlier work is not this frame's
  last_ = std::chrono::steady_clock::now();
}

double StageClock::lap() {
  synchronizeDevice(device_);
  const auto now = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - last_).count();
  last_ = now;
  return ms;
}

}  // namespace listereo::net
