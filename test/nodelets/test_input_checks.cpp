// The nodelet's ROS-free input checks: frame ids before tf, sparse depth without returns, repeated
// sets, the watchdog that names a missing input, and the mask of a frame without LiDAR returns.
#include <gtest/gtest.h>

#include <cmath>

#include "input_checks.h"
#include "input_watchdog.h"
#include "sky_fallback.h"

using namespace listereo;
using namespace listereo::nodelets;

TEST(InputChecks, FrameIdsThatTf2RefusesAreNamed) {
  EXPECT_EQ(frameIdProblem("cloud", "velodyne"), "");
  EXPECT_EQ(frameIdProblem("cloud", ""), "cloud has an empty frame_id: it cannot be looked up in tf");
  EXPECT_EQ(frameIdProblem("left image", "/camera_left"),
            "left image frame_id \"/camera_left\" starts with '/', which tf2 does not accept (use \"camera_left\")");
  EXPECT_NE(frameIdProblem("cloud", "//"), "");
}

TEST(InputChecks, SparseDepthWithoutReturnsAndOfTheWrongSize) {
  cv::Mat sparse = cv::Mat::zeros(4, 6, CV_32FC1);
  EXPECT_EQ(sparseDepthProblem(sparse), "sparse depth image of 6x4 holds no return (every pixel NaN, Inf or <= 0): "
                                        "this frame's depth comes from stereo alone");
  sparse.at<float>(1, 2) = 7.f;
  EXPECT_EQ(sparseDepthProblem(sparse), "");
  EXPECT_EQ(sparseSizeProblem({6, 4}, {6, 4}), "");
  EXPECT_EQ(sparseSizeProblem({621, 187}, {1242, 375}),
            "sparse depth image is 621x187, camera_info says 1242x375 (it must be the projection into the left "
            "rectified image)");
}

TEST(InputChecks, ProblemKeysIgnoreNumbersButNotTheProblem) {
  EXPECT_EQ(problemKey("cloud: data has 64 bytes, 4 points"), problemKey("cloud: data has 128 bytes, 8 points"));
  EXPECT_NE(problemKey("cloud: data has 64 bytes"), problemKey("cloud: rows are padded: row_step 0"));
}

TEST(ReportThrottle, ANewBadFrameIdPerFrameIsNotLoggedEveryFrame) {
  ReportThrottle t(3);
  int logged = 0;
  // 10 Hz for 5 s, a different bad frame_id in every frame: one stage, 50 keys.
  for (int i = 0; i < 50; ++i) {
    const std::string message = "cloud frame_id \"/velo_" + std::string(1, static_cast<char>('a' + i % 26)) +
                                std::string(1, static_cast<char>('a' + i / 26)) + "\" starts with '/'";
    logged += t.admit("frame_id", problemKey(message), 0.1 * i, 5.0);
  }
  EXPECT_EQ(logged, 3);  // the stage's budget for the period
  EXPECT_TRUE(t.admit("frame_id", problemKey("cloud frame_id \"/zz\""), 5.0, 5.0));  // the next period
}

TEST(ReportThrottle, TwoProblemsOfOneStageAreBothSeenAndARepeatIsThrottled) {
  ReportThrottle t(3);
  EXPECT_TRUE(t.admit("cloud", "cloud: data has  bytes", 0.0, 5.0));
  EXPECT_TRUE(t.admit("cloud", "cloud: rows are padded", 0.1, 5.0));
  EXPECT_FALSE(t.admit("cloud", "cloud: data has  bytes", 0.2, 5.0));
  EXPECT_TRUE(t.admit("tf", "tf", 0.3, 5.0));  // another stage has its own budget
  EXPECT_TRUE(t.admit("cloud", "cloud: data has  bytes", 5.1, 5.0));
}

TEST(InputChecks, ASetWithTheSameStampsIsProcessedOnce) {
  RepeatFilter f;
  EXPECT_FALSE(f.repeated(100, 98));
  EXPECT_TRUE(f.repeated(100, 98));
  EXPECT_FALSE(f.repeated(100, 99));  // another scan with the same images is a new set
  EXPECT_FALSE(f.repeated(50, 48));   // a bag started again
  EXPECT_FALSE(f.repeated(100, 98));
}

