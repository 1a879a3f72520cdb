#include "listereo/data/scan_rings.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace listereo::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool finitePoint(const LidarScan& s, std::size_t i) {
  return std::isfinite(s.xyzi[4 * i]) && std::isfinite(s.xyzi[4 * i + 1]) && std::isfinite(s.xyzi[4 * i + 2]);
}

double elevation(const LidarScan& s, std::size_t i) {
  const float x = s.xyzi[4 * i], y = s.xyzi[4 * i + 1], z = s.xyzi[4 * i + 2];
  return std::atan2(z, std::hypot(x, y));
}

// Renumbers rings 0..count-1 by their median elevation, lowest first. Parts of one laser's sweep
// (a scan that starts mid-rotation splits a laser in two; KITTI's have 65 parts for 64 lasers) lie
// at the same elevation: parts closer than a third of the median spacing of neighbouring rings
// are one ring.
void sortByElevation(const LidarScan& scan, ScanRings& r) {
  std::vector<std::vector<double>> el(r.count);
  for (std::size_t i = 0; i < r.ring.size(); ++i)
    if (r.ring[i] != kNoRing) el[r.ring[i]].push_back(elevation(scan, i));
  std::vector<double> median(r.count);
  for (int k = 0; k < r.count; ++k) {
    auto& v = el[k];
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    median[k] = v[v.size() / 2];
  }
  std::vector<int> order(r.count), rank(r.count);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return median[a] < median[b]; });
  std::vector<double> gaps;
  for (int k = 1; k < r.count; ++k) gaps.push_back(median[order[k]] - median[order[k - 1]]);
  double merge_below = 0;
  if (!gaps.empty()) {
    std::vector<double> g = gaps;
    std::nth_element(g.begin(), g.begin() + g.size() / 2, g.end());
    merge_below = g[g.size() / 2] / 3;
  }
  int ring = 0;
  for (int k = 0; k < r.count; ++k) {
    if (k > 0 && gaps[k - 1] >= merge_below) ++ring;
    rank[order[k]] = ring;
  }
  r.count = ring + 1;
  for (std::uint16_t& k : r.ring)
    if (k != kNoRing) k = static_cast<std::uint16_t>(rank[k]);
}

// A new ring where the azimuth jumps by more than half a turn between consecutive returns. A ring
// ends only once it holds a minimum of returns, so that points jittering across the +-180 deg seam
// at the start of a ring do not split it.
bool fromScanOrder(const LidarScan& scan, ScanRings& r) {
  const std::size_t n = scan.size();
  r.ring.assign(n, kNoRing);
  int ring = 0;
  std::size_t in_ring = 0, finite = 0;
  double prev = 0;
  constexpr std::size_t kMinPerRing = 32;
  for (std::size_t i = 0; i < n; ++i) {
    if (!finitePoint(scan, i)) continue;
    const double az = std::atan2(scan.xyzi[4 * i + 1], scan.xyzi[4 * i]);
    if (in_ring > 0 && std::abs(az - prev) > kPi && in_ring >= kMinPerRing) {
      if (++ring >= 256) return false;  // a 257th ring: more than a LiDAR has, no ring order (and no uint16 wrap)
      in_ring = 0;
    }
    r.ring[i] = static_cast<std::uint16_t>(ring);
    prev = az;
    ++in_ring;
    ++finite;
  }
  r.count = finite ? ring + 1 : 0;
  if (r.count < 4) return false;  // too few for a ring order (at most 256: the loop stops at a 257th)
  // Along a ring the azimuth moves in small steps (0.1-0.4 deg for a Velodyne: a turn over the
  // returns of a ring); points in no order can still wrap often enough to look like rings.
  const double step = 8 * 2 * kPi * r.count / static_cast<double>(finite);
  std::size_t steps = 0, small = 0;
  int prev_ring = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (r.ring[i] == kNoRing) continue;
    const double az = std::atan2(scan.xyzi[4 * i + 1], scan.xyzi[4 * i]);
    if (r.ring[i] == prev_ring) {
      ++steps;
      small += std::abs(az - prev) < step;
    }
    prev_ring = r.ring[i];
    prev = az;
  }
  if (small < 0.8 * steps) return false;
  std::vector<std::size_t> size(r.count, 0);
  for (std::uint16_t k : r.ring)
    if (k != kNoRing) ++size[k];
  const double average = static_cast<double>(finite) / r.count;
  return std::all_of(size.begin(), size.end(), [&](std::size_t s) { return s >= 0.01 * average; });
}

