#pragma once
/// @file The LiDAR -> camera transform of a frame from tf2, cached per (LiDAR frame, camera frame)
/// when the mount is rigid (~static_extrinsic), so that a frame does not wait for tf.

#include <map>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Geometry>
#include <ros/node_handle.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

namespace listereo::nodelets {

class ExtrinsicLookup {
 public:
  /// @param timeout how long a lookup waits for the transform
  ExtrinsicLookup(ros::NodeHandle& nh, bool static_extrinsic, ros::Duration timeout);

  /// T_cam_lidar (p_cam = T * p_lidar) at `stamp`; false with `error` set (the frames, the stamp, the timeout
  /// and tf's reason) when tf has none within the timeout.
  bool lookup(const std::string& lidar_frame, const std::string& camera_frame, const ros::Time& stamp,
              Eigen::Isometry3d& T_cam_lidar, std::string& error);

 private:
  bool static_;
  ros::Duration timeout_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;
  std::map<std::pair<std::string, std::string>, Eigen::Isometry3d> cache_;
};

}  // namespace listereo::nodelets
