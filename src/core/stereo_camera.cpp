#include "listereo/core/stereo_camera.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>
#include <stdexcept>

namespace listereo {
namespace {

// Rectified P matrices share fx, fy, cy exactly in theory; calibration files print them
// with ~7 significant digits, so compare relative to the focal length.
constexpr double kRelTol = 1e-6;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void require(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument("StereoCamera: " + msg);
}

}  // namespace

StereoCamera StereoCamera::fromProjections(const ProjectionMatrix& P_left, const ProjectionMatrix& P_right,
                                           const cv::Size& left_size, const cv::Size& right_size) {
  require(P_left.allFinite() && P_right.allFinite(), "projection matrix has NaN or Inf entries");
  require(left_size.width >= kMinImageSide && left_size.height >= kMinImageSide,
          "image size " + std::to_string(left_size.width) + "x" + std::to_string(left_size.height) +
              " px is below the smallest the network runs on, " + std::to_string(kMinImageSide) + "x" +
              std::to_string(kMinImageSide) + " px");
  require(left_size == right_size, "left image is " + std::to_string(left_size.width) + "x" +
                                       std::to_string(left_size.height) + " but right image is " +
                                       std::to_string(right_size.width) + "x" +
                                       std::to_string(right_size.height));
  StereoCamera cam;
  cam.fx = P_left(0, 0);
  cam.fy = P_left(1, 1);
  cam.cx = P_left(0, 2);
  cam.cy = P_left(1, 2);
  cam.size = left_size;
  require(cam.fx > 0 && cam.fy > 0, "focal length must be positive (fx=" + fmt(cam.fx) + ", fy=" + fmt(cam.fy) + ")");
  require(cam.fx <= kMaxFocalLength && cam.fy <= kMaxFocalLength,
          "focal length fx=" + fmt(cam.fx) + ", fy=" + fmt(cam.fy) + " px is above " + fmt(kMaxFocalLength) +
              " px: not a camera (a unit mix-up or a corrupt calibration?)");

  const double tol = kRelTol * cam.fx + 1e-9;
  // A rectified P is K [I | t]: no skew, last row (0 0 1 tz), identical rows 1 and 2 in both.
  for (const ProjectionMatrix* P : {&P_left, &P_right}) {
    require(std::abs((*P)(0, 1)) < tol && std::abs((*P)(1, 0)) < tol,
            "projection matrix has skew or rotation: the pair is not rectified");
    require(std::abs((*P)(2, 0)) < 1e-9 && std::abs((*P)(2, 1)) < 1e-9 && std::abs((*P)(2, 2) - 1) < 1e-9,
            "projection matrix third row is not (0 0 1 .): the pair is not rectified");
  }
  require(std::abs(P_right(0, 0) - cam.fx) < tol, "left fx=" + fmt(cam.fx) + " but right fx=" +
                                                      fmt(P_right(0, 0)) + ": the pair is not rectified");
  require(std::abs(P_right(1, 1) - cam.fy) < tol, "left fy=" + fmt(cam.fy) + " but right fy=" +
                                                      fmt(P_right(1, 1)) + ": the pair is not rectified");
  require(std::abs(P_right(1, 2) - cam.cy) < tol, "left cy=" + fmt(cam.cy) + " but right cy=" +
                                                      fmt(P_right(1, 2)) + ": rows are not aligned");

  cam.doffs = cam.cx - P_right(0, 2);
  // P(0,3) = -fx * (position of the camera along the rectified x axis) (+ cx * tz). The left camera's offset
  // from the frame its P refers to is non-zero for KITTI's (kittiLeftOffset, core/kitti/calib.h), 0 for ROS.
  const Eigen::Vector3d left_offset = cam.K().inverse() * P_left.col(3);
  Eigen::Matrix3d K_right = cam.K();
  K_right(0, 2) = P_right(0, 2);
  const Eigen::Vector3d right_offset = K_right.inverse() * P_right.col(3);
  cam.baseline = left_offset.x() - right_offset.x();
  require(cam.baseline > 0, "baseline " + fmt(cam.baseline) +
                                " m is not positive: the right P(0,3) must be -fx*B (are left and right swapped?)");
  require(cam.baseline <= kMaxBaseline, "baseline " + fmt(cam.baseline) + " m is above " + fmt(kMaxBaseline) +
                                            " m: not a stereo camera (the right P(0,3) must be -fx*B [px*m])");
  return cam;
}

Eigen::Matrix3d StereoCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

}  // namespace listereo
