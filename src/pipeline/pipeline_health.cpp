#include "listereo/pipeline/pipeline_health.h"

#include <algorithm>
#include <cstdio>

namespace listereo::pipeline {
namespace {

double seconds(PipelineHealth::Clock::duration d) { return std::chrono::duration<double>(d).count(); }

std::string format(const char* fmt, double a, double b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

PipelineHealth::PipelineHealth(HealthThresholds thresholds, Clock::time_point start)
    : t_(thresholds), start_(start) {}

void PipelineHealth::published(double latency, Clock::time_point now) {
  frames_.emplace_back(now, latency);
  ++published_total_;
  forget(now);
}

void PipelineHealth::forget(Clock::time_point now) {
  const auto cutoff = now - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_.window));
  while (!frames_.empty() && frames_.front().first < cutoff) frames_.pop_front();
  // Keep the newest sample at or before the cutoff: the window's drops count from it.
  while (dropped_.size() > 1 && dropped_[1].first <= cutoff) dropped_.pop_front();
}

HealthStatus PipelineHealth::assess(std::uint64_t dropped_total, bool expecting_output, const std::string& extra_warning,
                                    Clock::time_point now) {
  std::vector<HealthProblem> problems;
  if (!extra_warning.empty()) problems.push_back({1, extra_warning});
  return assess(dropped_total, expecting_output, problems, now);
}

HealthStatus PipelineHealth::assess(std::uint64_t dropped_total, bool expecting_output,
                                    const std::vector<HealthProblem>& given, Clock::time_point now) {
  if (dropped_.empty()) dropped_.emplace_back(start_, 0);
  dropped_.emplace_back(now, dropped_total);
  forget(now);

  HealthStatus s;
  // A window shorter than configured at start-up: the rate over the time elapsed, not a full window.
  const double span = std::min(t_.window, std::max(seconds(now - start_), 1e-3));
  const double published = static_cast<double>(frames_.size());
  const double dropped = static_cast<double>(dropped_total - std::min(dropped_total, dropped_.front().second));
  s.rate = published / span;
  s.drop_ratio = published + dropped > 0 ? dropped / (published + dropped) : 0.0;
  for (const auto& f : frames_) s.latency += f.second / published;

  std::string problems;
  auto report = [&](std::uint8_t level, const std::string& what) {
    s.level = std::max(s.level, level);
    problems += (problems.empty() ? "" : "; ") + what;
  };
  for (const HealthProblem& p : given)
    if (p.level > 0 && !p.message.empty()) report(p.level, p.message);
  if (s.drop_ratio >= t_.error_drop_ratio) report(2, format("%.0f%% of the frames dropped (error at %.0f%%)", 100 * s.drop_ratio, 100 * t_.error_drop_ratio));
  else if (s.drop_ratio >= t_.warn_drop_ratio) report(1, format("%.0f%% of the frames dropped (warn at %.0f%%)", 100 * s.drop_ratio, 100 * t_.warn_drop_ratio));
  if (published > 0 && s.latency >= t_.error_latency) report(2, format("latency %.2f s (error at %.2f s)", s.latency, t_.error_latency));
  else if (published > 0 && s.latency >= t_.warn_latency) report(1, format("latency %.2f s (warn at %.2f s)", s.latency, t_.warn_latency));
  // The rate is judged only with a full window behind it and someone listening.
  if (expecting_output && published_total_ > 0 && seconds(now - start_) >= t_.window) {
    if (s.rate < t_.min_rate) report(1, format("output rate %.2f Hz below %.2f Hz", s.rate, t_.min_rate));
    else if (s.rate > t_.max_rate) report(1, format("output rate %.2f Hz above %.2f Hz", s.rate, t_.max_rate));
  }
  s.message = !problems.empty() ? problems : published_total_ ? "running" : "waiting for input";
  return s;
}

}  // namespace listereo::pipeline
