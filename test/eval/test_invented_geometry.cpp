// Invented geometry (#34): depth given to no-surface pixels, and published points above the lens close ahead
// that no input return supports, each on a constructed frame.
#include <gtest/gtest.h>

#include <limits>

#include "listereo/eval/invented_geometry.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// fx = fy = 100 px, principal point (20, 20), 40x40 px: a pixel in row r at depth d is (20 - r) * d / 100 m
// above the lens.
StereoCamera camera() {
  StereoCamera c;
  c.fx = c.fy = 100;
  c.cx = c.cy = 20;
  c.baseline = 0.5;
  c.size = cv::Size(40, 40);
  return c;
}

}  // namespace

TEST(NoSurfaceCounts, ShareOfTheSkyGivenADepthAndOneBelow15And30m) {
  cv::Mat depth(1, 7, CV_32FC1, cv::Scalar(5.f)), sky = cv::Mat::zeros(1, 7, CV_8UC1);
  const float values[] = {kNaN, 10.f, 20.f, 50.f, std::numeric_limits<float>::infinity(), 0.f};
  for (int c = 0; c < 6; ++c) {
    depth.at<float>(0, c) = values[c];
    sky.at<uchar>(0, c) = 255;
  }
  // Pixel 6 (5 m) is not sky: not counted.
  const NoSurfaceCounts n = noSurfaceCounts(depth, sky);
  EXPECT_EQ(n.pixels, 6u);
  EXPECT_EQ(n.finite, 3u);  // 10, 20 and 50 m; NaN, +Inf and 0 are no depth
  EXPECT_EQ(n.below_15m, 1u);
  EXPECT_EQ(n.below_30m, 2u);
  EXPECT_EQ(noSurfaceCounts(depth, cv::Mat()).pixels, 0u);  // no mask: nothing known
  NoSurfaceCounts sum = n;
  sum += n;
  EXPECT_EQ(sum.below_30m, 4u);
}

TEST(UnsupportedPointsAhead, CountsThePublishedPointsAboveTheLensThatNoReturnSupports) {
  cv::Mat depth(40, 40, CV_32FC1, cv::Scalar(kNaN)), sparse = cv::Mat::zeros(40, 40, CV_32FC1);
  // Row 4 at 10 m is 1.6 m above the lens; the cases lie 6 px or more apart.
  depth.at<float>(4, 2) = 10.f;   // no return near: counted
  depth.at<float>(4, 8) = 10.f;   // a return 1.4 px away, 5 % off: supported
  sparse.at<float>(5, 9) = 10.5f;
  depth.at<float>(4, 14) = 10.f;  // the nearest return 3 px away: counted
  sparse.at<float>(4, 17) = 10.f;
  depth.at<float>(4, 22) = 10.f;  // a return 1 px away but 20 % off: counted
  sparse.at<float>(4, 23) = 12.f;
  depth.at<float>(8, 30) = 10.f;  // 1.2 m above; a return exactly 2 px away at its depth: supported
  sparse.at<float>(8, 32) = 10.f;
  depth.at<float>(5, 34) = 10.f;  // an odd row: not a published point at decimation 2
  depth.at<float>(4, 38) = 16.f;  // 16 m ahead: beyond 15 m
  depth.at<float>(14, 10) = 10.f;  // 0.6 m above the lens: not above 1 m
  depth.at<float>(30, 10) = 10.f;  // below the lens
  EXPECT_EQ(unsupportedPointsAhead(depth, sparse, camera()), 3u);
  UnsupportedPointsOptions every_pixel;
  every_pixel.decimation = 1;
  EXPECT_EQ(unsupportedPointsAhead(depth, sparse, camera(), every_pixel), 4u);
  UnsupportedPointsOptions short_range;
  short_range.max_range = 9.f;  // the node's points_max_range: deeper pixels are NaN points
  EXPECT_EQ(unsupportedPointsAhead(depth, sparse, camera(), short_range), 0u);
  UnsupportedPointsOptions lenient;
  lenient.support_depth = 0.25f;  // the return 20 % off now supports its point
  EXPECT_EQ(unsupportedPointsAhead(depth, sparse, camera(), lenient), 2u);
}
