#pragma once
/// @file KITTI calibration files, read into and written from a StereoLidarRig: raw-drive
/// (calib_cam_to_cam.txt, calib_velo_to_cam.txt) and object-format (calib.txt with P2, P3,
/// R0_rect, Tr_velo_to_cam). KITTI's "velo" is the rig's LiDAR, its camera 2 the rig's left camera.

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_lidar_rig.h"

namespace listereo {

/// A "key: v1 v2 ..." calibration file. Non-numeric values (calib_time) are kept as text
/// and only rejected when asked for as numbers.
class CalibFile {
 public:
  /// @throws std::runtime_error when the file cannot be read or a line has no "key:".
  static CalibFile load(const std::string& path);
  static CalibFile parse(const std::string& text, const std::string& name = "<string>");

  bool has(const std::string& key) const { return entries_.count(key) > 0; }
  /// @throws std::runtime_error naming the file and key when it is missing, not numeric,
  ///         or does not hold exactly `count` values.
  std::vector<double> numbers(const std::string& key, std::size_t count) const;
  Eigen::Matrix<double, 3, 4> matrix3x4(const std::string& key) const;
  Eigen::Matrix3d matrix3x3(const std::string& key) const;

 private:
  std::string name_;
  std::map<std::string, std::string> entries_;
};

/// Offset of the left rectified camera from the frame its P refers to [m]: KITTI's P_rect_02 (P2) is
/// expressed relative to camera 0, so p_cam2 = p_cam0 + offset (K^-1 P_left.col(3), `camera` being
/// StereoCamera::fromProjections of that P). Zero for ROS CameraInfo, whose left P has P(0,3) = 0.
Eigen::Vector3d kittiLeftOffset(const StereoCamera& camera, const ProjectionMatrix& P_left);

/// Raw drive calibration from the date folder (calib_cam_to_cam.txt + calib_velo_to_cam.txt).
/// The image size is S_rect_02. `left_offset`, when given, receives kittiLeftOffset of P_rect_02.
/// @throws std::runtime_error / std::invalid_argument with the file name and the problem.
StereoLidarRig loadKittiRawCalib(const std::string& cam_to_cam_path, const std::string& velo_to_cam_path,
                                 Eigen::Vector3d* left_offset = nullptr);

/// Object-format calib.txt (no image size inside: pass the size of image_2).
StereoLidarRig loadKittiObjectCalib(const std::string& calib_path, const cv::Size& image_size);

/// T_cam2_velo from R_rect_00, Tr_velo_to_cam and the left P's offset (kittiLeftOffset; KITTI's chain
/// P2 * R0_rect * Tr_velo_to_cam, with the intrinsics split off).
Eigen::Isometry3d kittiCamFromVelo(const Eigen::Vector3d& left_offset, const Eigen::Matrix3d& R_rect,
                                   const Eigen::Isometry3d& T_cam0_velo);

/// Writes calib_cam_to_cam.txt and calib_velo_to_cam.txt into `date_dir` with every key of
/// KITTI's files (cameras 00-03, camera 0 at `left_offset` from the left camera, R_rect = identity, no
/// distortion); loadKittiRawCalib reads them back to the same camera, T_cam_lidar and left_offset. Numbers
/// are printed with 17 significant digits. @throws std::runtime_error when a file cannot be written.
void writeKittiRawCalib(const std::string& date_dir, const StereoLidarRig& rig,
                        const Eigen::Vector3d& left_offset = Eigen::Vector3d::Zero());

}  // namespace listereo
