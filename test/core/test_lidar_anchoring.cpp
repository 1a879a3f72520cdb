// LiDAR anchoring: a smooth bias of a prediction is removed near the returns, a correct
// prediction stays, and nothing happens where there are no returns.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/core/lidar_anchoring.h"

using namespace listereo;

namespace {

// A slanted plane, 5..45 m from left to right [m].
cv::Mat planeDepth(cv::Size size) {
  cv::Mat d(size, CV_32FC1);
  for (int r = 0; r < size.height; ++r)
    for (int c = 0; c < size.width; ++c) d.at<float>(r, c) = 5.f + 40.f * c / size.width;
  return d;
}

// Returns on every 4th row and 2nd column of the lower two thirds (a LiDAR's footprint).
cv::Mat scanOf(const cv::Mat& depth) {
  cv::Mat s = cv::Mat::zeros(depth.size(), CV_32FC1);
  for (int r = depth.rows / 3; r < depth.rows; r += 4)
    for (int c = 0; c < depth.cols; c += 2) s.at<float>(r, c) = depth.at<float>(r, c);
  return s;
}

double maxRelativeError(const cv::Mat& a, const cv::Mat& b, cv::Rect roi) {
  double worst = 0;
  for (int r = roi.y; r < roi.y + roi.height; ++r)
    for (int c = roi.x; c < roi.x + roi.width; ++c)
      worst = std::max(worst, std::abs(a.at<float>(r, c) / b.at<float>(r, c) - 1.0));
  return worst;
}

}  // namespace

TEST(LidarAnchoring, RemovesASmoothScaleBiasWhereThereAreReturns) {
  const cv::Mat truth = planeDepth({300, 120});
  const cv::Mat biased = truth * 1.15;  // 15 % too far everywhere
  const cv::Mat anchored = anchorToLidar(biased, scanOf(truth));
  const cv::Rect lidar_area(10, 50, 280, 60);  // inside the footprint, away from its border
  EXPECT_LT(maxRelativeError(anchored, truth, lidar_area), 0.01);
  // Between scan lines (rows 1..3 of every 4) too, not only on the returns.
  EXPECT_NEAR(anchored.at<float>(62, 101) / truth.at<float>(62, 101), 1.0, 0.01);
}

TEST(LidarAnchoring, KeepsACorrectPredictionAndFadesOutFarFromTheReturns) {
  const cv::Mat truth = planeDepth({300, 300});
  const cv::Mat biased = truth * 1.15;
  const cv::Mat sparse = scanOf(truth);
  EXPECT_LT(maxRelativeError(anchorToLidar(truth, sparse), truth, {0, 0, 300, 300}), 1e-5);
  // The top row is > 4 far-scale sigmas above the first scan line: the prediction stays.
  EXPECT_NEAR(anchorToLidar(biased, sparse).at<float>(0, 150) / biased.at<float>(0, 150), 1.0, 1e-3);
}

TEST(LidarAnchoring, IgnoresOutliersInvalidPixelsAndEmptyScans) {
  const cv::Mat truth = planeDepth({200, 100});
  cv::Mat sparse = scanOf(truth);
  sparse.at<float>(60, 100) = 1000.f;  // a return 30x farther than the prediction: an outlier
  sparse.at<float>(64, 100) = std::numeric_limits<float>::quiet_NaN();
  cv::Mat predicted = truth.clone();
  predicted.at<float>(10, 10) = 0.f;  // no prediction here: stays 0
  const cv::Mat anchored = anchorToLidar(predicted, sparse);
  EXPECT_NEAR(anchored.at<float>(60, 100), truth.at<float>(60, 100), 1e-3);
  EXPECT_EQ(anchored.at<float>(10, 10), 0.f);
  EXPECT_TRUE(cv::checkRange(anchored));
  const cv::Mat none = anchorToLidar(predicted * 2, cv::Mat::zeros(predicted.size(), CV_32FC1));
  EXPECT_EQ(cv::norm(none, predicted * 2, cv::NORM_INF), 0.0);
  LidarAnchoringOptions off;
  off.enabled = false;
  EXPECT_EQ(cv::norm(anchorToLidar(predicted * 2, sparse, off), predicted * 2, cv::NORM_INF), 0.0);
  EXPECT_THROW(anchorToLidar(predicted, cv::Mat::zeros(5, 5, CV_32FC1)), std::invalid_argument);
}
