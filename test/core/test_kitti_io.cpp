#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "common/error_of.h"

using listereo::test::errorOf;

using namespace listereo;

namespace {

const std::string kData = LISTEREO_TEST_DATA;

}  // namespace

TEST(KittiIo, ReadsTheRealObjectScan) {
  const LidarScan scan = readVelodyneBin(kData + "/kitti_object/lidar.bin");
  EXPECT_EQ(scan.size(), 103344u);
  // Reflectance is in [0, 1]; coordinates within the HDL-64E's reach.
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_GE(scan.xyzi[4 * i + 3], 0.f);
    ASSERT_LE(scan.xyzi[4 * i + 3], 1.f);
    ASSERT_LT(std::abs(scan.xyzi[4 * i]), 130.f);
  }
}

TEST(KittiIo, BinRoundTrip) {
  LidarScan scan;
  scan.xyzi = {1, 2, 3, 0.5f, -4, 5, -6, 0.25f};
  const std::string path = ::testing::TempDir() + "scan.bin";
  writeVelodyneBin(path, scan);
  EXPECT_EQ(readVelodyneBin(path).xyzi, scan.xyzi);
  // The .bin format has no rings: a scan with them writes the same 16 bytes per point.
  scan.ring = {0, 63};
  writeVelodyneBin(path, scan);
  const LidarScan back = readVelodyneBin(path);
  EXPECT_EQ(back.xyzi, scan.xyzi);
  EXPECT_TRUE(back.ring.empty());
}

TEST(KittiIo, ColorPngRoundTripAndSizeCheck) {
  const cv::Mat bgr(4, 6, CV_8UC3, cv::Scalar(10, 20, 30));
  const std::string path = ::testing::TempDir() + "color.png";
  writeColorPng(path, bgr);
  EXPECT_EQ(cv::norm(readColorPng(path), bgr, cv::NORM_INF), 0.0);
  const std::string err = errorOf([&] { readColorPng(path, {8, 4}, "S_rect_02"); });
  EXPECT_NE(err.find("is 6x4 but S_rect_02 says 8x4"), std::string::npos) << err;
  EXPECT_NE(errorOf([] { readColorPng("/nonexistent.png"); }).find("cannot read image"), std::string::npos);
}

TEST(KittiIo, BinWhoseSizeIsNotAMultipleOf16IsRejected) {
  const std::string path = ::testing::TempDir() + "truncated.bin";
  {
    std::ofstream out(path, std::ios::binary);
    const float v[5] = {1, 2, 3, 4, 5};
    out.write(reinterpret_cast<const char*>(v), sizeof v);  // 20 bytes
  }
  const std::string err = errorOf([&] { readVelodyneBin(path); });
  EXPECT_NE(err.find("not a multiple of 16"), std::string::npos) << err;
  EXPECT_NE(errorOf([] { readVelodyneBin("/nonexistent.bin"); }).find("cannot open"), std::string::npos);
}

TEST(KittiIo, DepthPngRoundTripAtKittiPrecision) {
  cv::Mat depth = (cv::Mat_<float>(2, 3) << 0.f, 1.f / 256, 12.345f, 80.f,
                   std::numeric_limits<float>::quiet_NaN(), -1.f);
  const std::string path = ::testing::TempDir() + "depth.png";
  writeDepthPng(path, depth);
  const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_16UC1);
  EXPECT_EQ(raw.at<std::uint16_t>(0, 2), static_cast<std::uint16_t>(std::lround(12.345 * 256)));
  const cv::Mat back = readDepthPng(path);
  EXPECT_EQ(back.at<float>(0, 0), 0.f);
  EXPECT_FLOAT_EQ(back.at<float>(0, 1), 1.f / 256);
  EXPECT_NEAR(back.at<float>(0, 2), 12.345f, 0.5f / 256);
  EXPECT_FLOAT_EQ(back.at<float>(1, 0), 80.f);
  EXPECT_EQ(back.at<float>(1, 1), 0.f);  // NaN -> invalid
  EXPECT_EQ(back.at<float>(1, 2), 0.f);  // negative -> invalid
}

TEST(KittiIo, ReadsRealVelodyneRawDepth) {
  const cv::Mat d = readDepthPng(kData + "/kitti_raw/2011_09_26/2011_09_26_drive_0023_sync/proj_depth/velodyne_raw/image_02/0000000000.png");
  EXPECT_EQ(d.size(), cv::Size(1242, 375));
  const int valid = cv::countNonZero(d);
  EXPECT_GT(valid, 15000);  // about 19k points per frame (SOURCE.md)
  EXPECT_LT(valid, 25000);
  double max_depth = 0;
  cv::minMaxLoc(d, nullptr, &max_depth);
  EXPECT_LT(max_depth, 121.0);
}

TEST(KittiIo, EightBitPngWhereDepthIsExpectedIsRejected) {
  const std::string err = errorOf([&] { readDepthPng(kData + "/kitti_object/left.png"); });
  EXPECT_NE(err.find("single-channel 16-bit"), std::string::npos) << err;
  EXPECT_NE(err.find("8-bit with 3 channel"), std::string::npos) << err;
  const std::string gray8 = ::testing::TempDir() + "gray8.png";
  cv::imwrite(gray8, cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)));
  EXPECT_THROW(readDepthPng(gray8), std::runtime_error);
  EXPECT_NE(errorOf([] { readDepthPng("/nonexistent.png"); }).find("cannot read depth PNG"), std::string::npos);
}

TEST(KittiIo, DisparityPngRoundTrip) {
  cv::Mat disp = (cv::Mat_<float>(1, 3) << 0.f, 37.25f, 191.5f);
  const std::string path = ::testing::TempDir() + "disp.png";
  writeDisparityPng(path, disp);
  const cv::Mat back = readDisparityPng(path);
  EXPECT_FLOAT_EQ(back.at<float>(1), 37.25f);
  EXPECT_FLOAT_EQ(back.at<float>(2), 191.5f);
}
