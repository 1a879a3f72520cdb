// listereo/DenseDepthNodelet: left/right rectified images + camera_info + a Velodyne cloud (or a
// sparse depth image) -> LiStereo dense depth, disparity, confidence, an XYZRGB cloud and stats.
// Inference runs in a worker thread fed by a one-slot latest-frame queue (see LatestSlot).

#include <array>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <boost/thread/recursive_mutex.hpp>
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/publisher.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <stereo_msgs/DisparityImage.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_listener.h>

#include "dense_depth_processor.h"
#include "listereo/FusionStats.h"
#include "listereo/core/write_signals.h"
#include "listereo/rosio/conversions.h"
#include "listereo/rosio/stereo_lidar_sync.h"
#include "input_checks.h"
#include "input_watchdog.h"
#include "latest_slot.h"
#include "online_adaptation.h"
#include "output_messages.h"
#include "parameter_server.h"
#include "pipeline_health.h"
#include "transport_check.h"

namespace listereo {

using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::ImageConstPtr;
using sensor_msgs::PointCloud2ConstPtr;
using Clock = std::chrono::steady_clock;

namespace {
// [ms] since `t`: a stage's time for FusionStats.
float msSince(Clock::time_point t) { return std::chrono::duration<float, std::milli>(Clock::now() - t).count(); }
}  // namespace

class DenseDepthNodelet : public nodelet::Nodelet {
 public:
  ~DenseDepthNodelet() override {
    reconfigure_server_.reset();  // no reconfigure() while the members it touches go
    slot_.close();
    if (worker_.joinable()) worker_.join();
    if (adapter_) adapter_->stop();  // saves the adapted weights; publishes into the Engine, so before it goes
  }

 private:
  // One synchronized input set; exactly one of cloud / sparse is set.
  struct InputSet {
    ImageConstPtr left, right, sparse;
    CameraInfoConstPtr left_info, right_info;
    PointCloud2ConstPtr cloud;
    ros::Time received;  // when the synchronizer completed the set (ROS time: sim time during replay)
  };

  void onInit() override;
  void connectCb();
  void connectSync();  // once: filters -> synchronizer -> slot
  void subscribe();
  void unsubscribe();
  void workerLoop();
  void processSet(const InputSet& in);
  bool lookupExtrinsic(const std::string& lidar_frame, const std::string& camera_frame, const ros::Time& stamp,
                       Eigen::Isometry3d& T_cam_lidar);
  /// @param frame_start when the worker took the set (FusionStats::total_ms)
  void publish(const InputSet& in, const cv::Mat& left_bgr, const StereoCamera& camera,
               const nodelets::DenseDepthResult& r, Clock::time_point frame_start, FusionStats& stats);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void watchInputs(const ros::WallTimerEvent&);
  /// dynamic_reconfigure: the new values through the start-up checks (checkReconfiguration); a refused
  /// request is reported and answered with the running values.
  void reconfigure(ListereoNodeConfig& config, std::uint32_t level);
  void applyReconfiguration();  // worker thread, between frames
  /// True when a report may be logged (nodelets::ReportThrottle): at most once per `period` for each
  /// problem key and a few times per period for each stage, so that different problems are each
  /// reported while a repeated one, or one with a new frame_id each frame, is throttled (ROS's
  /// *_THROTTLE throttles per call site).
  bool throttle(const std::string& stage, const std::string& key, double period = 5.0);
  bool throttle(const std::string& key, double period = 5.0) { return throttle(key, key, period); }

  // Parameters
  bool lidar_is_cloud_ = true;
  ros::Duration tf_timeout_;
  int decimation_ = 2;
  double points_max_range_ = 80.0;
  ros::SubscribeOptions sub_options_;
  std::string transport_;
  // Run-time parameters (dynamic_reconfigure): the values in force, the last accepted request, and
  // the settings the worker takes up before its next frame.
  nodelets::ParamValues running_params_;
  ListereoNodeConfig accepted_config_ = ListereoNodeConfig::__getDefault__();
  std::mutex settings_mutex_;
  std::optional<nodelets::NodeParameters> pending_settings_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<ListereoNodeConfig>> reconfigure_server_;

