#pragma once
/// @file The node's /diagnostics: "LiStereo pipeline" (its health, the inputs, the last frame's figures,
/// the online adapter) and the depth stamps' status, updated every second of wall time (under /clock,
/// ROS timers and Updater::update() stop with the bag).

#include <cstdint>
#include <functional>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <ros/node_handle.h>

#include "listereo/pipeline/pipeline_health.h"

namespace listereo::nodelets {

/// What the worker leaves for the diagnostic, besides the health monitor's window.
struct FrameFigures {
  double last_latency_ms = 0;     ///< [ms] the last frame's left stamp -> all outputs out
  double saturated_fraction = 0;  ///< [0,1] the last frame's share of pixels at d_max
  std::uint64_t frames = 0;       ///< processed since start
};

/// The pipeline status's key-values (the summary is the health's).
void addPipelineStatus(const pipeline::HealthStatus& health, const FrameFigures& figures, std::uint64_t dropped,
                       const std::string& device, diagnostic_updater::DiagnosticStatusWrapper& stat);

class PipelineDiagnostics {
 public:
  using Task = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;
  /// @param pipeline fills the "LiStereo pipeline" status, on the timer's thread
  PipelineDiagnostics(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name, const std::string& hardware_id,
                      Task pipeline);
  /// A depth image went out with `stamp`.
  void depthPublished(const ros::Time& stamp) { depth_stamp_.tick(stamp); }

 private:
  diagnostic_updater::Updater updater_;
  diagnostic_updater::TimeStampStatus depth_stamp_{diagnostic_updater::TimeStampStatusParam(-1, 5)};
  ros::WallTimer timer_;
};

}  // namespace listereo::nodelets
