#pragma once
// Helpers shared by the core and rosio tests: a self-deleting temporary folder (temp_dir.h), the message
// of an exception (error_of.h), and a small synthetic rig.

#include <cstdint>

#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "common/error_of.h"
#include "common/temp_dir.h"

namespace listereo::test {

/// A small KITTI-like rig: 64x32 images, fx = 50 px, baseline 0.5 m, LiDAR 0.3 m above and
/// 0.2 m behind the left camera, axes as in KITTI (x forward, y left, z up).
inline StereoLidarRig smallRig() {
  StereoLidarRig c;
  ProjectionMatrix Pl, Pr;
  Pl << 50, 0, 31.5, 0, 0, 50, 15.5, 0, 0, 0, 1, 0;
  Pr = Pl;
  Pr(0, 3) = -50 * 0.5;
  c.camera = StereoCamera::fromProjections(Pl, Pr, cv::Size(64, 32), cv::Size(64, 32));
  Eigen::Matrix3d R;
  R << 0, -1, 0, 0, 0, -1, 1, 0, 0;  // velo x forward -> camera z
  c.T_cam_lidar.linear() = R;
  c.T_cam_lidar.translation() = Eigen::Vector3d(0.0, 0.3, -0.2);
  return c;
}

/// A frame of the small rig with deterministic content that differs per `k`.
inline StereoLidarFrame smallFrame(const StereoLidarRig& rig, int k, std::int64_t stamp_ns, bool rings = true) {
  StereoLidarFrame f;
  f.stamp_ns = stamp_ns;
  f.left.create(rig.camera.size, CV_8UC3);
  f.right.create(rig.camera.size, CV_8UC3);
  cv::randu(f.left, cv::Scalar::all(k), cv::Scalar::all(255));
  cv::randu(f.right, cv::Scalar::all(0), cv::Scalar::all(200 + k));
  for (int i = 0; i < 50 + k; ++i) {
    f.scan.xyzi.insert(f.scan.xyzi.end(), {5.f + i * 0.1f, -1.f + 0.04f * i, -0.5f, 0.01f * i});
    if (rings) f.scan.ring.push_back(static_cast<std::uint16_t>(i % 64));
  }
  f.depth_sparse = cv::Mat::zeros(rig.camera.size, CV_32FC1);
  f.depth_sparse.at<float>(10, 20) = 7.5f + k;
  f.depth_gt = cv::Mat::zeros(rig.camera.size, CV_32FC1);
  f.depth_gt.at<float>(20, 30) = 12.25f + k;
  return f;
}

}  // namespace listereo::test
