// The hold-out protocols (eval/holdout.h), on hand-made sparse depth and on the bundled real KITTI scan
// (its rings: test_data_scan_rings).
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/eval/holdout.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";

LidarScan realScan() {
  LidarScan s;
  s.xyzi = readVelodyneBin(kFrame + "lidar.bin").xyzi;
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

TEST(Holdout, RingSplitOfTheRealScanWithholdsWholeRingsAndSharesNoPixel) {
  const LidarScan scan = realScan();
  const cv::Size size(1242, 375);
  const StereoLidarRig rig = loadKittiObjectCalib(kFrame + "calib.txt", size);
  ProjectionOptions proj;
  proj.min_range = 2.5;
  const data::ScanRings rings = data::assignRings(scan);
  for (const char* text : {"rings:4", "rings:2", "input-rings:4"}) {
    const HoldoutSpec spec = HoldoutSpec::parse(text);
    RingSplitInfo info;
    const data::HeldOutSplit split = holdOutRings(scan, spec, rig.T_cam_lidar, rig.camera, proj, &info);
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
      if (rings.ring[i] != data::kNoRing && !spec.withholdsRing(rings.ring[i]))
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
  const data::HeldOutSplit s = holdOut(sparse, HoldoutSpec::parse("rows:2"));
  std::set<int> target_rows, input_rows;
  for (int r = 0; r < 10; ++r) {
    if (cv::countNonZero(s.target.row(r))) target_rows.insert(r);
    if (cv::countNonZero(s.input.row(r))) input_rows.insert(r);
  }
  EXPECT_EQ(target_rows, (std::set<int>{2, 5, 9}));  // the 2nd, 4th and 6th occupied rows
  EXPECT_EQ(input_rows, (std::set<int>{1, 4, 7}));
  EXPECT_EQ(cv::countNonZero(s.input + s.target != sparse), 0);  // nothing lost, nothing doubled
  EXPECT_THROW(holdOut(sparse, HoldoutSpec::parse("rings:2")), std::invalid_argument);
  const data::HeldOutSplit none = holdOut(sparse, HoldoutSpec::parse("none"));
  EXPECT_EQ(cv::countNonZero(none.target), 0);
  EXPECT_EQ(cv::countNonZero(none.input != sparse), 0);
}
