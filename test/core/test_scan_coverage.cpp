// The mask above the scan: it covers exactly the rows above the highest return (less half a ring
// spacing and the margin), bridges columns where the top ring finds nothing, and never hides a
// return of a real KITTI scan.
#include <gtest/gtest.h>

#include <stdexcept>

#include "listereo/core/kitti/png.h"
#include "listereo/core/scan_coverage.h"

using namespace listereo;

namespace {

// Rings every 6 rows from `top_row(c)` down to the bottom, every column [m].
template <class TopRow>
cv::Mat rings(cv::Size size, TopRow top_row) {
  cv::Mat s = cv::Mat::zeros(size, CV_32FC1);
  for (int c = 0; c < size.width; ++c)
    for (int r = top_row(c); r < size.height; r += 6) s.at<float>(r, c) = 10.f;
  return s;
}

int maskedRows(const cv::Mat& mask, int col) { return cv::countNonZero(mask.col(col)); }

}  // namespace

TEST(ScanCoverage, MasksTheRowsAboveTheTopRingLessHalfASpacingAndTheMargin) {
  const cv::Mat sparse = rings({200, 100}, [](int c) { return 30 + c / 10; });  // a slanted top ring
  EXPECT_EQ(scanTop(sparse, 0).ring_spacing, 6);
  AboveScanMaskOptions options;
  options.margin = 4;
  options.window = 0;
  const cv::Mat mask = aboveScanMask(sparse, options);
  for (int c = 0; c < 200; ++c) {
    const int kept_from = 30 + c / 10 - 3 - 4;  // top ring - half the 6-row spacing - margin
    ASSERT_EQ(maskedRows(mask, c), kept_from) << "column " << c;
    EXPECT_EQ(mask.at<std::uint8_t>(kept_from - 1, c), 255);
    EXPECT_EQ(mask.at<std::uint8_t>(kept_from, c), 0);
  }
}

TEST(ScanCoverage, AColumnIsBoundedByTheHighestReturnInItsWindow) {
  // The top ring (row 20) misses in columns 50..59 (sky); the next ring (row 26) is there.
  cv::Mat sparse = rings({120, 80}, [](int) { return 20; });
  for (int c = 50; c < 60; ++c) sparse.at<float>(20, c) = 0;
  AboveScanMaskOptions options;
  options.margin = 0;
  options.window = 8;
  const cv::Mat mask = aboveScanMask(sparse, options);
  // No column of the gap is more than 5 columns from one the top ring reaches.
  for (int c = 0; c < 120; ++c) EXPECT_EQ(maskedRows(mask, c), 20 - 3) << "column " << c;
  options.window = 2;
  const cv::Mat narrow = aboveScanMask(sparse, options);
  EXPECT_EQ(maskedRows(narrow, 55), 26 - 3);  // the gap's middle is only bounded by the lower ring
  EXPECT_EQ(maskedRows(narrow, 49), 20 - 3);
}

TEST(ScanCoverage, ColumnsWithoutReturnsTakeTheLineBetweenTheirNeighbours) {
  // No return at all in columns 40..79 (outside the LiDAR's reach) and right of 119.
  cv::Mat sparse = rings({160, 100}, [](int c) { return c < 40 ? 10 : 50; });
  sparse.colRange(40, 80).setTo(0);
  sparse.colRange(120, 160).setTo(0);
  const std::vector<int> top = scanTop(sparse, 0).rows;
  ASSERT_EQ(top.size(), 160u);
  EXPECT_EQ(top[39], 10);
  EXPECT_EQ(top[80], 50);
  EXPECT_EQ(top[60], 30);   // halfway along the line from (39, 10) to (80, 50), rounded
  EXPECT_EQ(top[159], 50);  // the last bounded column's top, carried to the edge
}

TEST(ScanCoverage, NothingIsMaskedWithoutReturnsOrWhenDisabled) {
  const cv::Mat empty = cv::Mat::zeros(40, 60, CV_32FC1);
  EXPECT_TRUE(scanTop(empty, 8).rows.empty());
  EXPECT_EQ(cv::countNonZero(aboveScanMask(empty)), 0);
  const cv::Mat sparse = rings({60, 40}, [](int) { return 20; });
  AboveScanMaskOptions off;
  off.enabled = false;
  EXPECT_EQ(cv::countNonZero(aboveScanMask(sparse, off)), 0);
  EXPECT_GT(cv::countNonZero(aboveScanMask(sparse)), 0);
}

TEST(ScanCoverage, RejectsBadInput) {
  EXPECT_THROW(scanTop(cv::Mat::zeros(4, 4, CV_16UC1), 1), std::invalid_argument);
  EXPECT_THROW(scanTop(cv::Mat::zeros(4, 4, CV_32FC1), -1), std::invalid_argument);
  AboveScanMaskOptions options;
  options.margin = -1;
  EXPECT_THROW(aboveScanMask(cv::Mat::zeros(4, 4, CV_32FC1), options), std::invalid_argument);
}

TEST(ScanCoverage, OnARealKittiScanItHidesTheSkyAndNoReturn) {
  // KITTI raw 2011_09_26_drive_0023, frame 0: the HDL-64's projected scan (test/fixtures/kitti_raw).
  const cv::Mat sparse = readDepthPng(std::string(LISTEREO_TEST_DATA) +
                                      "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync/proj_depth/velodyne_raw/"
                                      "image_02/0000000005.png");
  ASSERT_FALSE(sparse.empty());
  const int spacing = scanTop(sparse, 64).ring_spacing;
  EXPECT_GE(spacing, 2);  // the HDL-64's upper block: 1/3 deg between beams, about 4 px at f = 721 px
  EXPECT_LE(spacing, 8);
  const cv::Mat mask = aboveScanMask(sparse, AboveScanMaskOptions{true, 0, 64});
  cv::Mat hidden_returns;
  cv::bitwise_and(mask, sparse > 0, hidden_returns);
  EXPECT_EQ(cv::countNonZero(hidden_returns), 0);
  // The HDL-64's +2 deg top ring lies about a third of the way down a KITTI image: the band above
  // it is masked in every column, the lower half never.
  for (int c = 0; c < sparse.cols; c += 50) {
    EXPECT_GT(maskedRows(mask, c), sparse.rows / 5) << "column " << c;
    EXPECT_LT(maskedRows(mask, c), sparse.rows / 2) << "column " << c;
  }
}
