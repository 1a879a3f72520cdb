#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "listereo/core/projection.h"

using namespace listereo;

namespace {

StereoCamera smallCamera() {
  StereoCamera cam;
  cam.fx = cam.fy = 100;
  cam.cx = 20;
  cam.cy = 10;
  cam.baseline = 0.5;
  cam.size = cv::Size(40, 20);
  return cam;
}

// LiDAR frame = camera frame, so expected pixels are easy to write down.
const Eigen::Isometry3d kIdentity = Eigen::Isometry3d::Identity();

}  // namespace

TEST(Projection, PointLandsOnItsPixelWithItsDepth) {
  // (x, y, z) = (0.1, -0.05, 5): u = 100*0.1/5 + 20 = 22, v = 100*-0.05/5 + 10 = 9.
  const std::vector<float> pts = {0.1f, -0.05f, 5.f, 0.7f};
  const auto out = projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 1), kIdentity, smallCamera());
  ASSERT_EQ(out.depth.type(), CV_32FC1);
  ASSERT_EQ(out.depth.size(), cv::Size(40, 20));
  EXPECT_FLOAT_EQ(out.depth.at<float>(9, 22), 5.f);
  EXPECT_EQ(cv::countNonZero(out.depth), 1);
  EXPECT_EQ(out.counts.in_image, 1u);
  EXPECT_TRUE(out.intensity.empty());
}

TEST(Projection, RoundsToNearestPixelCentre) {
  // u = 22.4 -> column 22, u = 22.6 -> column 23 (pixel centres at integer coordinates).
  const std::vector<float> pts = {0.124f, 0.f, 5.f, 0.f, 0.f, 0.f, 0.f, 0.f};
  auto out = projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 1), kIdentity, smallCamera());
  EXPECT_GT(out.depth.at<float>(10, 22), 0.f);
  const std::vector<float> pts2 = {0.132f, 0.f, 5.f, 0.f};
  out = projectToSparseDepth(PointBuffer::fromFloats(pts2.data(), 1), kIdentity, smallCamera());
  EXPECT_GT(out.depth.at<float>(10, 23), 0.f);
}

TEST(Projection, ZBufferKeepsNearestPoint) {
  // Three points on the ray through pixel (10, 20): depths 8, 4, 6 in that order.
  const std::vector<float> pts = {0, 0, 8, 0.1f, 0, 0, 4, 0.2f, 0, 0, 6, 0.3f};
  ProjectionOptions opt;
  opt.with_intensity = true;
  const auto out = projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 3), kIdentity, smallCamera(), opt);
  EXPECT_FLOAT_EQ(out.depth.at<float>(10, 20), 4.f);
  EXPECT_FLOAT_EQ(out.intensity.at<float>(10, 20), 0.2f);
  EXPECT_EQ(out.counts.in_image, 1u);
  EXPECT_EQ(out.counts.occluded, 2u);
}

TEST(Projection, CountsEveryReasonForDroppingAPoint) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> pts = {
      nan, 0, 5, 0,      // non-finite
      0, inf, 5, 0,      // non-finite
      0, 0, -5, 0,       // behind the camera
      0, 0, 0.05f, 0,    // too close to the image plane -> behind (and < min_range)
      5, 0, 5, 0,        // u = 120: outside the image
      0, 0, 200, 0,      // beyond max_range
      0, 0, 1, 0,        // closer than min_range
      0, 0, 10, 0,       // kept
  };
  ProjectionOptions opt;
  opt.min_range = 2.0;
  opt.max_range = 120.0;
  const auto out = projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 8), kIdentity, smallCamera(), opt);
  const auto& c = out.counts;
  EXPECT_EQ(c.total, 8u);
  EXPECT_EQ(c.non_finite, 2u);
  EXPECT_EQ(c.behind, 1u);
  EXPECT_EQ(c.out_of_range, 3u);
  EXPECT_EQ(c.outside_image, 1u);
  EXPECT_EQ(c.in_image, 1u);
  EXPECT_EQ(c.non_finite + c.behind + c.out_of_range + c.outside_image + c.in_image + c.occluded, c.total);
}

