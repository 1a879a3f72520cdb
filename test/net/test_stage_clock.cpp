// StageClock: consecutive laps partition the time since its construction; on the CPU the device
// synchronize is a no-op (a CUDA device's kernels are waited for before each reading).
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "listereo/net/stage_clock.h"

using namespace listereo::net;

TEST(StageClock, LapsAreTheTimeOfEachStageAlone) {
  const auto t0 = std::chrono::steady_clock::now();
  StageClock clock(c10::kCPU);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const double first = clock.lap();
  const double second = clock.lap();  // nothing in between
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double third = clock.lap();
  const double all = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(first, 20.0);
  EXPECT_LT(second, 5.0);
  EXPECT_GE(third, 5.0);
  EXPECT_LT(third, first);
  EXPECT_LE(first + second + third, all);
}
