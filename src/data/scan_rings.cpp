#include "listereo/data/scan_rings.h"

#include <algorithm>
#include <cmath>
#include <limits>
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

std::vector<std::uint16_t> scanRings(const LidarScan& scan, double spacing_deg) {
  requireSpacing(spacing_deg);
  const std::size_t n = scan.size();
  if (scan.ring.size() == n && n > 0) return scan.ring;
  std::vector<std::uint16_t> ring(n, 0);
  const float* p = scan.xyzi.data();
  // From the order: count the azimuth wraps (sweeps), then number the sweeps from the last (lowest).
  std::size_t sweep = 0;
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const double azimuth = std::atan2(p[4 * i + 1], p[4 * i]);
    if (azimuth - previous < -kPi) ++sweep;
    if (std::isfinite(azimuth)) previous = azimuth;
    ring[i] = static_cast<std::uint16_t>(std::min<std::size_t>(sweep, std::numeric_limits<std::uint16_t>::max()));
  }
  const std::size_t sweeps = sweep + 1;
  if (sweeps >= 2 && sweeps <= 256) {
    for (auto& r : ring) r = static_cast<std::uint16_t>(sweeps - 1 - r);
    return ring;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double x = p[4 * i], y = p[4 * i + 1], z = p[4 * i + 2];
    ring[i] = std::isfinite(x + y + z) ? elevationBin(std::atan2(z, std::hypot(x, y)), spacing_deg) : 0;
  }
  return ring;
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
