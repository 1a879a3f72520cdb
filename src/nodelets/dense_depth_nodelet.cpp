// listereo/DenseDepthNodelet: left/right rectified images + camera_info + a Velodyne cloud (or a
// sparse depth image) -> LiStereo dense depth, disparity, confidence, an XYZRGB cloud and stats.
// The ROS adapter of pipeline::FrameProcessor (the frame's work, ROS-free, as listereo_eval runs it).
//
// Threads and locks. ROS callbacks (connect, synchronizer, timers, dynamic_reconfigure) hand sets to one worker
// thread through a one-slot latest-frame queue (pipeline::LatestSlot); the worker alone touches the processor,
// the adapter's frame offers, repeats_ and converter_; an accepted reconfiguration reaches it through a second
// slot, taken between frames. The nodelet's own mutexes: connect_mutex_ serializes subscribe/unsubscribe (and
// holds the connect callbacks off until the publishers exist); state_mutex_ guards what the worker shares with
// the diagnostics and reconfiguration (the health monitor, the last frame's figures). The slots, the inputs'
// watchdog and the report throttle lock themselves; dynamic_reconfigure serializes its requests with its
// server's mutex. The two are never held together; inside state_mutex_ only the frame slot's (its drop count).

#include <mutex>
#include <optional>
#include <thread>

#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include "extrinsic_lookup.h"
#include "frame_settings.h"
#include "fusion_stats.h"
#include "listereo/pipeline/input_checks.h"  // sparseDepthProblem, RepeatFilter
#include "listereo/pipeline/latest_slot.h"
#include "listereo/pipeline/pipeline_health.h"
#include "listereo/pipeline/report_throttle.h"
#include "listereo/pipeline/stage_time.h"
#include "listereo/rosio/conversions.h"
#include "listereo/util/write_signals.h"
#include "online_adaptation.h"
#include "output_publishers.h"
#include "pipeline_diagnostics.h"
#include "reconfiguration.h"
#include "set_conversion.h"

namespace listereo {

using Clock = std::chrono::steady_clock;

class DenseDepthNodelet : public nodelet::Nodelet {
 public:
  ~DenseDepthNodelet() override {
    reconfiguration_.reset();  // no request while the members it touches go
    slot_.close();
    if (worker_.joinable()) worker_.join();
    if (adapter_) adapter_->stop();  // saves the adapted weights; publishes into the Engine, so before it goes
  }

 private:
  void onInit() override;
  void connectCb();
  void workerLoop();
  void processSet(const nodelets::InputSet& in);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void watchInputs(const ros::WallTimerEvent&);
  void applyReconfiguration();  // worker thread, between frames
  /// At most once per `period` [s] per problem key, a few times per period per stage (pipeline::ReportThrottle).
  bool throttle(const std::string& key, double period = 5.0, const std::string& stage = "") {
    return throttle_.admit(stage.empty() ? key : stage, key, ros::WallTime::now().toSec(), period);
  }

  std::unique_ptr<pipeline::FrameProcessor> processor_;
  std::unique_ptr<train::OnlineAdapter> adapter_;  // ~online_adaptation: fine-tunes the Engine's weights
  std::unique_ptr<nodelets::ExtrinsicLookup> extrinsic_;
  nodelets::PointsOptions points_;
  std::unique_ptr<nodelets::Reconfiguration> reconfiguration_;  // hands accepted requests to pending_settings_

  pipeline::LatestSlot<nodelets::NodeParameters> pending_settings_;  // the last accepted reconfiguration
  std::mutex state_mutex_;
  std::unique_ptr<pipeline::PipelineHealth> health_;  // rate, drops, latency in wall time
  nodelets::FrameFigures figures_;

