#include "listereo/pipeline/sky_fallback.h"

#include <algorithm>
#include <cmath>

namespace listereo::pipeline {

double horizonRow(const StereoCamera& camera, const Eigen::Isometry3d& T_cam_lidar) {
  const Eigen::Vector3d forward = T_cam_lidar.linear() * Eigen::Vector3d::UnitX();
  if (forward.z() <= 1e-6) return camera.cy;
  return camera.cy + camera.fy * forward.y() / forward.z();
}

cv::Mat SkyFallback::maskWithoutReturns(const cv::Size& size, double horizon_row, std::string* source) const {
  if (!last_.empty() && last_.size() == size) {
    if (source) *source = "the last scan's top";
    return last_.clone();
  }
  cv::Mat mask = cv::Mat::zeros(size, CV_8UC1);
  // Rows strictly above the horizon; a horizon below the image blanks it all, one above none.
  const double limit = std::isfinite(horizon_row) ? std::clamp(horizon_row, 0.0, static_cast<double>(size.height)) : 0.0;
  const int rows = static_cast<int>(std::floor(limit));
  if (rows > 0) mask.rowRange(0, rows).setTo(255);
  if (source)
    *source = std::isfinite(horizon_row) && std::abs(horizon_row) < 1e6
                  ? "the horizon (row " + std::to_string(static_cast<long>(std::lround(horizon_row))) + ")"
                  : std::string("the horizon (unknown: nothing blanked)");
  return mask;
}

}  // namespace listereo::pipeline
