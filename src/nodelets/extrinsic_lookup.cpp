#include "extrinsic_lookup.h"

#include <cstdio>

#include <tf2_eigen/tf2_eigen.h>

namespace listereo::nodelets {

ExtrinsicLookup::ExtrinsicLookup(ros::NodeHandle& nh, bool static_extrinsic, ros::Duration timeout)
    : static_(static_extrinsic), timeout_(timeout), listener_(buffer_, nh) {}

bool ExtrinsicLookup::lookup(const std::string& lidar_frame, const std::string& camera_frame, const ros::Time& stamp,
                             Eigen::Isometry3d& T_cam_lidar, std::string& error) {
  const auto key = std::make_pair(lidar_frame, camera_frame);
  if (static_) {
    if (const auto it = cache_.find(key); it != cache_.end()) {
      T_cam_lidar = it->second;
      return true;
    }
  }
  try {
    T_cam_lidar = tf2::transformToEigen(buffer_.lookupTransform(camera_frame, lidar_frame, stamp, timeout_));
  } catch (const tf2::TransformException& e) {
    char head[160];
    std::snprintf(head, sizeof head, " at %.3f (tf_timeout %.2f s), dropping the frame: ", stamp.toSec(), timeout_.toSec());
    error = "no transform " + lidar_frame + " -> " + camera_frame + head + e.what();
    return false;
  }
  if (static_) {
    if (cache_.size() >= 64) cache_.clear();  // frame ids come from messages: bounded
    cache_[key] = T_cam_lidar;
  }
  return true;
}

}  // namespace listereo::nodelets
