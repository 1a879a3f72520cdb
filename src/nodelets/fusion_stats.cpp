#include "fusion_stats.h"

namespace listereo::nodelets {

void setFrameStats(const pipeline::FrameResult& r, std::uint64_t frames_dropped, const std::string& device,
                   FusionStats& stats) {
  const pipeline::StageTimes& t = r.times;
  stats.projection_ms = static_cast<float>(t.projection_ms);
  stats.preprocessing_ms = static_cast<float>(t.engine.preprocessing_ms);
  stats.network_ms = static_cast<float>(t.engine.network_ms);
  stats.confidence_ms = static_cast<float>(t.engine.confidence_ms);
  stats.output_ms = static_cast<float>(t.engine.output_ms);
  stats.anchoring_ms = static_cast<float>(t.engine.anchoring_ms);
  stats.mask_ms = static_cast<float>(t.mask_ms);
  stats.lidar_points_in_image = static_cast<std::uint32_t>(r.counts.in_image);
  stats.sparse_density = static_cast<float>(cv::countNonZero(r.sparse) / static_cast<double>(r.sparse.total()));
  stats.above_scan_fraction = static_cast<float>(r.above_scan_fraction);
  stats.frames_dropped = frames_dropped;
  stats.device = device;
}

}  // namespace listereo::nodelets
