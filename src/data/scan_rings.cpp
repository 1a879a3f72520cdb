#include "listereo/data/scan_rings.h"

#include "listereo/core/scan_rings.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace listereo::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Bin of an elevation [rad]; bins count up from -90 deg, so a higher beam gets a higher number.
std::uint16_t elevationBin(double elevation, double spacing_deg) {
  return static_cast<std::uint16_t>(std::floor((elevation * 180.0 / kPi + 90.0) / spacing_deg));
}

void requireSpacing(double spacing_deg) {
  if (!(spacing_deg > 0)) throw std::invalid_argument("ring spacing must be > 0 [deg]");
}

}  // namespace

std::vector<std::uint16_t> scanRings(const LidarScan& scan) {
  const ScanRings rings = assignRings(scan);
  std::vector<std::uint16_t> out(rings.ring.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<std::uint16_t>(std::max(0, rings.ring[i]));
  return out;
}

cv::Mat ringsFromElevation(const cv::Mat& sparse, const StereoCamera& camera, double spacing_deg) {
  requireSpacing(spacing_deg);
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("ringsFromElevation: expected CV_32FC1 depth [m]");
  cv::Mat rings = cv::Mat::zeros(sparse.size(), CV_16UC1);
  for (int r = 0; r < sparse.rows; ++r) {
    // The ray (x, y, 1) of row r has elevation atan(-y / hypot(x, 1)) (camera y points down).
    const double y = (r - camera.cy) / camera.fy;
    for (int c = 0; c < sparse.cols; ++c) {
      const float d = sparse.at<float>(r, c);
      if (!(d > 0) || !std::isfinite(d)) continue;
      const double x = (c - camera.cx) / camera.fx;
      rings.at<std::uint16_t>(r, c) =
          static_cast<std::uint16_t>(elevationBin(std::atan2(-y, std::hypot(x, 1.0)), spacing_deg) + 1);
    }
  }
  return rings;
}

}  // namespace listereo::data
