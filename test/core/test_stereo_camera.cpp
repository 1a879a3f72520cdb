#include <gtest/gtest.h>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/stereo_camera.h"

using listereo::kittiLeftOffset;
using listereo::ProjectionMatrix;
using listereo::StereoCamera;

namespace {

// ROS CameraInfo convention: left P(0,3) = 0, right P(0,3) = -fx*B.
ProjectionMatrix rosP(double fx, double cx, double cy, double tx) {
  ProjectionMatrix P;
  P << fx, 0, cx, tx, 0, fx, cy, 0, 0, 0, 1, 0;
  return P;
}

const cv::Size kSize(1242, 375);

}  // namespace

TEST(StereoCamera, RosCameraInfoBaseline) {
  const ProjectionMatrix left = rosP(700, 600, 180, 0);
  const auto cam = StereoCamera::fromProjections(left, rosP(700, 600, 180, -700 * 0.54), kSize, kSize);
  EXPECT_DOUBLE_EQ(cam.fx, 700);
  EXPECT_DOUBLE_EQ(cam.fy, 700);
  EXPECT_DOUBLE_EQ(cam.cx, 600);
  EXPECT_DOUBLE_EQ(cam.cy, 180);
  EXPECT_NEAR(cam.baseline, 0.54, 1e-12);
  EXPECT_NEAR(cam.focalBaseline(), 378, 1e-9);
  EXPECT_DOUBLE_EQ(cam.doffs, 0);
  EXPECT_TRUE(kittiLeftOffset(cam, left).isZero());
  EXPECT_EQ(cam.size, kSize);
}

TEST(StereoCamera, KittiPrectRelativeToCamera0) {
  // P_rect_02 / P_rect_03 of 2011_09_26: both offsets are relative to camera 0.
  ProjectionMatrix P2, P3;
  P2 << 721.5377, 0, 609.5593, 44.85728, 0, 721.5377, 172.854, 0.2163791, 0, 0, 1, 0.002745884;
  P3 << 721.5377, 0, 609.5593, -339.5242, 0, 721.5377, 172.854, 2.199936, 0, 0, 1, 0.002729905;
  const auto cam = StereoCamera::fromProjections(P2, P3, kSize, kSize);
  EXPECT_NEAR(cam.baseline, 0.5327, 1e-3);
  EXPECT_NEAR(kittiLeftOffset(cam, P2).x(), 0.0599, 1e-3);  // camera 2 sits ~6 cm left of camera 0
  EXPECT_NEAR(kittiLeftOffset(cam, P2).z(), 0.002745884, 1e-9);
}

TEST(StereoCamera, DifferentPrincipalPointsGiveDoffs) {
  const auto cam = StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 590, 180, -70), kSize, kSize);
  EXPECT_DOUBLE_EQ(cam.doffs, 10);
  EXPECT_NEAR(cam.baseline, 0.1, 1e-9);
}

TEST(StereoCamera, RejectsPairThatIsNotRectified) {
  ProjectionMatrix other_fy = rosP(700, 600, 180, -70);
  other_fy(1, 1) = 710;
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), other_fy, kSize, kSize), std::invalid_argument);
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 600, 190, -70), kSize, kSize),
               std::invalid_argument);
  ProjectionMatrix rotated = rosP(700, 600, 180, -70);
  rotated(2, 0) = 0.05;
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), rotated, kSize, kSize), std::invalid_argument);
  ProjectionMatrix skewed = rosP(700, 600, 180, 0);
  skewed(0, 1) = 3;
  EXPECT_THROW(StereoCamera::fromProjections(skewed, rosP(700, 600, 180, -70), kSize, kSize), std::invalid_argument);
}

TEST(StereoCamera, RejectsZeroFocalLength) {
  try {
    StereoCamera::fromProjections(rosP(0, 600, 180, 0), rosP(0, 600, 180, 0), kSize, kSize);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("focal length"), std::string::npos) << e.what();
  }
}

TEST(StereoCamera, RejectsMismatchedOrEmptySizes) {
  try {
    StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 600, 180, -70), kSize, cv::Size(1240, 375));
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1242x375"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1240x375"), std::string::npos) << e.what();
  }
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 600, 180, -70), cv::Size(), cv::Size()),
               std::invalid_argument);
}

TEST(StereoCamera, RejectsSwappedCameras) {
  // Right P(0,3) positive: the "right" camera is to the left.
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 600, 180, 70), kSize, kSize),
               std::invalid_argument);
  EXPECT_THROW(StereoCamera::fromProjections(rosP(700, 600, 180, 0), rosP(700, 600, 180, 0), kSize, kSize),
               std::invalid_argument);
}

// #31: a 1x1 pair passed every check and crashed the network; fx = 1e300 was accepted silently.
TEST(StereoCamera, RejectsTinyImagesAndImplausibleFocalLengthsOrBaselines) {
  const auto whyNot = [](const ProjectionMatrix& l, const ProjectionMatrix& r, cv::Size size) -> std::string {
    try {
      StereoCamera::fromProjections(l, r, size, size);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const ProjectionMatrix l = rosP(700, 8, 8, 0), r = rosP(700, 8, 8, -700 * 0.54);
  EXPECT_NE(whyNot(l, r, {1, 1}).find("image size 1x1 px is below the smallest the network runs on, 16x16 px"),
            std::string::npos);
  EXPECT_NE(whyNot(l, r, {8, 8}).find("below the smallest"), std::string::npos);
  EXPECT_NE(whyNot(l, r, {16, 15}).find("below the smallest"), std::string::npos);
  EXPECT_EQ(whyNot(l, r, {16, 16}), "");
  EXPECT_NE(whyNot(rosP(1e300, 600, 180, 0), rosP(1e300, 600, 180, -1e300 * 0.54), kSize).find("not a camera"),
            std::string::npos);
  EXPECT_EQ(whyNot(rosP(1e6, 600, 180, 0), rosP(1e6, 600, 180, -1e6 * 0.54), kSize), "");
  EXPECT_NE(whyNot(rosP(700, 600, 180, 0), rosP(700, 600, 180, -700 * 500.0), kSize).find("not a stereo camera"),
            std::string::npos);
}
