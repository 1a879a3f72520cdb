// The node's ROS-free input checks (pipeline/): frame ids before tf, sparse depth without returns, repeated
// sets, the watchdog that names a missing input, and the mask of a frame without LiDAR returns.
#include <gtest/gtest.h>

#include <cmath>

#include "listereo/pipeline/input_checks.h"
#include "listereo/pipeline/input_watchdog.h"
#include "listereo/pipeline/report_throttle.h"
#include "listereo/pipeline/sky_fallback.h"

using namespace listereo;
using namespace listereo::pipeline;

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

// Inputs at 1 Hz, the right camera_info never: named after the window, from 3 messages on (the old
// watchdog waited for more messages than the synchronizer's queue holds, so a huge queue_size hid it).
TEST(InputWatchdog, NamesAnInputThatNeverArrivesWhateverTheQueue) {
  InputWatchdog w({"left image", "right camera_info", "LiDAR cloud"}, 3.0);
  w.listening(true, 100.0);
  for (double t = 100.0; t < 103.0; t += 1.0) {
    w.received(0, t);
    w.received(2, t);
  }
  EXPECT_EQ(w.check(102.9).level, 0) << "within the window every input may still come";
  const InputReport r = w.check(103.0);
  EXPECT_EQ(r.level, 2);
  EXPECT_EQ(r.message, "missing input: right camera_info never arrived (3 s since subscribing); the other inputs "
                       "arrive (check the remapping and the driver of the missing one)");
  w.received(1, 103.1);
  EXPECT_EQ(w.check(103.2).level, 0) << w.check(103.2).message;
}

TEST(InputWatchdog, NamesAnInputThatStops) {
  InputWatchdog w({"left image", "right camera_info", "LiDAR cloud"}, 3.0);
  w.listening(true, 0.0);
  double t = 0.0;
  for (; t < 10.0; t += 0.1) {
    for (std::size_t i = 0; i < 3; ++i) w.received(i, t);
    w.synchronized(t);
  }
  const double stop = t - 0.1;
  for (; t < 20.0; t += 0.1) {
    w.received(0, t);
    w.received(2, t);
    EXPECT_EQ(w.check(t).level, t - stop < 3.0 ? 0 : 2) << t << ": " << w.check(t).message;
  }
  EXPECT_NE(w.check(t).message.find("right camera_info stopped 10 s ago"), std::string::npos) << w.check(t).message;
  EXPECT_EQ(w.check(t).message.find("left image"), std::string::npos) << "only the missing input is named";
}

// Not subscribed (lazy subscription): nothing is expected, nothing reported. Subscribed and every input
// silent: a warning naming each (drivers down, a bag not yet playing or at its end), not an error.
TEST(InputWatchdog, SilentWhileNotListeningAndAllSilentIsAWarning) {
  InputWatchdog w({"left image", "LiDAR cloud"}, 3.0);
  EXPECT_EQ(w.check(1000.0).level, 0);
  w.listening(false, 1000.0);
  EXPECT_EQ(w.check(2000.0).level, 0);
  w.listening(true, 2000.0);
  w.listening(true, 2001.0);  // the periodic call: still armed since 2000
  InputReport r = w.check(2003.0);
  EXPECT_EQ(r.level, 1);
  EXPECT_EQ(r.message, "no input: left image never arrived (3 s since subscribing), LiDAR cloud never arrived (3 s "
                       "since subscribing) (check the remappings and that the drivers or the bag run)");
  w.received(0, 2004.0);
  w.received(1, 2004.0);
  w.synchronized(2004.0);
  EXPECT_EQ(w.check(2005.0).level, 0);
  r = w.check(2010.0);
  EXPECT_EQ(r.level, 1);
  EXPECT_NE(r.message.find("left image stopped 6 s ago, LiDAR cloud stopped 6 s ago"), std::string::npos) << r.message;
  w.listening(false, 2011.0);
  EXPECT_EQ(w.check(2020.0).level, 0);
}

// Armed from the first message when it precedes the periodic call: the subscription began then, so the
// report comes a window after it, not up to a period later.
TEST(InputWatchdog, ArmedFromTheFirstMessage) {
  InputWatchdog w({"left image", "LiDAR cloud"}, 3.0);
  w.listening(false, 9.0);
  w.received(0, 9.3);
  w.listening(true, 10.0);
  w.received(0, 11.3);
  EXPECT_EQ(w.check(12.2).level, 0);
  const InputReport r = w.check(12.3);
  EXPECT_EQ(r.level, 2);
  EXPECT_NE(r.message.find("LiDAR cloud never arrived (3 s since subscribing)"), std::string::npos) << r.message;
}

// A straggler of an earlier subscription does not count for the next one.
TEST(InputWatchdog, ReArmingForgetsOldMessages) {
  InputWatchdog w({"left image", "LiDAR cloud"}, 3.0);
  w.listening(true, 0.0);
  w.received(0, 1.0);
  w.received(1, 1.0);
  w.listening(false, 2.0);
  w.received(1, 2.5);
  w.listening(true, 100.0);
  w.received(0, 100.5);
  w.received(0, 102.5);
  const InputReport r = w.check(103.0);
  EXPECT_EQ(r.level, 2);
  EXPECT_NE(r.message.find("LiDAR cloud never arrived (3 s since subscribing)"), std::string::npos) << r.message;
}

// A cloud every 2.5 s (a slow transfer, a slow sensor) is within the window; every input arriving
// without a set for a window is an error (ExactTime with stamps apart), whatever the queue holds.
TEST(InputWatchdog, SlowInputIsNoFailureButNoSetIs) {
  InputWatchdog w({"left image", "LiDAR cloud"}, 3.0);
  w.listening(true, 0.0);
  for (int k = 0; k < 100; ++k) {  // images at 10 Hz, a cloud (and a set) every 2.5 s
    w.received(0, 0.1 * k);
    if (k % 25 == 0) {
      w.received(1, 0.1 * k);
      w.synchronized(0.1 * k);
    }
    EXPECT_EQ(w.check(0.1 * k).level, 0) << 0.1 * k << " s: " << w.check(0.1 * k).message;
  }
  // From 10 s both at 10 Hz, no set since 7.5 s: reported once both have arrived for the window.
  for (int k = 100; k <= 130; ++k) {
    w.received(0, 0.1 * k);
    w.received(1, 0.1 * k);
    if (k < 130) EXPECT_EQ(w.check(0.1 * k).level, 0) << 0.1 * k << " s: " << w.check(0.1 * k).message;
  }
  const InputReport r = w.check(13.0);
  EXPECT_EQ(r.level, 2);
  EXPECT_NE(r.message.find("every input arrives but no synchronized set for 5 s"), std::string::npos) << r.message;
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
