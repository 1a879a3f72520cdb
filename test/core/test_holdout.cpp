// The hold-out protocols (core/holdout.h) and the ring assignment they rest on (core/scan_rings.h),
// on hand-made scans and on the bundled real KITTI scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>

#include "listereo/core/holdout.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"

using namespace listereo;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";
constexpr double kPi = 3.14159265358979323846;

LidarScan realScan() {
  LidarScan s;
  s.xyzi = readVelodyneBin(kFrame + "lidar.bin").xyzi;
  return s;
}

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

TEST(HoldoutSpec, ParsesEveryProtocolAndRejectsTheRest) {
  EXPECT_EQ(HoldoutSpec::parse("rings:4").kind, HoldoutSpec::Kind::kRings);
  EXPECT_EQ(HoldoutSpec::parse("rings:4").period, 4);
  EXPECT_EQ(HoldoutSpec::parse("input-rings:4").kind, HoldoutSpec::Kind::kInputRings);
  EXPECT_EQ(HoldoutSpec::parse("rows:3").kind, HoldoutSpec::Kind::kRows);
  EXPECT_DOUBLE_EQ(HoldoutSpec::parse("pixels:0.2").fraction, 0.2);
  EXPECT_EQ(HoldoutSpec::parse("none").kind, HoldoutSpec::Kind::kNone);
  for (const char* bad : {"rings", "rings:1", "rings:4x", "pixels:1.5", "pixels:0", "ring:4", "", "rows:-2"})
    EXPECT_THROW(HoldoutSpec::parse(bad), std::invalid_argument) << bad;
  for (const char* s : {"rings:2", "input-rings:4", "rows:4", "pixels:0.2", "none"})
    EXPECT_EQ(HoldoutSpec::parse(s).str(), s);
  const HoldoutSpec r4 = HoldoutSpec::parse("rings:4"), keep4 = HoldoutSpec::parse("input-rings:4");
  EXPECT_FALSE(r4.withholdsRing(0));
  EXPECT_TRUE(r4.withholdsRing(3));
  EXPECT_TRUE(r4.withholdsRing(7));
  EXPECT_FALSE(keep4.withholdsRing(4));
  EXPECT_TRUE(keep4.withholdsRing(5));
}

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

TEST(Holdout, RingSplitOfTheRealScanWithholdsWholeRingsAndSharesNoPixel) {
  const LidarScan scan = realScan();
  const cv::Size size(1242, 375);
  const StereoLidarRig rig = loadKittiObjectCalib(kFrame + "calib.txt", size);
  ProjectionOptions proj;
  proj.min_range = 2.5;
  const ScanRings rings = assignRings(scan);
  for (const char* text : {"rings:4", "rings:2", "input-rings:4"}) {
    const HoldoutSpec spec = HoldoutSpec::parse(text);
    RingSplitInfo info;
    const HeldOutSplit split = holdOutRings(scan, spec, rig.T_cam_lidar, rig.camera, proj, &info);
    EXPECT_EQ(cv::countNonZero((split.input > 0) & (split.target > 0)), 0) << text;
    EXPECT_GT(cv::countNonZero(split.target > 0), 3000) << text;
    EXPECT_EQ(info.rings, rings.count);
    // Every return of a withheld ring that lands in the image is in the target, unless an input
    // return took its pixel (counted); none is in the input. Checked ring by ring, by projecting
    // each withheld ring alone.
    std::size_t withheld = 0;
    for (int k = 0; k < rings.count; ++k) {
      if (!spec.withholdsRing(k)) continue;
      std::vector<float> pts;
      for (std::size_t i = 0; i < scan.size(); ++i)
        if (rings.ring[i] == k) pts.insert(pts.end(), &scan.xyzi[4 * i], &scan.xyzi[4 * i] + 4);
      withheld += pts.size() / 4;
      const cv::Mat ring =
          projectToSparseDepth(PointBuffer::fromFloats(pts.data(), pts.size() / 4), rig.T_cam_lidar, rig.camera, proj)
              .depth;
      const cv::Mat lost = (ring > 0) & (split.target == 0);
      EXPECT_EQ(cv::countNonZero(lost & (split.input == 0)), 0) << text << " ring " << k;
    }
    EXPECT_EQ(info.withheld_points, withheld) << text;
    EXPECT_LT(info.shared_pixels, 0.02 * cv::countNonZero(split.target > 0)) << text;
    // The input is exactly the projection of the kept rings.
    std::vector<float> kept;
    for (std::size_t i = 0; i < scan.size(); ++i)
      if (rings.ring[i] >= 0 && !spec.withholdsRing(rings.ring[i]))
        kept.insert(kept.end(), &scan.xyzi[4 * i], &scan.xyzi[4 * i] + 4);
    const cv::Mat input =
        projectToSparseDepth(PointBuffer::fromFloats(kept.data(), kept.size() / 4), rig.T_cam_lidar, rig.camera, proj)
            .depth;
    EXPECT_EQ(cv::countNonZero(input != split.input), 0) << text;
  }
  EXPECT_THROW(holdOutRings(scan, HoldoutSpec::parse("rows:4"), rig.T_cam_lidar, rig.camera, proj),
               std::invalid_argument);
}

TEST(Holdout, RowSplitWithholdsEveryKthOccupiedRow) {
  cv::Mat sparse = cv::Mat::zeros(10, 4, CV_32FC1);
  for (int r : {1, 2, 4, 5, 7, 9}) sparse.at<float>(r, r % 4) = 1.f + r;  // occupied rows 1 2 4 5 7 9
  const HeldOutSplit s = holdOut(sparse, HoldoutSpec::parse("rows:2"));
  std::set<int> target_rows, input_rows;
  for (int r = 0; r < 10; ++r) {
    if (cv::countNonZero(s.target.row(r))) target_rows.insert(r);
    if (cv::countNonZero(s.input.row(r))) input_rows.insert(r);
  }
  EXPECT_EQ(target_rows, (std::set<int>{2, 5, 9}));  // the 2nd, 4th and 6th occupied rows
  EXPECT_EQ(input_rows, (std::set<int>{1, 4, 7}));
  EXPECT_EQ(cv::countNonZero(s.input + s.target != sparse), 0);  // nothing lost, nothing doubled
  EXPECT_THROW(holdOut(sparse, HoldoutSpec::parse("rings:2")), std::invalid_argument);
  const HeldOutSplit none = holdOut(sparse, HoldoutSpec::parse("none"));
  EXPECT_EQ(cv::countNonZero(none.target), 0);
  EXPECT_EQ(cv::countNonZero(none.input != sparse), 0);
}