  pipeline::LatestSlot<nodelets::InputSet> slot_;
  std::thread worker_;
  pipeline::ReportThrottle throttle_;
  pipeline::RepeatFilter repeats_;
  nodelets::SetConverter converter_{[this](const std::string& note) { NODELET_INFO("%s", note.c_str()); }};
  // Last, so destroyed first: the callbacks go before what they touch.
  std::mutex connect_mutex_;
  std::unique_ptr<nodelets::SyncedInputs> inputs_;
  std::unique_ptr<nodelets::OutputPublishers> outputs_;
  std::unique_ptr<nodelets::PipelineDiagnostics> diagnostics_;
  ros::WallTimer watchdog_timer_;  // wall time: under /clock, ROS timers stop with the bag
};

void DenseDepthNodelet::onInit() {
  util::ignoreWriteSignals();  // the adapted weights' write past a file-size limit fails instead of killing the manager
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  // Parameters: every value checked before anything starts (node_parameters.h); refused, not run with defaults.
  const nodelets::ParamValues running_params = nodelets::privateParameters(pnh);
  const nodelets::ParameterReport checked =
      nodelets::checkNodeParameters(running_params, std::thread::hardware_concurrency());
  for (const std::string& w : checked.warnings) NODELET_WARN("%s", w.c_str());
  for (const std::string& e : checked.errors) NODELET_FATAL("invalid parameter %s", e.c_str());
  if (!checked.ok()) throw std::invalid_argument("invalid parameters: " + checked.errorText());
  const nodelets::NodeParameters& param = checked.values;
  try {  // a node without its model is useless: fail loudly at start-up, not per frame
    processor_ = nodelets::makeFrameProcessor(param);
  } catch (const std::exception& e) {
    NODELET_FATAL("cannot load the LiStereo model '%s': %s", param.model.c_str(), e.what());
    throw;
  }
  net::Engine& engine = processor_->engine();
  NODELET_INFO("LiStereo model %s on %s%s", param.model.c_str(), engine.device().str().c_str(),
               engine.anchored() ? ", anchored to the LiDAR returns" : "");
  if (!processor_->confidenceIsProbability())
    NODELET_WARN("~min_confidence and ~mask_above_scan_min_confidence are off: the model has no validity head (its "
                 "confidence is the depth spread, which ranks pixels but states no probability)");
  try {
    if (param.online_adaptation)
      adapter_ = nodelets::startOnlineAdaptation(
          param, engine, [this](const std::string& line) { NODELET_INFO("%s", line.c_str()); },
          [this](const std::string& line) { NODELET_WARN_THROTTLE(10.0, "%s", line.c_str()); });
  } catch (const std::exception& e) {
    NODELET_FATAL("cannot start the online adaptation: %s", e.what());
    throw;
  }
  points_ = {param.points_decimation, param.points_max_range};

  inputs_ = std::make_unique<nodelets::SyncedInputs>(
      nh, pnh, param.lidar_input == "cloud", rosio::SyncPolicy::from(param.pipeline.sync), param.image_transport,
      [this](nodelets::InputSet s) { slot_.put(std::move(s)); });
  if (!inputs_->transportError().empty()) NODELET_ERROR("%s", inputs_->transportError().c_str());
  extrinsic_ = std::make_unique<nodelets::ExtrinsicLookup>(nh, param.static_extrinsic, ros::Duration(param.tf_timeout));

  {  // Outputs; their connect callbacks drive the lazy subscription (and wait here until they exist).
    std::lock_guard<std::mutex> lock(connect_mutex_);
    outputs_ = std::make_unique<nodelets::OutputPublishers>(nh, [this] { connectCb(); });
  }
  health_ = std::make_unique<pipeline::PipelineHealth>(param.health);
  diagnostics_ = std::make_unique<nodelets::PipelineDiagnostics>(
      nh, pnh, getName(), engine.device().str(), [this](diagnostic_updater::DiagnosticStatusWrapper& stat) { diagnose(stat); });
  watchdog_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &DenseDepthNodelet::watchInputs, this);
  reconfiguration_ = std::make_unique<nodelets::Reconfiguration>(
      pnh, running_params,
      [this](const nodelets::NodeParameters& p) {
        pending_settings_.put(p);
        std::lock_guard<std::mutex> lock(state_mutex_);
        health_->setThresholds(p.health);
      },
      [this](const std::string& e) { NODELET_ERROR("reconfiguration refused, keeping the running values: %s", e.c_str()); });
  worker_ = std::thread(&DenseDepthNodelet::workerLoop, this);
}

void DenseDepthNodelet::applyReconfiguration() {
  if (const std::optional<nodelets::NodeParameters> p = pending_settings_.tryTake()) {
    processor_->setOptions(nodelets::frameOptionsOf(*p));
    points_ = {p->points_decimation, p->points_max_range};
  }
}

void DenseDepthNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = outputs_ && outputs_->wanted();
  if (wanted == inputs_->subscribed()) return;
  wanted ? inputs_->subscribe() : inputs_->unsubscribe();
  NODELET_DEBUG("%s", wanted ? "an output has subscribers: subscribed to the inputs" : "no output has subscribers: unsubscribed");
}

void DenseDepthNodelet::workerLoop() {
  while (auto set = slot_.take()) {
    try {
      processSet(*set);
    } catch (const nodelets::StageError& e) {
      // Throttled per kind of problem, so that a second problem of the same stage is not hidden by the first.
      if (throttle(pipeline::problemKey(e.what()), 5.0, e.stage))
        NODELET_ERROR("dropping frame at %.3f: %s", set->left->header.stamp.toSec(), e.what());
    } catch (const std::exception& e) {
      if (throttle("processing")) NODELET_ERROR("dropping frame at %.3f: %s", set->left->header.stamp.toSec(), e.what());
    }
  }
}