  std::unique_ptr<image_transport::ImageTransport> it_;
  std::unique_ptr<nodelets::DenseDepthProcessor> processor_;
  std::unique_ptr<train::OnlineAdapter> adapter_;  // online_adaptation: fine-tunes the Engine's weights
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;

  // Inputs (created while someone listens to an output)
  ros::NodeHandle in_nh_;
  ros::SubscriberStatusCallback connect_cb_;
  std::mutex connect_mutex_;
  bool subscribed_ = false;
  listereo::rosio::SyncPolicy sync_policy_;
  image_transport::SubscriberFilter sub_left_, sub_right_, sub_sparse_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> sub_left_info_, sub_right_info_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> sub_cloud_;
  std::unique_ptr<listereo::rosio::StereoLidarSync<sensor_msgs::PointCloud2>> cloud_sync_;
  std::unique_ptr<listereo::rosio::StereoLidarSync<sensor_msgs::Image>> sparse_sync_;

  // Outputs
  image_transport::CameraPublisher pub_depth_;
  image_transport::Publisher pub_confidence_, pub_sparse_;
  ros::Publisher pub_disparity_, pub_points_, pub_stats_;
  std::unique_ptr<diagnostic_updater::Updater> diagnostics_;
  std::unique_ptr<diagnostic_updater::TimeStampStatus> depth_stamp_;
  std::unique_ptr<nodelets::PipelineHealth> health_;  // rate, drops, latency in wall time (guarded by stats_mutex_)
  std::string transport_error_;                        // set when the requested image transport is missing
  ros::WallTimer diagnostics_timer_;

  // Worker
  nodelets::LatestSlot<InputSet> slot_;
  std::thread worker_;
  std::mutex stats_mutex_;
  double last_latency_ms_ = 0;
  double last_saturated_fraction_ = 0;
  std::uint64_t frames_done_ = 0;

  std::mutex throttle_mutex_;
  nodelets::ReportThrottle throttle_;
  std::set<std::string> distortion_noted_;  // frame ids whose non-zero D was noted (worker thread only)

  // Input watchdog: names an input that never arrived or stopped, or sets that never form (input_watchdog.h).
  std::unique_ptr<nodelets::InputWatchdog> watchdog_;
  ros::WallTimer watchdog_timer_;
  nodelets::RepeatFilter repeats_;  // worker thread only

