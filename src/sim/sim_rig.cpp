#include "listereo/sim/sim_rig.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "listereo/core/kitti/calib.h"

namespace listereo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// KITTI 2011_09_26 calib_velo_to_cam.txt (R, T: p_cam0 = R p_velo + T) and R_rect_00 of
// calib_cam_to_cam.txt, as printed there.
Eigen::Isometry3d kittiCam0FromVelo() {
  Eigen::Matrix3d R, R_rect;
  R << 7.533745e-03, -9.999714e-01, -6.166020e-04, 1.480249e-02, 7.280733e-04, -9.998902e-01, 9.998621e-01,
      7.523790e-03, 1.480755e-02;
  R_rect << 9.999239e-01, 9.837760e-03, -7.445048e-03, -9.869795e-03, 9.999421e-01, -4.278459e-03, 7.402527e-03,
      4.351614e-03, 9.999631e-01;
  const Eigen::Vector3d T(-4.069766e-03, -7.631618e-02, -2.717806e-01);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  // Seven printed digits leave the rotation ~1e-7 off orthonormal: snap it to the nearest rotation.
  out.linear() = Eigen::Quaterniond(R_rect * R).normalized().toRotationMatrix();
  out.translation() = R_rect * T;
  return out;
}

// P_rect_02: relative to camera 0, kKittiCam2Offset to its left.
ProjectionMatrix leftProjection(const CameraOptions& cam) {
  cam.validate();
  ProjectionMatrix P2;
  P2 << cam.fx, 0, cam.cx, cam.fx * kKittiCam2Offset, 0, cam.fx, cam.cy, 0, 0, 0, 1, 0;
  return P2;
}

}  // namespace

CameraOptions CameraOptions::kitti(const cv::Size& size) {
  CameraOptions c;
  const double s = size.width / 1242.0;
  c.size = size;
  c.fx = 721.5377 * s;
  c.cx = 609.5593 * s;
  c.cy = 172.854 * size.height / 375.0;
  return c;
}

void CameraOptions::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("camera: " + what); };
  if (size.width < 16 || size.height < 16)
    fail("image size must be at least 16x16, got " + std::to_string(size.width) + "x" + std::to_string(size.height));
  if (!(fx > 0)) fail("fx must be positive");
  if (!(baseline > 0)) fail("baseline must be positive");
  if (!(height > 0.2)) fail("height must be above 0.2 m (the camera looks at the road from above)");
  if (!(noise_sigma >= 0)) fail("noise_sigma must not be negative");
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("principal point must be finite");
}

StereoLidarRig kittiLikeRig(const CameraOptions& cam) {
  const ProjectionMatrix P2 = leftProjection(cam);
  ProjectionMatrix P3 = P2;
  P3(0, 3) = cam.fx * (kKittiCam2Offset - cam.baseline);
  StereoLidarRig rig;
  rig.camera = StereoCamera::fromProjections(P2, P3, cam.size, cam.size);
  rig.T_cam_lidar = kittiCamFromVelo(kittiLeftOffset(rig.camera, P2), Eigen::Matrix3d::Identity(), kittiCam0FromVelo());
  return rig;
}

Eigen::Vector3d kittiLikeLeftOffset(const CameraOptions& cam) {
  return kittiLeftOffset(kittiLikeRig(cam).camera, leftProjection(cam));
}

Eigen::Isometry3d Trajectory::cameraPose(double t) const {
  const double w = 2 * kPi / sway_period;
  const double x = speed * t, y = lane_y + sway_amplitude * std::sin(w * t + sway_phase);
  const double yaw = std::atan2(sway_amplitude * w * std::cos(w * t + sway_phase), speed);
  const Eigen::Vector3d forward(std::cos(yaw), std::sin(yaw), 0), down(0, 0, -1);
  const Eigen::Vector3d right = down.cross(forward);  // x_cam = y_cam x z_cam
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = right;
  T.linear().col(1) = down;
  T.linear().col(2) = forward;
  T.translation() = Eigen::Vector3d(x, y, camera_height);
  return T;
}

}  // namespace listereo::sim
