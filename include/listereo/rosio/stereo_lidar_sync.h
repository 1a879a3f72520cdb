#pragma once
/// @file The one time synchronization of a stereo pair and a LiDAR input that the nodelet, the
/// bag reader and the trainer share: message_filters ApproximateTime (default) or ExactTime over
/// left image, left camera_info, right image, right camera_info and the LiDAR input (a
/// PointCloud2, or a sparse depth image for data without scans).

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>

#include <boost/bind/bind.hpp>
#include <boost/function.hpp>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "listereo/core/pipeline_options.h"

namespace listereo::rosio {

/// How the five inputs are matched (the nodelet's parameters `approximate_sync`, `queue_size`,
/// `max_interval`, as in image_pipeline).
struct SyncPolicy {
  bool approximate = true;        ///< ApproximateTime; false: ExactTime (identical stamps)
  std::uint32_t queue_size = 10;  ///< messages kept per input while waiting for a match
  /// ApproximateTime only: largest spread of the five stamps within one set [s]; <= 0: unbounded.
  /// KITTI stamps cameras and scanner within a few ms; its frames are 0.1 s apart.
  double max_interval = 0.05;

  /// The pipeline's sync settings (config/pipeline.yaml, core/pipeline_options.h).
  static SyncPolicy from(const SyncOptions& o) {
    return {o.approximate, static_cast<std::uint32_t>(o.queue_size), o.max_interval};
  }
};

/// A message_filters::Synchronizer of the chosen policy over (left image, left info, right
/// image, right info, Lidar), Lidar = sensor_msgs::PointCloud2 or sensor_msgs::Image (sparse
/// depth). Inputs are any message_filters sources (Subscriber, image_transport::SubscriberFilter,
/// a bag adapter); the callback gets the matched set.
template <class Lidar>
class StereoLidarSync {
 public:
  using LidarConstPtr = boost::shared_ptr<const Lidar>;
  using Callback = std::function<void(const sensor_msgs::ImageConstPtr& left,
                                      const sensor_msgs::CameraInfoConstPtr& left_info,
                                      const sensor_msgs::ImageConstPtr& right,
                                      const sensor_msgs::CameraInfoConstPtr& right_info, const LidarConstPtr& lidar)>;

  /// @throws std::invalid_argument for queue_size 0.
  explicit StereoLidarSync(const SyncPolicy& policy) : policy_(policy) {
    if (policy.queue_size == 0) throw std::invalid_argument("SyncPolicy: queue_size must be at least 1");
    if (policy.approximate) {
      approximate_ = std::make_unique<message_filters::Synchronizer<Approximate>>(Approximate(policy.queue_size));
      if (policy.max_interval > 0)
        approximate_->getPolicy()->setMaxIntervalDuration(ros::Duration(policy.max_interval));
    } else {
      exact_ = std::make_unique<message_filters::Synchronizer<Exact>>(Exact(policy.queue_size));
    }
  }

  template <class F0, class F1, class F2, class F3, class F4>
  void connectInput(F0& left, F1& left_info, F2& right, F3& right_info, F4& lidar) {
    if (approximate_) approximate_->connectInput(left, left_info, right, right_info, lidar);
    else exact_->connectInput(left, left_info, right, right_info, lidar);
  }

  void registerCallback(const Callback& callback) {
    // The Synchronizer calls with nine arguments (the unused ones NullType): a bind drops them.
    using namespace boost::placeholders;
    const auto bound = boost::bind(Signal(callback), _1, _2, _3, _4, _5);
    if (approximate_) approximate_->registerCallback(bound);
    else exact_->registerCallback(bound);
  }

  const SyncPolicy& policy() const { return policy_; }

 private:
  using Approximate = message_filters::sync_policies::ApproximateTime<
      sensor_msgs::Image, sensor_msgs::CameraInfo, sensor_msgs::Image, sensor_msgs::CameraInfo, Lidar>;
  using Exact = message_filters::sync_policies::ExactTime<sensor_msgs::Image, sensor_msgs::CameraInfo,
                                                          sensor_msgs::Image, sensor_msgs::CameraInfo, Lidar>;
  using Signal = boost::function<void(const sensor_msgs::ImageConstPtr&, const sensor_msgs::CameraInfoConstPtr&,
                                      const sensor_msgs::ImageConstPtr&, const sensor_msgs::CameraInfoConstPtr&,
                                      const LidarConstPtr&)>;

  SyncPolicy policy_;
  std::unique_ptr<message_filters::Synchronizer<Approximate>> approximate_;
  std::unique_ptr<message_filters::Synchronizer<Exact>> exact_;
};

}  // namespace listereo::rosio