  // Cached per (lidar frame, camera frame) when the transform is static (a rigid LiDAR-camera mount)
  bool extrinsic_static_ = true;
  std::map<std::pair<std::string, std::string>, Eigen::Isometry3d> extrinsic_cache_;
};

void DenseDepthNodelet::onInit() {
  ignoreWriteSignals();  // the adapted weights' write past a file-size limit fails instead of killing the manager
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  in_nh_ = nh;
  it_ = std::make_unique<image_transport::ImageTransport>(nh);

  // Parameters: every value checked before anything starts (node_parameters.h).
  running_params_ = nodelets::privateParameters(pnh);
  const nodelets::ParameterReport checked =
      nodelets::checkNodeParameters(running_params_, std::thread::hardware_concurrency());
  for (const std::string& w : checked.warnings) NODELET_WARN("%s", w.c_str());
  if (!checked.ok()) {
    std::string all;
    for (const std::string& e : checked.errors) {
      NODELET_FATAL("invalid parameter %s", e.c_str());
      all += (all.empty() ? "" : "; ") + e;
    }
    throw std::invalid_argument("invalid parameters: " + all);  // refused at start-up, not run with defaults
  }
  const nodelets::NodeParameters& param = checked.values;

  // Network
  net::EngineOptions engine_options;
  const std::string& model = param.model;
  engine_options.device = param.device;
  engine_options.threads = param.threads;
  engine_options.anchoring.enabled = param.pipeline.anchoring.enabled;
  engine_options.precision = param.precision;
  engine_options.double_buffered = param.online_adaptation;  // off: the single-copy Engine, as before
  try {
    processor_ = std::make_unique<nodelets::DenseDepthProcessor>(std::make_unique<net::Engine>(model, engine_options),
                                                                 param.pipeline.projection, param.pipeline.mask_above_scan);
  } catch (const std::exception& e) {
    NODELET_FATAL("cannot load the LiStereo model '%s': %s", model.c_str(), e.what());
    throw;  // a node without its model is useless: fail loudly at start-up, not per frame
  }
  NODELET_INFO("LiStereo model %s on %s%s", model.c_str(), processor_->engine().device().str().c_str(),
               engine_options.anchoring.enabled ? ", anchored to the LiDAR returns" : "");
  if (param.online_adaptation) {
    train::OnlineAdaptationOptions adaptation;
    adaptation.adaptation.train.threads = 0;  // the adapter thread's count is adaptation_threads
    adaptation.period = param.adaptation_period;
    adaptation.threads = param.adaptation_threads;
    adaptation.save_period_s = param.adaptation_save_period;
    adaptation.output = param.adaptation_output;
    adaptation.model_path = model;
    adaptation.metadata = processor_->engine().checkpoint().metadata;
    net::Engine& engine = processor_->engine();
    try {
      adapter_ = std::make_unique<train::OnlineAdapter>(
          engine.model(), adaptation, [&engine](const net::LiStereoNet& w) { engine.publish(w); },
          [this](const std::string& line) { NODELET_WARN_THROTTLE(10.0, "%s", line.c_str()); });
    } catch (const std::exception& e) {
      NODELET_FATAL("cannot start the online adaptation: %s", e.what());
      throw;
    }
    NODELET_INFO("online adaptation: a step on every %d-th synced frame, %d thread(s), saved to %s", param.adaptation_period,
                 param.adaptation_threads, param.adaptation_output.empty() ? "nowhere" : param.adaptation_output.c_str());
  }

  // Inputs and sync
  lidar_is_cloud_ = param.lidar_input == "cloud";
  sync_policy_ = listereo::rosio::SyncPolicy::from(param.pipeline.sync);
  transport_ = param.image_transport;
  tf_timeout_ = ros::Duration(param.tf_timeout);
  extrinsic_static_ = param.static_extrinsic;
  decimation_ = param.points_decimation;
  points_max_range_ = param.points_max_range;
  // Named with the topics they resolve to (remaps included): the user sees which remap is wrong.
  auto input = [&](const char* what, const char* topic) { return std::string(what) + " (" + nh.resolveName(topic) + ")"; };
  watchdog_ = std::make_unique<nodelets::InputWatchdog>(
      std::vector<std::string>{input("left image", "left/image_rect_color"), input("left camera_info", "left/camera_info"),
                               input("right image", "right/image_rect_color"), input("right camera_info", "right/camera_info"),
                               lidar_is_cloud_ ? input("LiDAR cloud", "velodyne_points") : input("sparse depth", "sparse_depth_in")},
      3.0);  // [s] of silence; with the 1 s diagnostic period a missing input is on /diagnostics within 4 s

  connectSync();
  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);

  // Before any subscription: a missing transport plugin would throw from subscribe() inside a
  // connect callback and abort the whole nodelet manager (transport_check.h).
  const nodelets::TransportChoice transport = nodelets::chooseTransport(transport_, it_->getLoadableTransports());
  transport_ = transport.transport;
  transport_error_ = transport.error;
  if (!transport_error_.empty()) NODELET_ERROR("%s", transport_error_.c_str());

  // Outputs; the connect callbacks drive the lazy subscription.
  connect_cb_ = boost::bind(&DenseDepthNodelet::connectCb, this);
  const image_transport::SubscriberStatusCallback it_cb = boost::bind(&DenseDepthNodelet::connectCb, this);
  std::lock_guard<std::mutex> lock(connect_mutex_);
  pub_depth_ = it_->advertiseCamera("depth/image", 1, it_cb, it_cb, connect_cb_, connect_cb_);
  pub_confidence_ = it_->advertise("confidence/image", 1, it_cb, it_cb);
  pub_sparse_ = it_->advertise("sparse_depth/image", 1, it_cb, it_cb);
  pub_disparity_ = nh.advertise<stereo_msgs::DisparityImage>("disparity", 1, connect_cb_, connect_cb_);
  pub_points_ = nh.advertise<sensor_msgs::PointCloud2>("points", 1, connect_cb_, connect_cb_);
  pub_stats_ = nh.advertise<FusionStats>("stats", 10, connect_cb_, connect_cb_);

