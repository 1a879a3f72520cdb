// listereo_eval_node: the online half of the evaluation. Scores the nodelet's depth/image
// against a ground-truth topic frame by frame (matched by stamp), records the end-to-end latency
// (left stamp -> depth received, in ROS time, so sim time during replay) and the frames the
// nodelet dropped, and writes summary.json + summary.md when it shuts down, and frames.csv: each scored
// frame's RMSE and MAE with its wall time since the first depth image (the error over time, e.g. while
// the nodelet adapts online).
// Once frames have arrived, ~idle_timeout without a new depth image ends the node (the replay is
// over and the nodelet has drained). Topics and parameters: `listereo_eval_node --help`.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <vector>

#include <nlohmann/json.hpp>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include "listereo/FusionStats.h"
#include "listereo/core/metrics.h"
#include "listereo/core/statistics.h"
#include "listereo/rosio/conversions.h"
#include "listereo/util/atomic_file.h"
#include "listereo/util/command_line.h"
#include "listereo/util/write_signals.h"

namespace {

class OnlineEvaluator {
 public:
  explicit OnlineEvaluator(ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    out_ = pnh.param<std::string>("out", "out/eval_online");
    method_ = pnh.param<std::string>("method", "listereo");
    depth_sub_ = nh.subscribe("depth", 5, &OnlineEvaluator::onDepth, this);
    gt_sub_ = nh.subscribe("depth_gt", 20, &OnlineEvaluator::onGt, this);
    stats_sub_ = nh.subscribe("stats", 20, &OnlineEvaluator::onStats, this);
    const double idle = pnh.param("idle_timeout", 10.0);
    if (idle > 0)
      idle_timer_ = nh.createWallTimer(ros::WallDuration(0.5), [this, idle](const ros::WallTimerEvent&) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (depth_frames_ > 0 && (ros::WallTime::now() - last_depth_).toSec() > idle) ros::shutdown();
      });
  }

  void writeReport() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::filesystem::create_directories(out_);
    {  // before summary.json, which tells a reader that the report is complete
      std::ostringstream csv;
      csv << "stamp_s,wall_s,rmse_mm,mae_mm\n" << std::fixed;
      for (const FrameScore& f : frames_) csv << f.stamp_s << "," << f.wall_s << "," << f.rmse_mm << "," << f.mae_mm << "\n";
      listereo::util::writeFileAtomically(out_ + "/frames.csv", csv.str());
    }
    const listereo::DepthMetrics m = acc_.mean();
    auto pct = [&](double q) { return listereo::percentile(latencies_ms_, q); };  // NaN (JSON null) without frames
    nlohmann::json j = {{"method", method_},
                        {"frames_scored", acc_.images()},
                        {"depth_frames_received", depth_frames_},
                        {"frames_dropped_by_node", dropped_},
                        {"latency_ms", {{"median", pct(0.5)}, {"p95", pct(0.95)}}},
                        {"mean",
                         {{"rmse_mm", m.rmse_mm},
                          {"mae_mm", m.mae_mm},
                          {"irmse_1_per_km", m.irmse_km},
                          {"imae_1_per_km", m.imae_km},
                          {"coverage", m.coverage},
                          {"pixels", m.pixels}}}};
    listereo::util::writeFileAtomically(out_ + "/summary.json", j.dump(2) + "\n");
    std::ostringstream md;
    md << "# Online evaluation (through the nodelet)\n\n| method | frames | RMSE mm | MAE mm | iRMSE 1/km | iMAE 1/km "
          "| latency median ms | p95 ms | dropped |\n|---|---|---|---|---|---|---|---|---|\n| "
       << method_ << " | " << acc_.images() << " | " << m.rmse_mm << " | " << m.mae_mm << " | " << m.irmse_km << " | "
       << m.imae_km << " | " << pct(0.5) << " | " << pct(0.95) << " | " << dropped_ << " |\n";
    listereo::util::writeFileAtomically(out_ + "/summary.md", md.str());
    ROS_INFO("online evaluation: %zu frames scored, RMSE %.1f mm; report in %s", acc_.images(), m.rmse_mm, out_.c_str());
  }

 private:
  void onGt(const sensor_msgs::ImageConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    gt_[msg->header.stamp] = msg;
    while (gt_.size() > 50) gt_.erase(gt_.begin());
    tryScore(msg->header.stamp);
  }

  void onDepth(const sensor_msgs::ImageConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (depth_frames_++ == 0) first_depth_ = ros::WallTime::now();
    last_depth_ = ros::WallTime::now();
    latencies_ms_.push_back((ros::Time::now() - msg->header.stamp).toSec() * 1e3);
    depth_[msg->header.stamp] = msg;
    while (depth_.size() > 50) depth_.erase(depth_.begin());
    tryScore(msg->header.stamp);
  }

  void onStats(const listereo::FusionStatsConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    dropped_ = msg->frames_dropped;
  }

  // Depth and ground truth carry the left image's stamp: score when both are here.
  void tryScore(const ros::Time& stamp) {
    const auto d = depth_.find(stamp), g = gt_.find(stamp);
    if (d == depth_.end() || g == gt_.end()) return;
    try {
      if (acc_.add(listereo::rosio::depthImageFromMsg(*d->second), listereo::rosio::depthImageFromMsg(*g->second)))
        frames_.push_back({stamp.toSec(), (ros::WallTime::now() - first_depth_).toSec(), acc_.last().rmse_mm,
                           acc_.last().mae_mm});
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "cannot score the frame at %.3f: %s", stamp.toSec(), e.what());
    }
    depth_.erase(d);
    gt_.erase(g);
  }

  struct FrameScore {
    double stamp_s, wall_s, rmse_mm, mae_mm;
  };

  std::mutex mutex_;
  std::string out_, method_;
  std::vector<FrameScore> frames_;
  ros::WallTime first_depth_;
  ros::Subscriber depth_sub_, gt_sub_, stats_sub_;
  std::map<ros::Time, sensor_msgs::ImageConstPtr> depth_, gt_;
  listereo::DepthMetricsAccumulator acc_;
  std::vector<double> latencies_ms_;
  std::size_t depth_frames_ = 0;
  std::uint64_t dropped_ = 0;
  ros::WallTime last_depth_;
  ros::WallTimer idle_timer_;
};

}  // namespace

int main(int argc, char** argv) {
  listereo::util::ignoreWriteSignals();  // a write past a file-size limit or to a closed pipe is an error, not a death
  listereo::util::CommandLine cl("listereo_eval_node", "[_out:=DIR] [_method:=NAME] [_idle_timeout:=S]", R"(
Scores the nodelet's depth against a ground-truth topic frame by frame (matched by stamp), records the
end-to-end latency and the frames the nodelet dropped, and writes summary.json + summary.md at shutdown,
and frames.csv (each scored frame's RMSE and MAE with its wall time).
Topics: depth (sensor_msgs/Image 32FC1), depth_gt (32FC1), stats (listereo/FusionStats).
parameters (private; rosrun: _name:=value):
  ~out DIR                report folder (default: out/eval_online)
  ~method NAME            label in the report (default: listereo)
  ~idle_timeout S         [s] once frames have arrived, this long without a new depth image ends the
                          node; 0 = run until shut down (default: 10))");
  if (const auto exit_code = cl.parseOrExit(argc, argv)) return *exit_code;
  ros::init(argc, argv, "listereo_eval_node");
  ros::NodeHandle nh, pnh("~");
  OnlineEvaluator evaluator(nh, pnh);
  ros::spin();  // until SIGINT / rosnode kill / the end of the replay
  evaluator.writeReport();
  return 0;
}
