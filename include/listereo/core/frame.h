#pragma once
/// @file One synchronized stereo + LiDAR frame, ROS-free: what the KITTI importer and the
/// synthetic generator produce, what the bag writer stores and the bag reader gives back.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/kitti_calib.h"

namespace listereo {

/// A LiDAR scan in its own frame (velo_link): x, y, z [m] and intensity per point, and
/// optionally the laser ring (beam index, 0 = lowest) as the velodyne driver publishes it.
struct LidarScan {
  std::vector<float> xyzi;          ///< 4 floats per point
  std::vector<std::uint16_t> ring;  ///< empty, or one per point
  std::size_t size() const { return xyzi.size() / 4; }
};

struct StereoLidarFrame {
  std::int64_t stamp_ns = 0;  ///< capture time of the left image [ns since the epoch]
  cv::Mat left, right;        ///< rectified CV_8UC3 BGR images, calib.camera.size
  LidarScan scan;             ///< may be empty where only a projected depth exists
  cv::Mat depth_sparse;       ///< CV_32FC1 [m], 0 = none: the projected scan (KITTI velodyne_raw), optional
  cv::Mat depth_gt;           ///< CV_32FC1 [m], 0 = none: ground truth, optional
};

/// A sequence: one rig calibration and its frames in time order.
struct StereoLidarSequence {
  KittiStereoCalib calib;
  std::vector<StereoLidarFrame> frames;
};

}  // namespace listereo