  diagnostics_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  diagnostics_->setHardwareID(processor_->engine().device().str());
  diagnostics_->add("LiStereo pipeline", this, &DenseDepthNodelet::diagnose);
  health_ = std::make_unique<nodelets::PipelineHealth>(param.health);
  processor_->setMaskSaturated(param.mask_saturated);  // before the worker starts
  processor_->setMinConfidence(param.min_confidence);
  if (!processor_->confidenceIsProbability() && (param.min_confidence > 0 || param.pipeline.mask_above_scan.min_confidence > 0))
    NODELET_WARN("~min_confidence and ~mask_above_scan_min_confidence are off: %s has no validity head (its confidence "
                 "is the depth spread, which ranks pixels but states no probability)", param.model.c_str());
  depth_stamp_ = std::make_unique<diagnostic_updater::TimeStampStatus>(diagnostic_updater::TimeStampStatusParam(-1, 5));
  diagnostics_->add(*depth_stamp_);
  // Wall timer and force_update: under /clock, ROS timers and Updater::update() stop with the bag.
  diagnostics_timer_ =
      nh.createWallTimer(ros::WallDuration(1.0), [this](const ros::WallTimerEvent&) { diagnostics_->force_update(); });

  watchdog_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &DenseDepthNodelet::watchInputs, this);  // not /clock
  // Starts from the values on the parameter server (those just checked) and calls reconfigure() once.
  reconfigure_server_ =
      std::make_unique<dynamic_reconfigure::Server<ListereoNodeConfig>>(reconfigure_mutex_, pnh);
  reconfigure_server_->setCallback(
      [this](ListereoNodeConfig& config, std::uint32_t level) { reconfigure(config, level); });
  worker_ = std::thread(&DenseDepthNodelet::workerLoop, this);
}

