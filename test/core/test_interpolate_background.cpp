#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/core/interpolate_background.h"
#include "listereo/core/metrics.h"

using namespace listereo;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Mat row(std::initializer_list<float> v) {
  cv::Mat m(1, static_cast<int>(v.size()), CV_32FC1);
  int c = 0;
  for (float x : v) m.at<float>(0, c++) = x;
  return m;
}

void expectRow(const cv::Mat& got, std::initializer_list<float> want) {
  ASSERT_EQ(got.cols, static_cast<int>(want.size()));
  int c = 0;
  for (float w : want) EXPECT_FLOAT_EQ(got.at<float>(0, c++), w) << "column " << c - 1;
}
}  // namespace

TEST(InterpolateBackground, InteriorGapTakesTheSmallerEnd) {
  // Both orders: the nearer surface (the smaller depth) fills the gap, never a blend.
  expectRow(interpolateBackground(row({10, 0, 0, 30})), {10, 10, 10, 30});
  expectRow(interpolateBackground(row({30, 0, kNaN, 10})), {30, 10, 10, 10});
  // Two gaps in one row, each between its own ends; invalid values (NaN, <= 0, inf) are gaps.
  expectRow(interpolateBackground(row({5, -1, 7, std::numeric_limits<float>::infinity(), 2})), {5, 5, 7, 2, 2});
}

TEST(InterpolateBackground, LeadingAndTrailingGapsTakeTheRowsEnds) {
  expectRow(interpolateBackground(row({0, 0, 12, 0, 20, 0, 0})), {12, 12, 12, 12, 20, 20, 20});
  expectRow(interpolateBackground(row({0, 4, 0})), {4, 4, 4});
}

TEST(InterpolateBackground, EmptyRowsCopyTheNearestValidRowAboveOrBelow) {
  // Rows 0 and 3 empty: row 0 copies row 1 (first valid), row 3 copies row 2 (last valid).
  cv::Mat d = cv::Mat::zeros(4, 3, CV_32FC1);
  d.at<float>(1, 1) = 8;
  d.at<float>(2, 0) = 3, d.at<float>(2, 2) = 6;
  const cv::Mat f = interpolateBackground(d);
  for (int c = 0; c < 3; ++c) {
    EXPECT_FLOAT_EQ(f.at<float>(0, c), 8) << c;
    EXPECT_FLOAT_EQ(f.at<float>(1, c), 8) << c;
    EXPECT_FLOAT_EQ(f.at<float>(2, c), c == 2 ? 6.f : 3.f) << c;  // 3, min(3, 6) = 3, 6
    EXPECT_FLOAT_EQ(f.at<float>(3, c), f.at<float>(2, c)) << c;
  }
}

TEST(InterpolateBackground, AllEmptyImageStaysEmptyAndAnEmptyInteriorRowStays) {
  EXPECT_EQ(cv::countNonZero(interpolateBackground(cv::Mat::zeros(3, 5, CV_32FC1))), 0);
  cv::Mat d = cv::Mat::zeros(3, 2, CV_32FC1);
  d.row(0).setTo(5.f);
  d.row(2).setTo(9.f);
  const cv::Mat f = interpolateBackground(d);
  EXPECT_EQ(cv::countNonZero(f.row(1)), 0);  // the devkit extrapolates columns, it does not bridge rows
  EXPECT_EQ(cv::countNonZero(f.row(0)), 2);
  EXPECT_THROW(interpolateBackground(cv::Mat::zeros(2, 2, CV_16UC1)), std::invalid_argument);
}

TEST(InterpolateBackground, DevkitScoringFillsBeforeScoringAndKeepsCoverage) {
  const cv::Mat gt = row({10, 10, 10, 10});
  const cv::Mat pred = row({10, 0, 0, 12});  // two misses, filled with min(10, 12) = 10
  const DepthMetrics devkit = computeDepthMetrics(pred, gt);
  const DepthMetrics strict = computeDepthMetrics(pred, gt, {}, MissPolicy::kAsError);
  EXPECT_NEAR(devkit.rmse_mm, std::sqrt(4e6 / 4), 1e-6);         // only the 2 m error at the end
  EXPECT_NEAR(strict.rmse_mm, std::sqrt((2 * 1e8 + 4e6) / 4), 1e-6);  // two full 10 m misses
  EXPECT_DOUBLE_EQ(devkit.coverage, 0.5);
  EXPECT_DOUBLE_EQ(strict.coverage, 0.5);
  // The accumulator takes a fill computed once, with the same result.
  DepthMetricsAccumulator acc;
  acc.add(pred, gt, interpolateBackground(pred));
  EXPECT_DOUBLE_EQ(acc.mean().rmse_mm, devkit.rmse_mm);
  EXPECT_DOUBLE_EQ(acc.mean().coverage, 0.5);
}
