#pragma once
// Helpers shared by the core and rosio tests: a self-deleting temporary folder, the message of an
// exception, and a small synthetic rig.

#include <atomic>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "common/error_of.h"

namespace listereo::test {

class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("listereo_ros_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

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
