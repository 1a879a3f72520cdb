// The ring of every return (data/scan_rings.h): from the ring field, the scan order or the elevation,
// on hand-made scans and on the bundled real KITTI scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/data/scan_rings.h"

using namespace listereo;
using namespace listereo::data;

namespace {

constexpr double kPi = 3.14159265358979323846;

LidarScan realScan() { return readVelodyneBin(std::string(LISTEREO_TEST_DATA) + "/kitti_object/lidar.bin"); }

// `rings` rings at elevations -10 + k deg, `per_ring` returns each, 10 m away, stored ring after ring
// with the azimuth turning clockwise from behind (as KITTI stores them).
LidarScan ringMajorScan(int rings, int per_ring) {
  LidarScan s;
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < per_ring; ++j) {
      const double el = (-10.0 + k) * kPi / 180, az = kPi - 2 * kPi * (j + 0.5) / per_ring;
      s.xyzi.insert(s.xyzi.end(), {static_cast<float>(10 * std::cos(el) * std::cos(az)),
                                   static_cast<float>(10 * std::cos(el) * std::sin(az)),
                                   static_cast<float>(10 * std::sin(el)), 0.5f});
    }
  return s;
}

}  // namespace

TEST(ScanRings, FromTheFieldTheScanOrderOrTheElevation) {
  LidarScan s = ringMajorScan(16, 400);
  ScanRings r = assignRings(s);
  EXPECT_EQ(r.source, RingSource::kScanOrder);
  ASSERT_EQ(r.count, 16);
  for (std::size_t i = 0; i < s.size(); ++i) ASSERT_EQ(r.ring[i], static_cast<int>(i / 400)) << i;

  // Stored top ring first: numbered by elevation all the same (0 = lowest).
  LidarScan flipped;
  for (int k = 15; k >= 0; --k)
    flipped.xyzi.insert(flipped.xyzi.end(), s.xyzi.begin() + 4 * 400 * k, s.xyzi.begin() + 4 * 400 * (k + 1));
  r = assignRings(flipped);
  EXPECT_EQ(r.ring.front(), 15);
  EXPECT_EQ(r.ring.back(), 0);

  // Shuffled (no order to follow): elevation clusters find the same rings.
  std::vector<std::size_t> perm(s.size());
  for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
  std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
  LidarScan shuffled;
  for (std::size_t i : perm) shuffled.xyzi.insert(shuffled.xyzi.end(), &s.xyzi[4 * i], &s.xyzi[4 * i] + 4);
  r = assignRings(shuffled);
  EXPECT_EQ(r.source, RingSource::kElevation);
  ASSERT_EQ(r.count, 16);
  for (std::size_t j = 0; j < perm.size(); ++j) ASSERT_EQ(r.ring[j], static_cast<int>(perm[j] / 400));

  // A ring field wins, as given.
  shuffled.ring.assign(shuffled.size(), 0);
  for (std::size_t j = 0; j < perm.size(); ++j) shuffled.ring[j] = static_cast<std::uint16_t>(perm[j] / 400);
  r = assignRings(shuffled);
  EXPECT_EQ(r.source, RingSource::kField);
  EXPECT_EQ(r.count, 16);
}

TEST(ScanRings, RealKittiScanHasItsSixtyFourRingsInScanOrder) {
  // HDL-64E: 64 lasers. KITTI's scan starts mid-rotation, so its order has 65 parts (one laser in
  // two); they are one ring again, and no two rings share an elevation.
  const LidarScan s = realScan();
  const ScanRings r = assignRings(s);
  EXPECT_EQ(r.source, RingSource::kScanOrder);
  ASSERT_EQ(r.count, 64);
  std::map<int, std::vector<double>> el;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const float x = s.xyzi[4 * i], y = s.xyzi[4 * i + 1], z = s.xyzi[4 * i + 2];
    el[r.ring[i]].push_back(std::atan2(z, std::hypot(x, y)) * 180 / kPi);
  }
  ASSERT_EQ(el.size(), 64u);
  double prev_median = -90;
  for (auto& [k, v] : el) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    const double median = v[v.size() / 2];
    EXPECT_GT(median, prev_median + 0.2) << "ring " << k << " is not a beam above ring " << k - 1;
    EXPECT_GT(v.size(), 800u) << "ring " << k;  // a full sweep (about 1,600 returns), not a fragment
    prev_median = median;
  }
  EXPECT_NEAR(prev_median, 2.9, 0.5);  // the top laser, about 3 deg above the horizon in this scan
}

