#include "listereo/train/progress.h"

#include <cmath>
#include <cstdio>

namespace listereo::train {

std::string formatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%lld:%02lld", s / 60, s % 60);
  return buf;
}

Progress::Progress(std::int64_t total_steps, int epochs, std::int64_t steps_per_epoch, std::size_t samples_per_step)
    : total_steps_(total_steps), steps_per_epoch_(steps_per_epoch), epochs_(epochs), samples_per_step_(samples_per_step) {}

void Progress::addStep(double seconds) {
  interval_seconds_ += seconds;
  ++interval_steps_;
}

double Progress::samplesPerSecond() const {
  return interval_seconds_ > 0 ? interval_steps_ * static_cast<double>(samples_per_step_) / interval_seconds_ : 0;
}

std::string Progress::line(const StepRecord& r) {
  if (interval_seconds_ > 0) {
    const double rate = interval_steps_ / interval_seconds_;
    // Smooth the rate over intervals, so the ETA does not jump with one slow step (validation, I/O).
    rate_steps_per_s_ = rate_steps_per_s_ > 0 ? 0.7 * rate_steps_per_s_ + 0.3 * rate : rate;
  }
  const double eta = rate_steps_per_s_ > 0 ? (total_steps_ - r.step) / rate_steps_per_s_ : -1;
  const std::int64_t in_epoch = (r.step - 1) % steps_per_epoch_ + 1;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "epoch %d/%d  step %lld/%lld (%lld/%lld)  loss %.4f (depth %.4f  photo %.4f  smooth %.4f)  "
                "lr %.1e  %.2f samples/s  ETA %s",
                r.epoch, epochs_, static_cast<long long>(in_epoch), static_cast<long long>(steps_per_epoch_),
                static_cast<long long>(r.step), static_cast<long long>(total_steps_), r.total, r.depth, r.photometric,
                r.smooth, r.learning_rate, samplesPerSecond(), formatDuration(eta).c_str());
  interval_seconds_ = 0;
  interval_steps_ = 0;
  return buf;
}

}  // namespace listereo::train