void DenseDepthNodelet::watchInputs(const ros::WallTimerEvent&) {
  const pipeline::InputReport r = inputs_->watch(ros::WallTime::now().toSec());
  if (r.level == 0 || !throttle("inputs", 10.0)) return;
  if (r.level >= 2) NODELET_ERROR("%s", r.message.c_str());
  else NODELET_WARN("%s", r.message.c_str());
}

void DenseDepthNodelet::processSet(const nodelets::InputSet& in) {
  const auto t_frame = Clock::now();
  applyReconfiguration();
  FusionStats stats;
  stats.header = in.left->header;
  stats.sync_wait_ms = static_cast<float>((in.received.toSec() - in.left->header.stamp.toSec()) * 1e3);
  const ros::Time& lidar_stamp = in.cloud ? in.cloud->header.stamp : in.sparse->header.stamp;
  if (repeats_.repeated(rosio::nsFromRosTime(in.left->header.stamp), rosio::nsFromRosTime(lidar_stamp))) {
    if (throttle("repeat")) NODELET_WARN("the set at %.3f was processed already: skipping its repeat (same stamps)", lidar_stamp.toSec());
    return;
  }
  const auto t_conversion = Clock::now();
  const nodelets::ConvertedSet set = converter_.convert(in);
  const cv::Mat &left = set.left->image, &right = set.right->image;
  stats.conversion_ms = pipeline::msSince(t_conversion);
  const pipeline::FrameResult* result = nullptr;
  if (in.cloud) {
    const auto t_tf = Clock::now();
    Eigen::Isometry3d T_cam_lidar;
    std::string error;
    if (!extrinsic_->lookup(in.cloud->header.frame_id, in.left->header.frame_id, in.cloud->header.stamp, T_cam_lidar, error)) {
      if (throttle("tf")) NODELET_WARN("%s", error.c_str());
      return;
    }
    stats.tf_ms = pipeline::msSince(t_tf);
    result = &processor_->process(left, right, set.points, StereoLidarRig{set.camera, T_cam_lidar});
    if (const std::string problem = pipeline::cloudProblem(result->counts); !problem.empty() && throttle(pipeline::problemKey(problem)))
      NODELET_WARN("%s", problem.c_str());
  } else {
    result = nodelets::stage("sparse depth", [&] { return &processor_->processSparse(left, right, set.sparse, set.camera); });
    if (const std::string problem = pipeline::sparseDepthProblem(set.sparse); !problem.empty() && throttle("empty sparse"))
      NODELET_WARN("%s", problem.c_str());
  }
  const pipeline::FrameResult& r = *result;
  if (!r.sky_fallback.empty() && throttle("sky fallback"))
    NODELET_WARN("no LiDAR return in this frame: depth is blanked above %s, not the top ring", r.sky_fallback.c_str());
  const std_msgs::Header& header = in.left->header;  // every output carries the left image's stamp and frame
  if (outputs_->publish(header, *in.left_info, r, left, set.camera, processor_->engine().config().maxDisparity(), points_, stats))
    diagnostics_->depthPublished(header.stamp);
  nodelets::setFrameStats(r, slot_.dropped(), processor_->engine().device().str(), stats);
  if (adapter_) nodelets::setAdaptationStats(adapter_->state(), stats);
  stats.total_ms = pipeline::msSince(t_frame);
  outputs_->publishStats(stats);
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    // Left stamp -> all outputs out, in double: ros::Duration throws for a stamp far from now (sec 4294967295).
    figures_.last_latency_ms = (ros::Time::now().toSec() - header.stamp.toSec()) * 1e3;
    figures_.saturated_fraction = r.saturated_fraction;
    health_->published(figures_.last_latency_ms * 1e-3);
    ++figures_.frames;
  }
  if (adapter_) adapter_->offer(nodelets::adaptationFrame(rosio::nsFromRosTime(header.stamp), left, right, r.sparse,
                                                         set.camera));  // copied when taken; never waits
}

void DenseDepthNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const bool listening = inputs_->subscribed();
  const pipeline::InputReport inputs = inputs_->watch(ros::WallTime::now().toSec());
  std::lock_guard<std::mutex> lock(state_mutex_);
  const std::uint64_t dropped = slot_.dropped();
  nodelets::addPipelineStatus(health_->assess(dropped, listening, {{inputs.level, inputs.message}, {1, inputs_->transportError()}}),
                              figures_, dropped, processor_->engine().device().str(), stat);
  if (adapter_) nodelets::addAdaptationDiagnostics(adapter_->state(), stat);
}

}  // namespace listereo

PLUGINLIB_EXPORT_CLASS(listereo::DenseDepthNodelet, nodelet::Nodelet)
