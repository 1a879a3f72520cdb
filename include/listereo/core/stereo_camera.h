#pragma once
/// @file Rectified stereo camera model from two 3x4 projection matrices.

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace listereo {

using ProjectionMatrix = Eigen::Matrix<double, 3, 4>;

/// A rectified stereo pair as stereo_image_proc sees it: shared intrinsics, horizontal baseline.
///
/// Built from the left and right projection matrices (ROS CameraInfo::P or KITTI P_rect_0x).
/// The left camera's optical frame is the reference: a point X in that frame projects to
/// u = fx*X/Z + cx, and to u - fx*B/Z - doffs in the right image.
struct StereoCamera {
  double fx = 0;        ///< focal length, horizontal [px]
  double fy = 0;        ///< focal length, vertical [px]
  double cx = 0;        ///< principal point of the left image [px]
  double cy = 0;        ///< principal point row (equal in both images) [px]
  double baseline = 0;  ///< distance between the optical centres, right camera at +x [m]
  double doffs = 0;     ///< cx_left - cx_right [px]; 0 for KITTI and most ROS drivers
  cv::Size size;        ///< image size (both images) [px]

  /// Offset of the left rectified camera from the frame its P refers to [m]:
  /// KITTI's P_rect_02 is expressed relative to camera 0, so p_cam2 = p_cam0 + left_offset.
  /// Zero for ROS CameraInfo, whose left P has P(0,3) = 0.
  Eigen::Vector3d left_offset = Eigen::Vector3d::Zero();

  /// @throws std::invalid_argument when the pair is not rectified (different fy, cy or
  ///         rotation rows), a focal length is not positive, the sizes differ or are empty,
  ///         or the right camera is not to the right of the left one.
  static StereoCamera fromProjections(const ProjectionMatrix& P_left, const ProjectionMatrix& P_right,
                                      const cv::Size& left_size, const cv::Size& right_size);

  /// fx*B [px*m]: disparity [px] = focalBaseline() / depth [m].
  double focalBaseline() const { return fx * baseline; }

  /// 3x3 intrinsic matrix of the left camera.
  Eigen::Matrix3d K() const;
};

}  // namespace listereo