TEST(Projection, ReadsStridedPointCloud2LayoutWithoutCopy) {
  // A velodyne-driver-like PointCloud2 point: x y z pad intensity ring(uint16) ... 32 bytes.
  struct Raw {
    float x, y, z, pad, intensity;
    std::uint16_t ring;
    std::uint8_t rest[10];
  };
  static_assert(sizeof(Raw) == 32, "layout");
  std::vector<Raw> cloud(2);
  cloud[0] = {0, 0, 10, 0, 42.f, 3, {}};
  cloud[1] = {0.2f, 0.1f, 10, 0, 7.f, 4, {}};
  PointBuffer buf;
  buf.data = reinterpret_cast<const std::uint8_t*>(cloud.data());
  buf.count = cloud.size();
  buf.stride = sizeof(Raw);
  buf.intensity_offset = 16;
  ProjectionOptions opt;
  opt.with_intensity = true;
  const auto out = projectToSparseDepth(buf, kIdentity, smallCamera(), opt);
  EXPECT_FLOAT_EQ(out.depth.at<float>(10, 20), 10.f);
  EXPECT_FLOAT_EQ(out.intensity.at<float>(10, 20), 42.f);
  EXPECT_FLOAT_EQ(out.depth.at<float>(11, 22), 10.f);
  EXPECT_FLOAT_EQ(out.intensity.at<float>(11, 22), 7.f);
}

TEST(Projection, AppliesTheExtrinsic) {
  // Velodyne axes (x forward, y left, z up) -> optical (x right, y down, z forward).
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  T.translation() << 0, 0, -0.5;  // LiDAR 0.5 m behind the camera
  const std::vector<float> pts = {10.5f, -0.5f, 0.f, 0.f};  // 10 m ahead of the camera, 0.5 m right
  const auto out = projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 1), T, smallCamera());
  EXPECT_FLOAT_EQ(out.depth.at<float>(10, 25), 10.f);  // u = 100*0.5/10 + 20
}

TEST(Projection, EmptyCloudGivesEmptyDepth) {
  const auto out = projectToSparseDepth(PointBuffer{}, kIdentity, smallCamera());
  EXPECT_EQ(out.depth.size(), cv::Size(40, 20));
  EXPECT_EQ(cv::countNonZero(out.depth), 0);
  EXPECT_EQ(out.counts.total, 0u);
}

TEST(Projection, RejectsBadBuffers) {
  PointBuffer null_buf;
  null_buf.count = 3;
  EXPECT_THROW(projectToSparseDepth(null_buf, kIdentity, smallCamera()), std::invalid_argument);
  const std::vector<float> pts(12, 1.f);
  PointBuffer narrow = PointBuffer::fromFloats(pts.data(), 3, 2, false);  // 8-byte stride, z at 8
  EXPECT_THROW(projectToSparseDepth(narrow, kIdentity, smallCamera()), std::invalid_argument);
  StereoCamera no_size = smallCamera();
  no_size.size = cv::Size();
  EXPECT_THROW(projectToSparseDepth(PointBuffer::fromFloats(pts.data(), 3), kIdentity, no_size), std::invalid_argument);
}

TEST(Projection, ReusedOutputIsClearedBetweenFrames) {
  const std::vector<float> a = {0, 0, 5, 0}, b = {0.1f, 0, 5, 0};
  SparseDepth out;
  projectToSparseDepth(PointBuffer::fromFloats(a.data(), 1), kIdentity, smallCamera(), {}, out);
  projectToSparseDepth(PointBuffer::fromFloats(b.data(), 1), kIdentity, smallCamera(), {}, out);
  EXPECT_EQ(cv::countNonZero(out.depth), 1);
  EXPECT_FLOAT_EQ(out.depth.at<float>(10, 20), 0.f);
}
