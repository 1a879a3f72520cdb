#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "listereo/core/depth_conversions.h"

using namespace listereo;

namespace {
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}

TEST(DepthConversions, DisparityIsFocalBaselineOverDepth) {
  cv::Mat depth = (cv::Mat_<float>(1, 5) << 10.f, 0.f, kNaN, -3.f, 40.f);
  const double fb = 721.5377 * 0.5327;
  const cv::Mat d = depthToDisparity(depth, fb);
  EXPECT_NEAR(d.at<float>(0), fb / 10, 1e-4);
  EXPECT_EQ(d.at<float>(1), 0.f);
  EXPECT_EQ(d.at<float>(2), 0.f);
  EXPECT_EQ(d.at<float>(3), 0.f);
  EXPECT_NEAR(d.at<float>(4), fb / 40, 1e-4);
  const cv::Mat back = disparityToDepth(d, fb, 1e-3, kNaN);
  EXPECT_NEAR(back.at<float>(0), 10.f, 1e-5);
  EXPECT_NEAR(back.at<float>(4), 40.f, 1e-5);
  EXPECT_TRUE(std::isnan(back.at<float>(1)));  // REP 118: NaN = unknown
}

TEST(DepthConversions, TinyDisparityIsInvalidNotHuge) {
  cv::Mat d = (cv::Mat_<float>(1, 2) << 1e-6f, 0.5f);
  const cv::Mat z = disparityToDepth(d, 384.0, 0.01);
  EXPECT_EQ(z.at<float>(0), 0.f);
  EXPECT_NEAR(z.at<float>(1), 768.f, 1e-3);
}

TEST(DepthConversions, RejectsWrongTypeAndFocalBaseline) {
  EXPECT_THROW(depthToDisparity(cv::Mat::zeros(2, 2, CV_8UC1), 1.0), std::invalid_argument);
  EXPECT_THROW(depthToDisparity(cv::Mat::zeros(2, 2, CV_32FC1), 0.0), std::invalid_argument);
}

TEST(DepthConversions, IpBasicInversion) {
  cv::Mat depth = (cv::Mat_<float>(1, 4) << 0.f, 10.f, 100.f, 150.f);
  const cv::Mat inv = invertDepth(depth, 100.f);
  EXPECT_EQ(inv.at<float>(0), 0.f);   // empty stays empty
  EXPECT_EQ(inv.at<float>(1), 90.f);
  EXPECT_EQ(inv.at<float>(2), 0.f);   // exactly D_max: indistinguishable from empty
  EXPECT_EQ(inv.at<float>(3), 0.f);   // beyond D_max is clamped to it
  const cv::Mat back = uninvertDepth(inv, 100.f);
  EXPECT_EQ(back.at<float>(1), 10.f);
  EXPECT_EQ(back.at<float>(0), 0.f);
}

TEST(DepthConversions, BackProjectionInvertsThePinhole) {
  StereoCamera cam;
  cam.fx = 200;
  cam.fy = 100;
  cam.cx = 4;
  cam.cy = 2;
  cam.size = cv::Size(9, 5);
  cv::Mat depth(5, 9, CV_32FC1, cv::Scalar(0));
  depth.at<float>(2, 4) = 10.f;  // principal point
  depth.at<float>(4, 8) = 20.f;  // u - cx = 4, v - cy = 2
  cv::Mat bgr(5, 9, CV_8UC3, cv::Scalar(10, 20, 30));
  const OrganizedCloud cloud = backProject(depth, bgr, cam);
  ASSERT_EQ(cloud.width, 9);
  ASSERT_EQ(cloud.height, 5);
  const PointXYZRGB& p = cloud.points[2 * 9 + 4];
  EXPECT_FLOAT_EQ(p.x, 0.f);
  EXPECT_FLOAT_EQ(p.y, 0.f);
  EXPECT_FLOAT_EQ(p.z, 10.f);
  EXPECT_EQ(p.r, 30);
  EXPECT_EQ(p.b, 10);
  const PointXYZRGB& q = cloud.points[4 * 9 + 8];
  EXPECT_FLOAT_EQ(q.x, 4.f * 20 / 200);
  EXPECT_FLOAT_EQ(q.y, 2.f * 20 / 100);
  EXPECT_TRUE(std::isnan(cloud.points[0].z));
}

TEST(DepthConversions, BackProjectionDecimationAndMaxDepth) {
  StereoCamera cam;
  cam.fx = cam.fy = 100;
  cam.size = cv::Size(10, 7);
  cv::Mat depth(7, 10, CV_32FC1, cv::Scalar(5.f));
  depth.at<float>(0, 0) = 90.f;
  const OrganizedCloud cloud = backProject(depth, cv::Mat(), cam, 3, 50.f);
  EXPECT_EQ(cloud.width, 4);   // columns 0, 3, 6, 9
  EXPECT_EQ(cloud.height, 3);  // rows 0, 3, 6
  EXPECT_EQ(cloud.points.size(), 12u);
  EXPECT_TRUE(std::isnan(cloud.points[0].z));  // beyond max_depth
  EXPECT_FLOAT_EQ(cloud.points[1].z, 5.f);
  EXPECT_EQ(cloud.points[1].g, 255);
  EXPECT_THROW(backProject(depth, cv::Mat(), cam, 0), std::invalid_argument);
  EXPECT_THROW(backProject(depth, cv::Mat(3, 3, CV_8UC3), cam), std::invalid_argument);
}
