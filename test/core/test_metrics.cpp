#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/core/metrics.h"

using namespace listereo;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}

TEST(Metrics, HandComputedSmallImage) {
  // Three pixels with ground truth (the 0 is not scored): errors +1 m, -2 m, 0 m.
  cv::Mat gt = (cv::Mat_<float>(2, 2) << 10.f, 20.f, 0.f, 40.f);
  cv::Mat pred = (cv::Mat_<float>(2, 2) << 11.f, 18.f, 5.f, 40.f);
  const DepthMetrics m = computeDepthMetrics(pred, gt);
  EXPECT_EQ(m.pixels, 3u);
  EXPECT_NEAR(m.rmse_mm, std::sqrt((1e6 + 4e6) / 3), 1e-6);  // 1290.994 mm
  EXPECT_NEAR(m.mae_mm, 1000.0, 1e-9);
  EXPECT_NEAR(m.bias_mm, (1000.0 - 2000.0) / 3, 1e-9);  // too near on balance
  // inverse depth [1/km]: 1000/11 - 100 = -9.0909, 1000/18 - 50 = 5.5556, 0
  const double i1 = 1000.0 / 11 - 100, i2 = 1000.0 / 18 - 50;
  EXPECT_NEAR(m.irmse_km, std::sqrt((i1 * i1 + i2 * i2) / 3), 1e-9);  // 6.151
  EXPECT_NEAR(m.imae_km, (std::abs(i1) + std::abs(i2)) / 3, 1e-9);    // 4.882
  EXPECT_NEAR(m.abs_rel, (0.1 + 0.1) / 3, 1e-9);
  EXPECT_DOUBLE_EQ(m.delta1, 1.0);
  EXPECT_DOUBLE_EQ(m.coverage, 1.0);
}

TEST(Metrics, PerImageAveragingDiffersFromPooling) {
  // Image A: two pixels, both 1 m off. Image B: one exact pixel.
  cv::Mat gt_a = (cv::Mat_<float>(1, 2) << 10.f, 10.f), pred_a = (cv::Mat_<float>(1, 2) << 11.f, 9.f);
  cv::Mat gt_b = (cv::Mat_<float>(1, 1) << 5.f), pred_b = (cv::Mat_<float>(1, 1) << 5.f);
  DepthMetricsAccumulator acc;
  EXPECT_TRUE(acc.add(pred_a, gt_a));
  EXPECT_TRUE(acc.add(pred_b, gt_b));
  EXPECT_FALSE(acc.add(pred_b, cv::Mat::zeros(1, 1, CV_32FC1)));  // no ground truth: skipped
  EXPECT_EQ(acc.images(), 2u);
  EXPECT_NEAR(acc.mean().rmse_mm, (1000.0 + 0.0) / 2, 1e-9);   // devkit: 500 mm
  EXPECT_NEAR(acc.pooled().rmse_mm, std::sqrt(2e6 / 3), 1e-9);  // pooled: 816.5 mm
  EXPECT_NEAR(acc.mean().mae_mm, 500.0, 1e-9);
  EXPECT_NEAR(acc.pooled().mae_mm, 2000.0 / 3, 1e-9);
  EXPECT_EQ(acc.mean().pixels, 3u);
}

TEST(Metrics, MissingPredictionIsAMissAsError) {
  cv::Mat gt = (cv::Mat_<float>(1, 2) << 10.f, 20.f);
  cv::Mat pred = (cv::Mat_<float>(1, 2) << kNaN, 20.f);
  const DepthMetrics m = computeDepthMetrics(pred, gt, {}, MissPolicy::kAsError);
  EXPECT_NEAR(m.rmse_mm, std::sqrt(1e8 / 2), 1e-6);  // the miss costs the full 10 m
  EXPECT_NEAR(m.imae_km, 100.0 / 2, 1e-9);           // and the full 1/gt = 100 1/km
  EXPECT_DOUBLE_EQ(m.coverage, 0.5);
  EXPECT_DOUBLE_EQ(m.delta1, 0.5);
  // The devkit's default fills the miss from its row (the leading gap takes 20 m): 10 m off.
  const DepthMetrics devkit = computeDepthMetrics(pred, gt);
  EXPECT_NEAR(devkit.rmse_mm, std::sqrt(1e8 / 2), 1e-6);
  EXPECT_DOUBLE_EQ(devkit.delta1, 0.5);
  EXPECT_DOUBLE_EQ(devkit.coverage, 0.5);
  EXPECT_NEAR(devkit.imae_km, (100.0 - 50.0) / 2, 1e-9);  // 1/20 m instead of "infinitely far"
}

TEST(Metrics, RejectsMismatchedImages) {
  EXPECT_THROW(computeDepthMetrics(cv::Mat::zeros(2, 2, CV_32FC1), cv::Mat::zeros(2, 3, CV_32FC1)),
               std::invalid_argument);
  EXPECT_THROW(computeDepthMetrics(cv::Mat::zeros(2, 2, CV_16UC1), cv::Mat::zeros(2, 2, CV_32FC1)),
               std::invalid_argument);
}

TEST(Metrics, StereoD1AndEpe) {
  // gt 100 px: 4 px off is within 5 % (not an outlier); gt 20 px: 4 px off is (> 3 px and > 1 px).
  cv::Mat gt = (cv::Mat_<float>(1, 4) << 100.f, 20.f, 50.f, 0.f);
  cv::Mat pred = (cv::Mat_<float>(1, 4) << 104.f, 24.f, kNaN, 3.f);
  const DisparityMetrics m = computeDisparityMetrics(pred, gt);
  EXPECT_EQ(m.pixels, 3u);
  EXPECT_NEAR(m.d1_all, 2.0 / 3, 1e-12);  // 24 vs 20, and the missing one (0 vs 50)
  EXPECT_NEAR(m.epe, (4.0 + 4.0 + 50.0) / 3, 1e-9);
  EXPECT_NEAR(m.coverage, 2.0 / 3, 1e-12);
}

TEST(Metrics, DistanceBinsScoreOnlyTheirGroundTruth) {
  cv::Mat gt = (cv::Mat_<float>(1, 4) << 5.f, 15.f, 30.f, 60.f);
  cv::Mat pred = (cv::Mat_<float>(1, 4) << 6.f, 15.f, 30.f, 50.f);
  const DepthMetrics near = computeDepthMetrics(pred, gt, {0.f, 10.f});
  EXPECT_EQ(near.pixels, 1u);
  EXPECT_NEAR(near.mae_mm, 1000.0, 1e-9);
  const DepthMetrics far = computeDepthMetrics(pred, gt, {40.f, 80.f});
  EXPECT_EQ(far.pixels, 1u);
  EXPECT_NEAR(far.mae_mm, 10000.0, 1e-9);
  DepthMetricsAccumulator mid({10.f, 40.f});
  EXPECT_TRUE(mid.add(pred, gt));
  EXPECT_EQ(mid.mean().pixels, 2u);
  EXPECT_DOUBLE_EQ(mid.mean().rmse_mm, 0.0);
  DepthMetricsAccumulator none({80.f, 100.f});
  EXPECT_FALSE(none.add(pred, gt));  // no ground truth in that bin: the image is not counted
}