void DenseDepthNodelet::reconfigure(ListereoNodeConfig& config, std::uint32_t) {
  const nodelets::ParamValues changes = nodelets::paramValuesOf(config);
  const nodelets::ParameterReport checked =
      nodelets::checkReconfiguration(running_params_, changes, std::thread::hardware_concurrency());
  if (!checked.ok()) {
    for (const std::string& e : checked.errors)
      NODELET_ERROR("reconfiguration refused, keeping the running values: %s", e.c_str());
    config = accepted_config_;  // the server answers and publishes what runs
    return;
  }
  for (const auto& [name, value] : changes) running_params_[name] = value;
  accepted_config_ = config;
  {
    std::lock_guard<std::mutex> lock(settings_mutex_);
    pending_settings_ = checked.values;
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  health_->setThresholds(checked.values.health);
}

void DenseDepthNodelet::applyReconfiguration() {
  std::optional<nodelets::NodeParameters> p;
  {
    std::lock_guard<std::mutex> lock(settings_mutex_);
    p.swap(pending_settings_);
  }
  if (!p) return;
  processor_->setPipeline(p->pipeline);
  processor_->setMaskSaturated(p->mask_saturated);
  processor_->setMinConfidence(p->min_confidence);
  decimation_ = p->points_decimation;
  points_max_range_ = p->points_max_range;
}

void DenseDepthNodelet::connectCb() {
  std::lock_guard<std::mutex> lock(connect_mutex_);
  const bool wanted = pub_depth_.getNumSubscribers() || pub_confidence_.getNumSubscribers() ||
                      pub_sparse_.getNumSubscribers() || pub_disparity_.getNumSubscribers() ||
                      pub_points_.getNumSubscribers() || pub_stats_.getNumSubscribers();
  if (wanted && !subscribed_) subscribe();
  else if (!wanted && subscribed_) unsubscribe();
}

void DenseDepthNodelet::connectSync() {
  auto enqueue = [this](InputSet s) {
    s.received = ros::Time::now();
    watchdog_->synchronized(ros::WallTime::now().toSec());
    slot_.put(std::move(s));
  };
  // Arrival times per input, for the watchdog that names a missing input.
  auto stamp_input = [this](int i) { watchdog_->received(static_cast<std::size_t>(i), ros::WallTime::now().toSec()); };
  sub_left_.registerCallback(boost::function<void(const ImageConstPtr&)>([=](const ImageConstPtr&) { stamp_input(0); }));
  sub_left_info_.registerCallback(
      boost::function<void(const CameraInfoConstPtr&)>([=](const CameraInfoConstPtr&) { stamp_input(1); }));
  sub_right_.registerCallback(boost::function<void(const ImageConstPtr&)>([=](const ImageConstPtr&) { stamp_input(2); }));
  sub_right_info_.registerCallback(
      boost::function<void(const CameraInfoConstPtr&)>([=](const CameraInfoConstPtr&) { stamp_input(3); }));
  if (lidar_is_cloud_) {
    sub_cloud_.registerCallback(
        boost::function<void(const PointCloud2ConstPtr&)>([=](const PointCloud2ConstPtr&) { stamp_input(4); }));
    cloud_sync_ = std::make_unique<listereo::rosio::StereoLidarSync<sensor_msgs::PointCloud2>>(sync_policy_);
    cloud_sync_->connectInput(sub_left_, sub_left_info_, sub_right_, sub_right_info_, sub_cloud_);
    cloud_sync_->registerCallback([enqueue](const ImageConstPtr& l, const CameraInfoConstPtr& li, const ImageConstPtr& r,
                                            const CameraInfoConstPtr& ri, const PointCloud2ConstPtr& c) {
      enqueue({l, r, nullptr, li, ri, c, {}});
    });
  } else {
    sub_sparse_.registerCallback(boost::function<void(const ImageConstPtr&)>([=](const ImageConstPtr&) { stamp_input(4); }));
    sparse_sync_ = std::make_unique<listereo::rosio::StereoLidarSync<sensor_msgs::Image>>(sync_policy_);
    sparse_sync_->connectInput(sub_left_, sub_left_info_, sub_right_, sub_right_info_, sub_sparse_);
    sparse_sync_->registerCallback([enqueue](const ImageConstPtr& l, const CameraInfoConstPtr& li,
                                             const ImageConstPtr& r, const CameraInfoConstPtr& ri,
                                             const ImageConstPtr& s) { enqueue({l, r, s, li, ri, nullptr, {}}); });
  }
}

void DenseDepthNodelet::subscribe() {
  // transport_ is ~image_transport as checked in onInit: the hints must not read the parameter again
  // (their default parameter name), or a missing plugin would be asked for after all.
  const image_transport::TransportHints hints(transport_, ros::TransportHints(), getPrivateNodeHandle(),
                                              "listereo_unused_image_transport");
  const std::uint32_t q = sync_policy_.queue_size;
  sub_left_.subscribe(*it_, "left/image_rect_color", q, hints);
  sub_right_.subscribe(*it_, "right/image_rect_color", q, hints);
  sub_left_info_.subscribe(in_nh_, "left/camera_info", q);
  sub_right_info_.subscribe(in_nh_, "right/camera_info", q);
  if (lidar_is_cloud_) sub_cloud_.subscribe(in_nh_, "velodyne_points", q);
  else sub_sparse_.subscribe(*it_, "sparse_depth_in", q, hints);
  subscribed_ = true;
  NODELET_DEBUG("an output has subscribers: subscribing to the inputs");
}

void DenseDepthNodelet::unsubscribe() {
  sub_left_.unsubscribe();
  sub_right_.unsubscribe();
  sub_left_info_.unsubscribe();
  sub_right_info_.unsubscribe();
  sub_cloud_.unsubscribe();
  sub_sparse_.unsubscribe();
  subscribed_ = false;
  NODELET_DEBUG("no output has subscribers: unsubscribed from the inputs");
}

bool DenseDepthNodelet::throttle(const std::string& stage, const std::string& key, double period) {
  std::lock_guard<std::mutex> lock(throttle_mutex_);
  return throttle_.admit(stage, key, ros::WallTime::now().toSec(), period);
}

// Bad input never stops the node: each stage that can fail names itself, the problem is
// reported (throttled per stage), and the worker waits for the next frame.
struct StageError : std::runtime_error {
  StageError(const std::string& stage, const std::string& what) : std::runtime_error(what), stage(stage) {}
  std::string stage;
};

template <class F>
auto stage(const char* name, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    throw StageError(name, std::string(name) + ": " + e.what());
  }
}

