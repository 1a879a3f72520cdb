#pragma once
/// @file One synchronized stereo + LiDAR frame, ROS-free: what the KITTI importer and the
/// synthetic generator produce, what the bag writer stores and the bag reader gives back.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/lidar_scan.h"
#include "listereo/core/stereo_lidar_rig.h"

namespace listereo {

struct StereoLidarFrame {
  std::int64_t stamp_ns = 0;  ///< capture time of the left image [ns since the epoch]
  cv::Mat left, right;        ///< rectified CV_8UC3 BGR images, rig.camera.size
  LidarScan scan;             ///< may be empty where only a projected depth exists
  cv::Mat depth_sparse;       ///< CV_32FC1 [m], 0 = none: the projected scan (KITTI velodyne_raw), optional
  cv::Mat depth_gt;           ///< CV_32FC1 [m], 0 = none: ground truth, optional
  /// CV_8UC1, 255 where the ground truth knows there is no surface at all (sky: depth_gt is 0 there, and +Inf,
  /// REP 118's "too far", in the bag's depth_gt message); empty = not known (real data, older bags).
  cv::Mat no_surface;
};

/// A sequence: one rig and its frames in time order.
struct StereoLidarSequence {
  StereoLidarRig rig;
  std::vector<StereoLidarFrame> frames;
};

}  // namespace listereo
