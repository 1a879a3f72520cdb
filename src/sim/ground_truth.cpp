#include "listereo/sim/ground_truth.h"

#include <cmath>
#include <stdexcept>

#include "parallel.h"

namespace listereo::sim {

cv::Mat semiDenseGroundTruth(const cv::Mat& dense, const StereoCamera& camera, const Eigen::Isometry3d& T_cam_lidar,
                             const LidarModel& lidar, int threads) {
  if (dense.type() != CV_32FC1) throw std::invalid_argument("semiDenseGroundTruth: depth must be CV_32FC1");
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double half_step = lidar.beams > 1
                               ? 0.5 * (lidar.elevation_max_deg - lidar.elevation_min_deg) / (lidar.beams - 1)
                               : 0.1;
  const double tan_lo = std::tan((lidar.elevation_min_deg - half_step) * kDeg);
  const double tan_hi = std::tan((lidar.elevation_max_deg + half_step) * kDeg);
  const double r2_lo = lidar.min_range * lidar.min_range, r2_hi = lidar.max_range * lidar.max_range;
  const Eigen::Isometry3d T_lidar_cam = T_cam_lidar.inverse();
  cv::Mat out = cv::Mat::zeros(dense.size(), CV_32FC1);
  parallelFor(dense.rows, threads, [&](int r) {
    const float* d = dense.ptr<float>(r);
    float* o = out.ptr<float>(r);
    const double y = (r - camera.cy) / camera.fy;
    for (int c = 0; c < dense.cols; ++c) {
      if (!(d[c] > 0)) continue;
      const Eigen::Vector3d p = T_lidar_cam * Eigen::Vector3d(d[c] * (c - camera.cx) / camera.fx, d[c] * y, d[c]);
      const double rho = std::hypot(p.x(), p.y()), r2 = p.squaredNorm();
      if (p.z() >= tan_lo * rho && p.z() <= tan_hi * rho && r2 >= r2_lo && r2 <= r2_hi) o[c] = d[c];
    }
  });
  return out;
}

}  // namespace listereo::sim
