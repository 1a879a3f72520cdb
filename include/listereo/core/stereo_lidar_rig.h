#pragma once
/// @file The sensor rig: a rectified stereo camera and a LiDAR with its pose in the camera.

#include <Eigen/Geometry>

#include "listereo/core/stereo_camera.h"

namespace listereo {

/// What the projection, the network and the evaluator need to know about the sensors. "cam" is
/// the left rectified optical frame (x right, y down, z forward); "lidar" is the scanner's own
/// frame, the one its points are given in:
///     p_cam = T_cam_lidar * p_lidar   [m]
/// Read from KITTI calibration files (core/kitti/calib.h), from a bag's camera_info and
/// /tf_static, or built by the simulator.
struct StereoLidarRig {
  StereoCamera camera;
  Eigen::Isometry3d T_cam_lidar = Eigen::Isometry3d::Identity();
};

}  // namespace listereo
