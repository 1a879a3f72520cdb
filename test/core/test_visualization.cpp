#include <gtest/gtest.h>

#include <cmath>

#include "listereo/core/visualization.h"

using namespace listereo;

// The bar shows colorizeDepth's colours at the depths its layout names: a reader can take the
// metres off the bar.
TEST(Visualization, DepthColourBarMatchesTheDepthColours) {
  const float lo = 2.f, hi = 80.f;
  const cv::Mat depth(120, 200, CV_32FC1, cv::Scalar(10.f));
  const cv::Mat colour = colorizeDepth(depth, lo, hi);
  const cv::Mat with_bar = withDepthColourBar(colour, lo, hi);
  ASSERT_EQ(with_bar.rows, colour.rows);
  ASSERT_GT(with_bar.cols, colour.cols + 16);
  // The picture itself is unchanged.
  EXPECT_EQ(cv::norm(with_bar(cv::Rect(0, 0, colour.cols, colour.rows)), colour, cv::NORM_INF), 0.0);
  const int bar_x = colour.cols + 6 + 8;  // middle of the bar
  for (int row : {0, 30, 60, 119}) {
    const float d = depthAtColourBarRow(row, colour.rows, lo, hi);
    const cv::Mat one(1, 1, CV_32FC1, cv::Scalar(d));
    const cv::Vec3b expected = colorizeDepth(one, lo, hi).at<cv::Vec3b>(0, 0);
    const cv::Vec3b got = with_bar.at<cv::Vec3b>(row, bar_x);
    EXPECT_LE(cv::norm(cv::Vec3i(got) - cv::Vec3i(expected), cv::NORM_INF), 8) << "row " << row << ", " << d << " m";
  }
  EXPECT_NEAR(depthAtColourBarRow(0, 120, lo, hi), lo, 1e-4);
  EXPECT_NEAR(depthAtColourBarRow(119, 120, lo, hi), hi, 1e-3);
  // Labels are drawn (white text right of the bar).
  const cv::Mat labels = with_bar(cv::Rect(colour.cols + 6 + 16, 0, with_bar.cols - colour.cols - 22, colour.rows));
  cv::Mat white;
  cv::inRange(labels, cv::Scalar::all(200), cv::Scalar::all(255), white);
  EXPECT_GT(cv::countNonZero(white), 50);
  EXPECT_THROW(withDepthColourBar(depth, lo, hi), std::invalid_argument);
}
