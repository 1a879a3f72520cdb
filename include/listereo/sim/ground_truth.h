#pragma once
/// @file The KITTI-like semi-dense ground truth from the dense one.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"
#include "listereo/sim/lidar_model.h"

namespace listereo::sim {

/// KITTI's depth ground truth exists only where its accumulated LiDAR scans reached: this keeps
/// the dense depth on pixels whose 3D point lies inside the LiDAR's vertical field of view
/// (half a beam spacing beyond the outer beams) and within [min_range, max_range] of it, and
/// sets the rest to 0. It does not test whether the LiDAR itself could see the point.
/// @param dense CV_32FC1 [m], 0 = none;  @param T_cam_lidar p_cam = T * p_lidar
/// @param threads rows spread over this many threads, 0 = all cores
cv::Mat semiDenseGroundTruth(const cv::Mat& dense, const StereoCamera& camera, const Eigen::Isometry3d& T_cam_lidar,
                             const LidarModel& lidar, int threads = 0);

}  // namespace listereo::sim
