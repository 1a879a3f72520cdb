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

  /// Smallest image side accepted [px]: two cells of the network's 1/8 features, so that its
  /// convolutions there see a neighbour (8x8 px or less gave 1x1 features and crashed the node).
  static constexpr int kMinImageSide = 16;
  /// Largest focal length accepted [px]: a 1242-px-wide image at 1e6 px spans 0.07 degrees; larger
  /// values are a unit mix-up or a corrupt camera_info, and their f*B overflows the depth maths.
  static constexpr double kMaxFocalLength = 1e6;
  /// Largest baseline accepted [m]: a rig wider than this is not a stereo camera.
  static constexpr double kMaxBaseline = 100.0;

  /// @throws std::invalid_argument when the pair is not rectified (different fy, cy or
  ///         rotation rows), a focal length is not positive or above kMaxFocalLength, the sizes
  ///         differ or a side is below kMinImageSide, or the right camera is not to the right of the
  ///         left one (or farther than kMaxBaseline).
  static StereoCamera fromProjections(const ProjectionMatrix& P_left, const ProjectionMatrix& P_right,
                                      const cv::Size& left_size, const cv::Size& right_size);

  /// fx*B [px*m]: disparity [px] = focalBaseline() / depth [m].
  double focalBaseline() const { return fx * baseline; }

  /// 3x3 intrinsic matrix of the left camera.
  Eigen::Matrix3d K() const;
};

}  // namespace listereo
