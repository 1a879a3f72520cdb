#pragma once
/// @file The nodelet's five inputs (left/right rectified image and camera_info, a Velodyne cloud or a
/// sparse depth image), their image transport, subscriptions, synchronizer (rosio/stereo_lidar_sync.h) and
/// watchdog (pipeline/input_watchdog.h).

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <ros/node_handle.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>

#include "listereo/pipeline/input_watchdog.h"
#include "listereo/rosio/stereo_lidar_sync.h"

namespace listereo::nodelets {

/// One synchronized input set; exactly one of cloud / sparse is set.
struct InputSet {
  sensor_msgs::ImageConstPtr left, right, sparse;
  sensor_msgs::CameraInfoConstPtr left_info, right_info;
  sensor_msgs::PointCloud2ConstPtr cloud;
  ros::Time received;  ///< when the synchronizer completed the set (ROS time: sim time during replay)
};

/// subscribe() and unsubscribe() from one thread at a time (the nodelet's connect_mutex_); subscribed() from any.
class SyncedInputs {
 public:
  using SetCallback = std::function<void(InputSet)>;
  /// @param nh the topics' namespace; `pnh` the node's private one
  /// @param lidar_is_cloud velodyne_points (PointCloud2), else sparse_depth_in (32FC1 Image)
  /// @param transport the images' transport (~image_transport): raw where its plugin is missing (transportError)
  /// @param on_set each synchronized set, `received` stamped
  SyncedInputs(const ros::NodeHandle& nh, const ros::NodeHandle& pnh, bool lidar_is_cloud, const rosio::SyncPolicy& policy,
               const std::string& transport, SetCallback on_set);

  /// Empty, or why the requested transport was replaced by raw. Checked before any subscription: a missing
  /// plugin would throw from subscribe() inside a connect callback and abort the whole nodelet manager.
  const std::string& transportError() const { return transport_error_; }
  void subscribe();
  void unsubscribe();
  bool subscribed() const { return subscribed_.load(); }
  /// The watchdog's report at `now` [s of wall time]: an input that never arrived or stopped, or sets that never
  /// form, named with the topics they resolve to (remaps included: the user sees which remap is wrong).
  pipeline::InputReport watch(double now);
  bool lidarIsCloud() const { return lidar_is_cloud_; }

 private:
  std::vector<std::string> names() const;  // the inputs in the watchdog's order

  ros::NodeHandle nh_, pnh_;
  image_transport::ImageTransport it_;
  std::string transport_, transport_error_;
  bool lidar_is_cloud_;
  std::uint32_t queue_size_;
  std::atomic<bool> subscribed_{false};
  image_transport::SubscriberFilter left_, right_, sparse_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> left_info_, right_info_;
  message_filters::Subscriber<sensor_msgs::PointCloud2> cloud_;
  std::unique_ptr<rosio::StereoLidarSync<sensor_msgs::PointCloud2>> cloud_sync_;
  std::unique_ptr<rosio::StereoLidarSync<sensor_msgs::Image>> sparse_sync_;
  pipeline::InputWatchdog watchdog_;
};

}  // namespace listereo::nodelets