void DenseDepthNodelet::workerLoop() {
  while (auto set = slot_.take()) {
    try {
      processSet(*set);
    } catch (const StageError& e) {
      // Throttled per kind of problem, so that a second problem of the same stage is not hidden by the first.
      if (throttle(e.stage, nodelets::problemKey(e.what())))
        NODELET_ERROR("dropping frame at %.3f: %s", set->left->header.stamp.toSec(), e.what());
    } catch (const std::exception& e) {
      if (throttle("processing")) NODELET_ERROR("dropping frame at %.3f: %s", set->left->header.stamp.toSec(), e.what());
    }
  }
}

void DenseDepthNodelet::watchInputs(const ros::WallTimerEvent&) {
  const double now = ros::WallTime::now().toSec();
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    watchdog_->listening(subscribed_, now);
  }
  const nodelets::InputReport r = watchdog_->check(now);
  if (r.level == 0 || !throttle("inputs", 10.0)) return;
  if (r.level >= 2) NODELET_ERROR("%s", r.message.c_str());
  else NODELET_WARN("%s", r.message.c_str());
}

bool DenseDepthNodelet::lookupExtrinsic(const std::string& lidar_frame, const std::string& camera_frame,
                                        const ros::Time& stamp, Eigen::Isometry3d& T_cam_lidar) {
  const auto key = std::make_pair(lidar_frame, camera_frame);
  if (extrinsic_static_) {
    const auto it = extrinsic_cache_.find(key);
    if (it != extrinsic_cache_.end()) {
      T_cam_lidar = it->second;
      return true;
    }
  }
  try {
    const auto tf = tf_buffer_->lookupTransform(camera_frame, lidar_frame, stamp, tf_timeout_);
    T_cam_lidar = tf2::transformToEigen(tf);
  } catch (const tf2::TransformException& e) {
    if (throttle("tf"))
      NODELET_WARN("no transform %s -> %s at %.3f (tf_timeout %.2f s), dropping the frame: %s", lidar_frame.c_str(),
                   camera_frame.c_str(), stamp.toSec(), tf_timeout_.toSec(), e.what());
    return false;
  }
  if (extrinsic_static_) {
    if (extrinsic_cache_.size() >= 64) extrinsic_cache_.clear();  // frame ids come from messages: bounded
    extrinsic_cache_[key] = T_cam_lidar;
  }
  return true;
}