void fromElevation(const LidarScan& scan, ScanRings& r) {
  const std::size_t n = scan.size();
  r.ring.assign(n, kNoRing);
  std::vector<std::pair<double, std::size_t>> el;
  for (std::size_t i = 0; i < n; ++i)
    if (finitePoint(scan, i)) el.emplace_back(elevation(scan, i), i);
  std::sort(el.begin(), el.end());
  const double gap = 0.15 * kPi / 180;
  int ring = 0;
  for (std::size_t j = 0; j < el.size(); ++j) {
    if (j > 0 && el[j].first - el[j - 1].first > gap) ++ring;
    r.ring[el[j].second] = static_cast<std::uint16_t>(ring);  // at most 180 / 0.15 clusters
  }
  r.count = el.empty() ? 0 : ring + 1;
}

// Bin of an elevation [rad]; bins count up from -90 deg, so a higher beam gets a higher number.
std::uint16_t elevationBin(double elevation, double spacing_deg) {
  return static_cast<std::uint16_t>(std::floor((elevation * 180.0 / kPi + 90.0) / spacing_deg));
}

void requireSpacing(double spacing_deg) {
  if (!(spacing_deg > 0)) throw std::invalid_argument("ring spacing must be > 0 [deg]");
}

}  // namespace

const char* ringSourceName(RingSource s) {
  switch (s) {
    case RingSource::kField: return "ring field";
    case RingSource::kScanOrder: return "scan order";
    case RingSource::kElevation: return "elevation clusters";
  }
  return "?";
}

ScanRings assignRings(const LidarScan& scan) {
  ScanRings r;
  const std::size_t n = scan.size();
  if (scan.ring.size() == n && n > 0) {
    r.source = RingSource::kField;
    r.ring.assign(n, kNoRing);
    int top = -1;
    for (std::size_t i = 0; i < n; ++i)
      if (finitePoint(scan, i) && scan.ring[i] != kNoRing)
        top = std::max(top, static_cast<int>(r.ring[i] = scan.ring[i]));
    r.count = top + 1;
    return r;
  }
  r.source = RingSource::kScanOrder;
  if (!fromScanOrder(scan, r)) {
    r.source = RingSource::kElevation;
    fromElevation(scan, r);
  }
  if (r.count > 0) sortByElevation(scan, r);
  return r;
}

cv::Mat ringsFromElevation(const cv::Mat& sparse, const StereoCamera& camera, double spacing_deg) {
  requireSpacing(spacing_deg);
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("ringsFromElevation: expected CV_32FC1 depth [m]");
  cv::Mat rings(sparse.size(), CV_16UC1, cv::Scalar(kNoRing));
  for (int r = 0; r < sparse.rows; ++r) {
    // The ray (x, y, 1) of row r has elevation atan(-y / hypot(x, 1)) (camera y points down).
    const double y = (r - camera.cy) / camera.fy;
    for (int c = 0; c < sparse.cols; ++c) {
      const float d = sparse.at<float>(r, c);
      if (!(d > 0) || !std::isfinite(d)) continue;
      const double x = (c - camera.cx) / camera.fx;
      rings.at<std::uint16_t>(r, c) = elevationBin(std::atan2(-y, std::hypot(x, 1.0)), spacing_deg);
    }
  }
  return rings;
}

}  // namespace listereo::data
