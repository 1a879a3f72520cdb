#pragma once
/// @file The terminal progress of a training run: one line per log interval with epoch, step,
/// every loss term, throughput and the estimated time left.

#include <cstdint>
#include <string>

#include "listereo/train/training_log.h"

namespace listereo::train {

/// "1:02:13", "4:05" (h:mm:ss, or m:ss under an hour); "?" for a negative or non-finite time.
std::string formatDuration(double seconds);

/// Measures throughput over the last log interval and extrapolates the time left.
class Progress {
 public:
  /// @param total_steps steps of the whole run; @param samples_per_step batch size times world size
  Progress(std::int64_t total_steps, int epochs, std::int64_t steps_per_epoch, std::size_t samples_per_step);

  /// Call after each step with the time it took [s] (loading, forward, backward, update).
  void addStep(double seconds);
  /// Samples per second over the steps since the last line (all ranks).
  double samplesPerSecond() const;
  /// e.g. "epoch 3/12  step 120/400 (920/4800)  loss 1.2345 (depth 1.1000  photo 0.2500  smooth 0.0200)
  ///       lr 1.0e-04  2.31 samples/s  ETA 1:02:13"; restarts the interval.
  std::string line(const StepRecord& r);

 private:
  std::int64_t total_steps_, steps_per_epoch_;
  int epochs_;
  std::size_t samples_per_step_;
  double interval_seconds_ = 0, rate_steps_per_s_ = 0;
  int interval_steps_ = 0;
};

}  // namespace listereo::train