void DenseDepthNodelet::processSet(const InputSet& in) {
  const auto t_frame = Clock::now();
  applyReconfiguration();
  FusionStats stats;
  stats.header = in.left->header;
  stats.sync_wait_ms = static_cast<float>((in.received.toSec() - in.left->header.stamp.toSec()) * 1e3);
  const ros::Time& lidar_stamp = in.cloud ? in.cloud->header.stamp : in.sparse->header.stamp;
  if (repeats_.repeated(listereo::rosio::nsFromRosTime(in.left->header.stamp), listereo::rosio::nsFromRosTime(lidar_stamp))) {
    if (throttle("repeat"))
      NODELET_WARN("the set at %.3f was processed already: skipping its repeat (same stamps)", lidar_stamp.toSec());
    return;
  }
  const auto t_conversion = Clock::now();

  // bgr8 images are the messages' own bytes (cv_bridge::toCvShare), held by `in` until the outputs are out.
  const cv_bridge::CvImageConstPtr left_image =
      stage("left image", [&] { return listereo::rosio::colorImageShare(in.left); });
  const cv_bridge::CvImageConstPtr right_image =
      stage("right image", [&] { return listereo::rosio::colorImageShare(in.right); });
  const cv::Mat& left = left_image->image;
  const cv::Mat& right = right_image->image;
  const StereoCamera camera = stage("camera_info", [&] {
    return listereo::rosio::stereoCameraFromInfos(*in.left_info, *in.right_info);
  });
  for (const auto* info : {in.left_info.get(), in.right_info.get()}) {
    const std::string note = listereo::rosio::distortionProblem(*info);
    if (!note.empty() && distortion_noted_.size() < 64 && distortion_noted_.insert(info->header.frame_id).second)
      NODELET_INFO("%s", note.c_str());  // once per frame id: image_pipeline's rectified topics all have it
  }
  stage("image size", [&] {
    if (left.size() != camera.size || right.size() != camera.size)
      throw std::invalid_argument("left " + std::to_string(left.cols) + "x" + std::to_string(left.rows) + " and right " +
                                  std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                                  " images do not both match camera_info's " + std::to_string(camera.size.width) +
                                  "x" + std::to_string(camera.size.height));
  });

  const nodelets::DenseDepthResult* result = nullptr;
  if (in.cloud) {
    const PointBuffer points = stage("cloud", [&] { return listereo::rosio::pointBufferFromCloud(*in.cloud); });
    // Before any tf lookup: tf2 would print an error on every poll of a lookup with a bad id.
    stage("frame_id", [&] {
      for (const auto& [what, id] : {std::make_pair("cloud", in.cloud->header.frame_id),
                                     std::make_pair("left image", in.left->header.frame_id)})
        if (const std::string problem = nodelets::frameIdProblem(what, id); !problem.empty())
          throw std::invalid_argument(problem);
    });
    stats.conversion_ms = msSince(t_conversion);
    const auto t_tf = Clock::now();
    Eigen::Isometry3d T_cam_lidar;
    if (!lookupExtrinsic(in.cloud->header.frame_id, in.left->header.frame_id, in.cloud->header.stamp, T_cam_lidar))
      return;
    stats.tf_ms = msSince(t_tf);
    result = &processor_->process(left, right, points, StereoLidarRig{camera, T_cam_lidar});
    const ProjectionCounts& c = result->counts;
    if (c.total == 0 && throttle("empty cloud"))
      NODELET_WARN("empty cloud (0 points): this frame's depth comes from stereo alone");
    else if (c.total > 0 && c.in_image == 0 && throttle("no lidar in image"))
      NODELET_WARN("cloud of %zu points (%zu NaN/Inf, %zu out of range, %zu behind the camera, %zu outside the image) "
                   "put no LiDAR depth into the image: this frame's depth comes from stereo alone",
                   c.total, c.non_finite, c.out_of_range, c.behind, c.outside_image);
  } else {
    const cv::Mat sparse = stage("sparse depth", [&] { return listereo::rosio::depthImageFromMsg(*in.sparse); });
    stats.conversion_ms = msSince(t_conversion);
    result = stage("sparse depth", [&] { return &processor_->processSparse(left, right, sparse, camera); });
    if (const std::string problem = nodelets::sparseDepthProblem(sparse); !problem.empty() && throttle("empty sparse"))
      NODELET_WARN("%s", problem.c_str());
  }
  if (!result->sky_fallback.empty() && throttle("sky fallback"))
    NODELET_WARN("no LiDAR return in this frame: depth is blanked above %s instead of the scan's top ring",
                 result->sky_fallback.c_str());
  publish(in, left, camera, *result, t_frame, stats);
  if (adapter_) {  // copies the frame when it takes it; never waits for the adapter
    data::TrainingSample frame;
    frame.stamp_ns = listereo::rosio::nsFromRosTime(in.left->header.stamp);
    frame.left = left;
    frame.right = right;
    frame.sparse = result->sparse;
    frame.camera = camera;
    adapter_->offer(frame);
  }
}

