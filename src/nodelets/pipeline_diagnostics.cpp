#include "pipeline_diagnostics.h"

namespace listereo::nodelets {

void addPipelineStatus(const pipeline::HealthStatus& health, const FrameFigures& figures, std::uint64_t dropped,
                       const std::string& device, diagnostic_updater::DiagnosticStatusWrapper& stat) {
  stat.summary(health.level, health.message);
  stat.add("output rate [Hz] (wall clock)", health.rate);
  stat.add("drop ratio", health.drop_ratio);
  stat.add("mean latency [s]", health.latency);
  stat.add("share of pixels at d_max", figures.saturated_fraction);
  stat.add("frames processed", figures.frames);
  stat.add("frames dropped", dropped);
  stat.add("last latency [ms]", figures.last_latency_ms);
  stat.add("device", device);
}

PipelineDiagnostics::PipelineDiagnostics(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& name,
                                         const std::string& hardware_id, Task pipeline)
    : updater_(nh, pnh, name) {
  updater_.setHardwareID(hardware_id);
  updater_.add("LiStereo pipeline", std::move(pipeline));
  updater_.add(depth_stamp_);
  timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { updater_.force_update(); });
}

}  // namespace listereo::nodelets
