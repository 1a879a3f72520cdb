#pragma once
/// @file The node's pipeline diagnostic, ROS-free: output rate, drop ratio and latency over a sliding
/// window of wall (steady) time, graded against thresholds (parameters, README table).
///
/// Why wall time: during a replay under /clock, ROS time starts at 0 and stops with the bag, so
/// diagnostic_updater's FrequencyStatus (ROS time) reports 0 Hz; the work the node does, and what
/// a user waits for, happen in wall time.

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace listereo::pipeline {

struct HealthThresholds {
  double min_rate = 1.0, max_rate = 20.0;            ///< [Hz] expected output rate (WARN outside)
  double warn_drop_ratio = 0.2, error_drop_ratio = 0.5;  ///< dropped / (dropped + published) in the window
  double warn_latency = 1.0, error_latency = 5.0;    ///< [s] left stamp -> outputs out, mean over the window
  double window = 10.0;                              ///< [s] of wall time
};

struct HealthStatus {
  std::uint8_t level = 0;  ///< diagnostic_msgs/DiagnosticStatus: 0 OK, 1 WARN, 2 ERROR
  std::string message;     ///< the problems, "; "-joined, or "running" / "waiting for input"
  double rate = 0;         ///< [Hz] in the window
  double drop_ratio = 0;   ///< in the window
  double latency = 0;      ///< [s] mean in the window
};

/// A standing problem another part of the node found (a missing input, a transport plugin), at its level.
struct HealthProblem {
  std::uint8_t level = 1;  ///< 1 WARN, 2 ERROR
  std::string message;
};

class PipelineHealth {
 public:
  using Clock = std::chrono::steady_clock;
  explicit PipelineHealth(HealthThresholds thresholds, Clock::time_point start = Clock::now());

  /// One frame's outputs published; `latency` [s] from its stamp.
  void published(double latency, Clock::time_point now = Clock::now());

  /// The status now. `dropped_total`: frames dropped since start (the latest-frame slot's count);
  /// `expecting_output`: someone subscribes (lazy subscription: no subscriber, no output, no alarm).
  /// `extra_warning`: a standing configuration problem to report at WARN (empty: none).
  HealthStatus assess(std::uint64_t dropped_total, bool expecting_output, const std::string& extra_warning = "",
                      Clock::time_point now = Clock::now());
  /// The same with `problems` (each at its level, reported first, in order: the input watchdog's
  /// report names why nothing is published, which the rate and drops cannot).
  HealthStatus assess(std::uint64_t dropped_total, bool expecting_output, const std::vector<HealthProblem>& problems,
                      Clock::time_point now = Clock::now());

  const HealthThresholds& thresholds() const { return t_; }
  /// New thresholds from the next assess() on (the node's dynamic_reconfigure); the window's frames are kept.
  void setThresholds(const HealthThresholds& t) { t_ = t; }

 private:
  void forget(Clock::time_point now);

  HealthThresholds t_;
  Clock::time_point start_;
  std::uint64_t published_total_ = 0;
  std::deque<std::pair<Clock::time_point, double>> frames_;           // (when, latency [s]) in the window
  std::deque<std::pair<Clock::time_point, std::uint64_t>> dropped_;  // (when, dropped_total) samples
};

}  // namespace listereo::pipeline