void DenseDepthNodelet::publish(const InputSet& in, const cv::Mat& left_bgr, const StereoCamera& camera,
                                const nodelets::DenseDepthResult& r, Clock::time_point frame_start,
                                FusionStats& stats) {
  const auto t0 = Clock::now();
  const std_msgs::Header& header = in.left->header;  // every output carries the left image's stamp and frame
  if (pub_depth_.getNumSubscribers()) {
    pub_depth_.publish(listereo::rosio::depthImageToMsg(r.depth, header), *in.left_info);
    depth_stamp_->tick(header.stamp);
  }
  if (pub_confidence_.getNumSubscribers()) pub_confidence_.publish(nodelets::floatImageMsg(r.confidence, header));
  if (pub_sparse_.getNumSubscribers()) pub_sparse_.publish(listereo::rosio::depthImageToMsg(r.sparse, header));
  stats.depth_msg_ms = msSince(t0);
  const auto t_disparity = Clock::now();
  if (pub_disparity_.getNumSubscribers())
    pub_disparity_.publish(nodelets::disparityMsg(r.disparity, camera, processor_->engine().config().maxDisparity(), header));
  stats.disparity_msg_ms = msSince(t_disparity);
  const auto t_points = Clock::now();
  if (pub_points_.getNumSubscribers())
    pub_points_.publish(nodelets::pointsMsg(r.depth, left_bgr, camera, decimation_, points_max_range_, header));
  stats.points_msg_ms = msSince(t_points);
  stats.publishing_ms = msSince(t0);
  stats.projection_ms = static_cast<float>(r.timings.projection_ms);
  const net::EngineTimings& e = r.timings.engine;
  stats.preprocessing_ms = static_cast<float>(e.preprocessing_ms);
  stats.network_ms = static_cast<float>(e.network_ms);
  stats.confidence_ms = static_cast<float>(e.confidence_ms);
  stats.output_ms = static_cast<float>(e.output_ms);
  stats.anchoring_ms = static_cast<float>(e.anchoring_ms);
  stats.mask_ms = static_cast<float>(r.timings.mask_ms);
  stats.lidar_points_in_image = static_cast<std::uint32_t>(r.counts.in_image);
  stats.sparse_density = static_cast<float>(cv::countNonZero(r.sparse) / static_cast<double>(r.sparse.total()));
  stats.above_scan_fraction = static_cast<float>(r.above_scan_fraction);
  stats.frames_dropped = slot_.dropped();
  stats.device = processor_->engine().device().str();
  if (adapter_) nodelets::setAdaptationStats(adapter_->state(), stats);
  stats.total_ms = msSince(frame_start);
  pub_stats_.publish(stats);

  std::lock_guard<std::mutex> lock(stats_mutex_);
  // Left stamp -> all outputs out, in double: a stamp far from now (sec 4294967295) is beyond the
  // range of ros::Duration, whose subtraction throws and lost the frame's stats.
  last_latency_ms_ = (ros::Time::now().toSec() - header.stamp.toSec()) * 1e3;
  last_saturated_fraction_ = r.saturated_fraction;
  health_->published(last_latency_ms_ * 1e-3);
  ++frames_done_;
}

void DenseDepthNodelet::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  bool subscribed;
  {
    std::lock_guard<std::mutex> lock(connect_mutex_);
    subscribed = subscribed_;
  }
  const double now = ros::WallTime::now().toSec();
  watchdog_->listening(subscribed, now);
  const nodelets::InputReport inputs = watchdog_->check(now);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  const nodelets::HealthStatus health =
      health_->assess(slot_.dropped(), subscribed, {{inputs.level, inputs.message}, {1, transport_error_}});
  stat.summary(health.level, health.message);
  stat.add("output rate [Hz] (wall clock)", health.rate);
  stat.add("drop ratio", health.drop_ratio);
  stat.add("mean latency [s]", health.latency);
  stat.add("share of pixels at d_max", last_saturated_fraction_);
  stat.add("frames processed", frames_done_);
  stat.add("frames dropped", slot_.dropped());
  stat.add("last latency [ms]", last_latency_ms_);
  stat.add("device", processor_->engine().device().str());
  if (adapter_) nodelets::addAdaptationDiagnostics(adapter_->state(), stat);
}

}  // namespace listereo

PLUGINLIB_EXPORT_CLASS(listereo::DenseDepthNodelet, nodelet::Nodelet)
