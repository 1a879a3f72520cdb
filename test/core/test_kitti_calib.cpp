#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "listereo/core/kitti/calib.h"
#include "common/error_of.h"

using listereo::test::errorOf;

using namespace listereo;

namespace {

const std::string kData = LISTEREO_TEST_DATA;
const std::string kRawDir = kData + "/kitti_raw/2011_09_26/";
const std::string kObjectCalib = kData + "/kitti_object/calib.txt";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(KittiCalib, Raw20110926FocalLengthAndBaseline) {
  const auto c = loadKittiRawCalib(kRawDir + "calib_cam_to_cam.txt", kRawDir + "calib_velo_to_cam.txt");
  EXPECT_NEAR(c.camera.fx, 721.5377, 1e-9);
  EXPECT_NEAR(c.camera.baseline, 0.532, 1e-3);
  EXPECT_EQ(c.camera.size, cv::Size(1242, 375));
  // The Velodyne sits ~0.27 m behind and ~0.08 m above camera 0; camera 2 is 6 cm to its left.
  const Eigen::Vector3d velo_in_cam = c.T_cam_lidar.translation();
  EXPECT_NEAR(velo_in_cam.z(), -0.27, 0.02);
  EXPECT_NEAR(velo_in_cam.y(), -0.08, 0.02);
}

TEST(KittiCalib, ObjectCalibEqualsRawCalibOfTheSameDay) {
  const auto raw = loadKittiRawCalib(kRawDir + "calib_cam_to_cam.txt", kRawDir + "calib_velo_to_cam.txt");
  const auto obj = loadKittiObjectCalib(kObjectCalib, cv::Size(1242, 375));
  EXPECT_NEAR(obj.camera.fx, raw.camera.fx, 1e-9);
  EXPECT_NEAR(obj.camera.baseline, raw.camera.baseline, 1e-9);
  EXPECT_LT((obj.T_cam_lidar.matrix() - raw.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(KittiCalib, ParsesNonNumericEntriesLazily) {
  const CalibFile f = CalibFile::parse("calib_time: 09-Jan-2012 13:57:47\nT: 1 2 3\n");
  EXPECT_TRUE(f.has("calib_time"));
  EXPECT_EQ(f.numbers("T", 3), (std::vector<double>{1, 2, 3}));
  EXPECT_NE(errorOf([&] { f.numbers("calib_time", 1); }).find("non-numeric"), std::string::npos);
}

TEST(KittiCalib, MissingKeyNamesFileAndKey) {
  std::string text = readText(kObjectCalib);
  text.erase(text.find("P3:"), text.find('\n', text.find("P3:")) - text.find("P3:") + 1);
  const std::string path = writeTemp("no_p3_calib.txt", text);
  const std::string err = errorOf([&] { loadKittiObjectCalib(path, cv::Size(1242, 375)); });
  EXPECT_NE(err.find("missing key P3"), std::string::npos) << err;
  EXPECT_NE(err.find("no_p3_calib.txt"), std::string::npos) << err;
}

TEST(KittiCalib, TruncatedFileIsAClearError) {
  const std::string text = readText(kRawDir + "calib_cam_to_cam.txt");
  // Cut the file inside P_rect_03, at a space, as an interrupted copy would.
  std::string cut = text.substr(0, text.find("P_rect_03") + 60);
  cut = cut.substr(0, cut.find_last_of(' '));
  const std::string path = writeTemp("calib_cam_to_cam_truncated.txt", cut);
  const std::string err =
      errorOf([&] { loadKittiRawCalib(path, kRawDir + "calib_velo_to_cam.txt"); });
  EXPECT_NE(err.find("P_rect_03"), std::string::npos) << err;
  EXPECT_NE(err.find("expected 12"), std::string::npos) << err;
}

TEST(KittiCalib, MalformedLineIsAClearError) {
  const std::string path = writeTemp("malformed_calib.txt", "P2: 1 0 0 0 0 1 0 0 0 0 1 0\nthis line has no key\n");
  const std::string err = errorOf([&] { CalibFile::load(path); });
  EXPECT_NE(err.find("malformed_calib.txt:2"), std::string::npos) << err;
  const std::string bad_number = writeTemp("bad_number_calib.txt", "T: 1 2 x3\n");
  EXPECT_NE(errorOf([&] { CalibFile::load(bad_number).numbers("T", 3); }).find("non-numeric"), std::string::npos);
}

// A binary file given as a calibration: the error quotes a short excerpt with its bytes escaped, never
// the raw bytes (a terminal would run the escape sequences) nor the whole line.
TEST(KittiCalib, ABinaryFileIsQuotedEscapedAndShort) {
  std::string binary = "\x1b]0;owned\x07\x1b[2J";
  for (int i = 0; i < 2000; ++i) binary += static_cast<char>(0x80 + i % 100);
  const std::string path = writeTemp("binary_calib.txt", binary + "\n");
  const std::string err = errorOf([&] { CalibFile::load(path); });
  EXPECT_NE(err.find("binary_calib.txt:1: expected \"key: values\", got \"\\x1b]0;owned\\x07\\x1b[2J\\x80"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("(2014 bytes)"), std::string::npos) << err;
  EXPECT_LT(err.size(), 400u);
  EXPECT_EQ(std::count_if(err.begin(), err.end(), [](char c) { return c < 0x20 || c >= 0x7f; }), 0)
      << "raw bytes in the message";
  const std::string bad_value = writeTemp("binary_value_calib.txt", "T: 1 2 \x1b[2J\n");
  EXPECT_NE(errorOf([&] { CalibFile::load(bad_value).numbers("T", 3); }).find("non-numeric value \"\\x1b[2J\""),
            std::string::npos);
}

TEST(KittiCalib, NonRotationExtrinsicIsRejected) {
  const std::string path = writeTemp("calib_velo_scaled.txt",
                                     "R: 2 0 0 0 1 0 0 0 1\nT: 0 0 0\n");
  const std::string err = errorOf([&] { loadKittiRawCalib(kRawDir + "calib_cam_to_cam.txt", path); });
  EXPECT_NE(err.find("not orthonormal"), std::string::npos) << err;
}

TEST(KittiCalib, MissingFileIsAClearError) {
  const std::string err = errorOf([&] { CalibFile::load("/nonexistent/calib.txt"); });
  EXPECT_NE(err.find("cannot open calibration file /nonexistent/calib.txt"), std::string::npos) << err;
}

TEST(KittiCalib, WrittenRawCalibReadsBackBitForBit) {
  // The real 2011_09_26 rig (camera 2 off camera 0, a rotated scanner), written and read again.
  Eigen::Vector3d offset, back_offset;
  const StereoLidarRig rig =
      loadKittiRawCalib(kRawDir + "calib_cam_to_cam.txt", kRawDir + "calib_velo_to_cam.txt", &offset);
  const std::string dir = ::testing::TempDir() + "written_calib";
  std::filesystem::create_directories(dir);
  writeKittiRawCalib(dir, rig, offset);
  const StereoLidarRig back =
      loadKittiRawCalib(dir + "/calib_cam_to_cam.txt", dir + "/calib_velo_to_cam.txt", &back_offset);
  EXPECT_EQ(back.camera.size, rig.camera.size);
  EXPECT_DOUBLE_EQ(back.camera.fx, rig.camera.fx);
  EXPECT_DOUBLE_EQ(back.camera.cx, rig.camera.cx);
  EXPECT_DOUBLE_EQ(back.camera.cy, rig.camera.cy);
  EXPECT_NEAR(back.camera.baseline, rig.camera.baseline, 1e-12);
  EXPECT_GT(offset.norm(), 0.05);  // camera 2 off camera 0
  EXPECT_LT((back_offset - offset).norm(), 1e-12);
  EXPECT_LT((back.T_cam_lidar.matrix() - rig.T_cam_lidar.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NE(errorOf([&] { writeKittiRawCalib("/nonexistent/dir", rig); }).find("cannot write"), std::string::npos);
}