TEST(InputWatchdog, NamesTheMissingInputOnceTheQueueOverflows) {
  InputWatchdog w({"left image", "right image", "LiDAR input"}, 3, 3.0);
  EXPECT_EQ(w.check(100.0), "");
  // Images at 10 Hz, no cloud: within the queue the synchronizer may still match; beyond, it drops.
  double t = 100.0;
  for (int i = 0; i < 3; ++i, t += 0.1) {
    w.received(0, t);
    w.received(1, t);
  }
  EXPECT_EQ(w.check(t + 5), "") << "3 messages fit the queue of 3";
  for (int i = 0; i < 40; ++i, t += 0.1) {
    w.received(0, t);
    w.received(1, t);
  }
  const std::string report = w.check(t);
  EXPECT_EQ(report, "inputs arrive but no synchronized set for 4 s; messages since the last set: left image 43, "
                    "right image 43, LiDAR input 0; missing: LiDAR input (never received) (check the remappings, "
                    "approximate_sync and max_interval)");
  w.synchronized(t);
  EXPECT_EQ(w.check(t + 10), "");
}

TEST(InputWatchdog, APauseOrASlowLargeMessageIsNotReported) {
  InputWatchdog w({"left image", "LiDAR input"}, 10, 3.0);
  w.received(0, 10.0);
  w.received(1, 10.0);
  w.synchronized(10.0);
  // A pause of 20 s, then the inputs come back: the first image alone is no failure.
  w.received(0, 30.0);
  EXPECT_EQ(w.check(31.0), "");
  EXPECT_EQ(w.check(40.0), "") << "one message since the last set";
  // A large cloud in transfer for 4 s while images arrive at 2 Hz: they wait in the queue.
  for (int i = 0; i < 8; ++i) w.received(0, 30.5 + 0.5 * i);
  EXPECT_EQ(w.check(34.5), "");
  w.received(1, 34.6);
  w.synchronized(34.6);
  EXPECT_EQ(w.check(40.0), "");
  // Every input arrives but nothing synchronizes (stamps too far apart).
  for (int i = 0; i < 12; ++i) {
    w.received(0, 41.0 + 0.1 * i);
    w.received(1, 41.0 + 0.1 * i);
  }
  EXPECT_NE(w.check(45.0).find("missing: none: stamps too far apart?"), std::string::npos) << w.check(45.0);
}

TEST(SkyFallback, LastScanTopThenTheHorizon) {
  StereoCamera cam;
  cam.fx = cam.fy = 100;
  cam.cx = 50;
  cam.cy = 20;
  cam.size = {100, 40};
  // KITTI's axes: LiDAR x forward -> camera z; a camera pitched down by atan(0.1) sees the horizon 10 px higher.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  EXPECT_DOUBLE_EQ(horizonRow(cam, T), 20.0);
  const Eigen::Isometry3d pitched = Eigen::Isometry3d(Eigen::AngleAxisd(std::atan(0.1), Eigen::Vector3d::UnitX())) * T;
  EXPECT_NEAR(horizonRow(cam, pitched), 10.0, 1e-9);
  Eigen::Isometry3d backwards = T;
  backwards.linear() = -T.linear();  // LiDAR x pointing behind the camera: no horizon in view
  EXPECT_DOUBLE_EQ(horizonRow(cam, backwards), 20.0);

  SkyFallback sky;
  std::string source;
  const cv::Mat horizon = sky.maskWithoutReturns(cam.size, 10.0, &source);
  EXPECT_EQ(source, "the horizon (row 10)");
  EXPECT_EQ(cv::countNonZero(horizon), 10 * 100);
  EXPECT_EQ(horizon.at<std::uint8_t>(9, 0), 255);
  EXPECT_EQ(horizon.at<std::uint8_t>(10, 0), 0);
  EXPECT_EQ(cv::countNonZero(sky.maskWithoutReturns(cam.size, -5.0)), 0);
  EXPECT_EQ(cv::countNonZero(sky.maskWithoutReturns(cam.size, 1e9)), 40 * 100);
  EXPECT_EQ(cv::countNonZero(sky.maskWithoutReturns(cam.size, std::nan(""), &source)), 0);
  EXPECT_EQ(source, "the horizon (unknown: nothing blanked)");

  cv::Mat last = cv::Mat::zeros(cam.size, CV_8UC1);
  last.rowRange(0, 3).setTo(255);
  sky.remember(last);
  EXPECT_EQ(cv::countNonZero(sky.maskWithoutReturns(cam.size, 10.0, &source)), 300);
  EXPECT_EQ(source, "the last scan's top");
  EXPECT_EQ(cv::countNonZero(sky.maskWithoutReturns({50, 20}, 10.0, &source)), 10 * 50) << "another size: the horizon";
}
