#pragma once
/// @file The simulated recording car: KITTI's camera geometry and Velodyne mount by default,
/// and the trajectory along the street.

#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_lidar_rig.h"

namespace listereo::sim {

struct CameraOptions {
  cv::Size size{1242, 375};       ///< [px]
  double fx = 721.5377;           ///< focal length, fx = fy [px]
  double cx = 609.5593, cy = 172.854;  ///< principal point [px]
  double baseline = 0.54;         ///< left to right optical centre [m]
  double height = 1.65;           ///< left optical centre above the road [m]
  double noise_sigma = 1.0;       ///< sensor noise [8-bit levels]

  /// KITTI's rectified colour cameras at another image size: fx scales with the width, the
  /// principal point stays at the same fraction of the image (the field of view is kept
  /// horizontally).
  static CameraOptions kitti(const cv::Size& size = {1242, 375});
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Camera 2 (left colour) sits this far to the left of KITTI's camera 0 [m]; the calibration
/// files keep that convention (P_rect_02(0,3) = fx * 0.06).
inline constexpr double kKittiCam2Offset = 0.06;

/// The calibration of the simulated rig: P_rect_02 / P_rect_03 from the camera options through
/// StereoCamera::fromProjections, and T_cam_lidar of KITTI 2011_09_26 (R_rect_00 * [R|T] of
/// calib_velo_to_cam.txt made exactly orthonormal, shifted to camera 2): the HDL-64E is 27 cm
/// behind and 8 cm above camera 0 and turned by under a degree.
StereoLidarRig kittiLikeRig(const CameraOptions& camera);
/// Camera 2's offset from camera 0 in that calibration (kittiLeftOffset of its P_rect_02): what a KITTI
/// folder of the simulated drive (KittiRawDriveWriter) writes.
Eigen::Vector3d kittiLikeLeftOffset(const CameraOptions& camera);

/// The ego vehicle's drive along the street at constant speed, swaying gently in its lane.
struct Trajectory {
  double speed = 9;             ///< [m/s]
  double lane_y = -1.6;         ///< lane centre [m]
  double sway_amplitude = 0.15; ///< lateral [m]
  double sway_period = 8;       ///< [s]
  double sway_phase = 0;        ///< [rad]
  double camera_height = 1.65;  ///< [m]

  /// Pose of the left optical frame in the world at time t [s]: p_world = T * p_cam. The
  /// optical axis points along the direction of travel, level with the road.
  Eigen::Isometry3d cameraPose(double t) const;
};

}  // namespace listereo::sim
