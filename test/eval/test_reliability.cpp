// The confidence's reliability diagram (#34) on constructed pixels: bins by confidence against the observed
// share within max(1 m, 5 %), and per threshold the share kept and its RMSE.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/eval/reliability.h"

using namespace listereo::eval;

TEST(Reliability, BinsByConfidenceAndThresholdsKeepTheConfidentPixels) {
  // Target 10 m everywhere. Pixels: right (0.5 m off) at confidence 0.95 and 0.92; wrong (3 m off) at 0.91;
  // right at 0.15; wrong (2 m off) at 0.05; one without depth (NaN) and one without a target (not scored).
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat depth = (cv::Mat_<float>(1, 7) << 10.5f, 9.5f, 13.f, 10.5f, 12.f, nan, 10.f);
  cv::Mat target = (cv::Mat_<float>(1, 7) << 10.f, 10.f, 10.f, 10.f, 10.f, 10.f, 0.f);
  cv::Mat confidence = (cv::Mat_<float>(1, 7) << 0.95f, 0.92f, 0.91f, 0.15f, 0.05f, 0.99f, 0.99f);
  ReliabilityAccumulator acc(10);
  acc.add(depth, target, confidence);
  ASSERT_EQ(acc.bins().size(), 10u);
  EXPECT_EQ(acc.pixels(), 5u);
  const ReliabilityBin& top = acc.bins()[9];
  EXPECT_EQ(top.pixels, 3u);
  EXPECT_EQ(top.within, 2u);
  EXPECT_NEAR(top.confidence_sum / top.pixels, (0.95 + 0.92 + 0.91) / 3, 1e-6);
  EXPECT_EQ(acc.bins()[1].pixels, 1u);
  EXPECT_EQ(acc.bins()[1].within, 1u);
  EXPECT_EQ(acc.bins()[0].pixels, 1u);
  EXPECT_EQ(acc.bins()[0].within, 0u);
  const auto rows = acc.thresholds();
  ASSERT_EQ(rows.size(), 10u);
  // Threshold 0: everything, RMSE of (0.5, 0.5, 3, 0.5, 2) m.
  EXPECT_EQ(rows[0].kept, 5u);
  EXPECT_DOUBLE_EQ(rows[0].kept_share, 1.0);
  EXPECT_NEAR(rows[0].rmse_mm, 1000 * std::sqrt((0.25 * 3 + 9 + 4) / 5.0), 1e-3);
  EXPECT_NEAR(rows[0].within_share, 3.0 / 5, 1e-12);
  // 0.1: the 0.05 pixel goes; 0.9: the top three, two of them right.
  EXPECT_EQ(rows[1].kept, 4u);
  EXPECT_EQ(rows[9].kept, 3u);
  EXPECT_NEAR(rows[9].kept_share, 0.6, 1e-12);
  EXPECT_NEAR(rows[9].within_share, 2.0 / 3, 1e-12);
  EXPECT_NEAR(rows[9].rmse_mm, 1000 * std::sqrt((0.25 * 2 + 9) / 3.0), 1e-3);
  // A threshold that keeps nothing: NaN, not 0.
  EXPECT_EQ(rows[5].kept, 3u);
  ReliabilityAccumulator empty(4);
  EXPECT_TRUE(std::isnan(empty.thresholds()[0].rmse_mm));
}

TEST(Reliability, FivePercentBeyondTwentyMetres) {
  // At 40 m the tolerance is 2 m: 1.9 m off is right, 2.1 m off is not.
  cv::Mat depth = (cv::Mat_<float>(1, 2) << 41.9f, 37.9f), target(1, 2, CV_32FC1, cv::Scalar(40.f));
  cv::Mat confidence(1, 2, CV_32FC1, cv::Scalar(0.5f));
  ReliabilityAccumulator acc(2);
  acc.add(depth, target, confidence);
  EXPECT_EQ(acc.bins()[1].pixels, 2u);  // 0.5 is the second bin's lower edge
  EXPECT_EQ(acc.bins()[1].within, 1u);
}

TEST(Reliability, NoSurfaceGivenADepthIsWrongAndHasNoErrorToSquare) {
  // Two right surface pixels at 0.95, two sky pixels given 12 m at 0.95 and 0.05, a sky pixel without depth.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat depth = (cv::Mat_<float>(1, 5) << 10.f, 20.f, 12.f, 12.f, nan);
  cv::Mat target = (cv::Mat_<float>(1, 5) << 10.f, 20.f, 0.f, 0.f, 0.f);
  cv::Mat confidence = (cv::Mat_<float>(1, 5) << 0.95f, 0.95f, 0.95f, 0.05f, 0.95f);
  cv::Mat sky = (cv::Mat_<uchar>(1, 5) << 0, 0, 255, 255, 255);
  ReliabilityAccumulator acc(10);
  acc.add(depth, target, confidence, sky);
  EXPECT_EQ(acc.pixels(), 4u);
  EXPECT_EQ(acc.bins()[9].pixels, 3u);
  EXPECT_EQ(acc.bins()[9].no_surface, 1u);
  EXPECT_EQ(acc.bins()[9].within, 2u);
  const auto rows = acc.thresholds();
  EXPECT_DOUBLE_EQ(rows[9].rmse_mm, 0.0);  // the sky adds no error, only a wrong pixel
  EXPECT_NEAR(rows[9].within_share, 2.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(rows[9].no_surface_kept_share, 0.5);
  EXPECT_DOUBLE_EQ(rows[0].no_surface_kept_share, 1.0);
  // Without the mask the sky pixels are not scored at all.
  ReliabilityAccumulator plain(10);
  plain.add(depth, target, confidence);
  EXPECT_EQ(plain.pixels(), 2u);
  EXPECT_TRUE(std::isnan(plain.thresholds()[0].no_surface_kept_share));
}
