#pragma once
/// @file What to blank above the scan when a frame has no LiDAR return at all, so that
/// aboveScanMask (core/scan_coverage.h) has no top ring to go by: the mask of the last frame
/// that had returns (the LiDAR's field of view in the image does not move on a rigid mount), or,
/// before any such frame, everything above the horizon (the LiDAR's horizontal plane at infinity
/// seen from the camera, which sets its pitch).

#include <string>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo::pipeline {

/// Row [px] (may lie outside the image) where the LiDAR's forward horizontal direction (its x
/// axis) projects into the camera; the principal point's row when that direction does not point
/// in front of the camera. p_cam = T_cam_lidar * p_lidar.
double horizonRow(const StereoCamera& camera, const Eigen::Isometry3d& T_cam_lidar);

class SkyFallback {
 public:
  /// The above-scan mask of a frame that had returns (CV_8UC1, 255 = blank).
  void remember(const cv::Mat& mask) { last_ = mask.clone(); }
  /// The mask for a frame without returns of `size`: the remembered one when it has that size,
  /// else 255 on the rows above `horizon_row`. `source` (optional) says which.
  cv::Mat maskWithoutReturns(const cv::Size& size, double horizon_row, std::string* source = nullptr) const;

 private:
  cv::Mat last_;
};

}  // namespace listereo::pipeline
