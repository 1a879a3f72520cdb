#include "online_adaptation.h"

namespace listereo::nodelets {

std::unique_ptr<train::OnlineAdapter> startOnlineAdaptation(const NodeParameters& p, net::Engine& engine,
                                                            const std::function<void(const std::string&)>& info,
                                                            const std::function<void(const std::string&)>& warn) {
  train::OnlineAdaptationOptions adaptation;
  adaptation.adaptation.train.threads = 0;  // the adapter thread's count is adaptation_threads
  adaptation.period = p.adaptation_period;
  adaptation.threads = p.adaptation_threads;
  adaptation.save_period_s = p.adaptation_save_period;
  adaptation.output = p.adaptation_output;
  adaptation.model_path = p.model;
  adaptation.metadata = engine.checkpoint().metadata;
  auto adapter = std::make_unique<train::OnlineAdapter>(
      engine.model(), adaptation, [&engine](const net::LiStereoNet& w) { engine.publish(w); }, warn);
  info("online adaptation: a step on every " + std::to_string(p.adaptation_period) + "-th synced frame, " +
       std::to_string(p.adaptation_threads) + " thread(s), saved to " +
       (p.adaptation_output.empty() ? std::string("nowhere") : p.adaptation_output));
  return adapter;
}

data::TrainingSample adaptationFrame(std::int64_t stamp_ns, const cv::Mat& left, const cv::Mat& right,
                                     const cv::Mat& sparse, const StereoCamera& camera) {
  data::TrainingSample frame;
  frame.stamp_ns = stamp_ns;
  frame.left = left;
  frame.right = right;
  frame.sparse = sparse;
  frame.camera = camera;
  return frame;
}

void setAdaptationStats(const train::OnlineAdapterState& a, FusionStats& stats) {
  stats.adaptation_on = true;
  stats.adaptation_steps = static_cast<std::uint64_t>(a.steps);
  stats.adaptation_last_loss = static_cast<float>(a.last_loss);
  stats.adaptation_l1_m = static_cast<float>(a.last_l1_m);
  stats.adaptation_start_l1_m = static_cast<float>(a.start_l1_m);
  stats.adaptation_reverts = static_cast<std::uint64_t>(a.reverts);
  stats.adaptation_weights_published = static_cast<std::uint64_t>(a.published);
  stats.adaptation_frames_dropped = static_cast<std::uint64_t>(a.dropped);
  stats.adaptation_frames_without_lidar = static_cast<std::uint64_t>(a.without_lidar);
  stats.adaptation_s_per_step = static_cast<float>(a.seconds_per_step);
}

void addAdaptationDiagnostics(const train::OnlineAdapterState& a, diagnostic_updater::DiagnosticStatusWrapper& stat) {
  stat.add("adaptation steps", a.steps);
  stat.add("adaptation last loss", a.last_loss);
  stat.add("adaptation L1 on own LiDAR [m] (adapted / starting)",
           std::to_string(a.last_l1_m) + " / " + std::to_string(a.start_l1_m));
  stat.add("adaptation reverts", a.reverts);
  stat.add("adaptation frames dropped", a.dropped);
  stat.add("adaptation frames without LiDAR", a.without_lidar);
  stat.add("adaptation weights published", a.published);
  stat.add("adaptation saves", a.saves);
  stat.add("adaptation s/step", a.seconds_per_step);
  if (!a.last_revert.empty()) stat.add("adaptation last revert", a.last_revert);
  if (!a.last_error.empty()) stat.add("adaptation last error", a.last_error);
}

}  // namespace listereo::nodelets