TEST(ScanRings, RingFieldThenPointOrderThenElevation) {
  // 8 rings, top one first (as a KITTI .bin), each sweeping the azimuth once.
  LidarScan scan;
  for (int ring = 7; ring >= 0; --ring)
    for (int k = 0; k < 90; ++k) {
      const double az = -kPi + 2 * kPi * (k + 0.5) / 90, el = (ring - 4) * 0.01;
      scan.xyzi.insert(scan.xyzi.end(), {static_cast<float>(10 * std::cos(az)), static_cast<float>(10 * std::sin(az)),
                                         static_cast<float>(10 * std::tan(el)), 0.f});
    }
  const std::vector<std::uint16_t> from_order = assignRings(scan).ring;
  ASSERT_EQ(from_order.size(), 720u);
  EXPECT_EQ(from_order.front(), 7);
  EXPECT_EQ(from_order[89], 7);
  EXPECT_EQ(from_order[90], 6);
  EXPECT_EQ(from_order.back(), 0);
  scan.ring.assign(720, 42);
  EXPECT_EQ(assignRings(scan).ring, scan.ring) << "the driver's ring field wins";
  // One sweep only (a cropped scan): the elevation decides, the higher beam in the higher ring.
  LidarScan one;
  one.xyzi = {10.f, 0.f, 0.f, 0.f, 10.f, 1.f, 1.f, 0.f};
  const std::vector<std::uint16_t> from_elevation = assignRings(one).ring;
  EXPECT_EQ(from_elevation[0], 0);  // elevation 0
  EXPECT_EQ(from_elevation[1], 1);  // atan(1 / hypot(10, 1)) = 5.7 deg
}

TEST(ScanRings, APointWithoutCoordinatesHasNoRing) {
  LidarScan scan = ringMajorScan(8, 100);
  scan.xyzi[4 * 150] = std::numeric_limits<float>::quiet_NaN();
  scan.ring.assign(scan.size(), 5);
  for (const LidarScan& s : {scan, LidarScan{scan.xyzi, {}}}) {  // from the field, from the scan order
    const ScanRings r = assignRings(s);
    EXPECT_EQ(r.ring[150], kNoRing);
    EXPECT_NE(r.ring[151], kNoRing);
  }
}

TEST(ScanRings, TheBundledKittiScanSweepsOncePerRing) {
  // KITTI's HDL-64E .bin has no ring field: the point order gives the rings (64, plus the bottom
  // ring's sweep split where it wraps), each at one elevation.
  const LidarScan scan = realScan();
  const std::vector<std::uint16_t> rings = assignRings(scan).ring;
  const int count = *std::max_element(rings.begin(), rings.end()) + 1;
  std::cout << "kitti_object scan: " << scan.size() << " points, " << count << " sweeps\n";
  EXPECT_GE(count, 64);
  EXPECT_LE(count, 66);
  // Higher rings look higher: the median elevation falls with the ring number from the top.
  std::vector<std::vector<double>> elevation(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float* p = &scan.xyzi[4 * i];
    elevation[rings[i]].push_back(std::atan2(p[2], std::hypot(p[0], p[1])));
  }
  const auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  EXPECT_GT(median(elevation[count - 2]), median(elevation[count / 2]));
  EXPECT_GT(median(elevation[count / 2]), median(elevation[2]));
}
