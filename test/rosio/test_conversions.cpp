// ros <-> core conversions: encodings, clouds without copies, camera_info, stamps.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <cstring>
#include <limits>

#include <boost/make_shared.hpp>
#include <opencv2/imgproc.hpp>

#include "listereo/rosio/conversions.h"
#include "common/test_util.h"

using namespace listereo;
using namespace listereo::rosio;

namespace {

sensor_msgs::Image imageMsg(const cv::Mat& m, const std::string& encoding, std::uint32_t pad = 0) {
  sensor_msgs::Image msg;
  msg.header.frame_id = "cam";
  msg.width = static_cast<std::uint32_t>(m.cols);
  msg.height = static_cast<std::uint32_t>(m.rows);
  msg.encoding = encoding;
  msg.step = static_cast<std::uint32_t>(m.cols * m.elemSize()) + pad;
  msg.data.assign(static_cast<std::size_t>(msg.step) * msg.height, 0xEE);
  for (int r = 0; r < m.rows; ++r) std::memcpy(&msg.data[r * msg.step], m.ptr(r), m.cols * m.elemSize());
  return msg;
}

LidarScan someScan() {
  LidarScan s;
  for (int i = 0; i < 30; ++i) s.xyzi.insert(s.xyzi.end(), {4.f + i, 0.2f * i - 3.f, -0.4f, 0.03f * i});
  return s;
}

}  // namespace

TEST(Conversions, ColourEncodings) {
  cv::Mat bgr(5, 7, CV_8UC3);
  cv::randu(bgr, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::Mat rgb, grey;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::norm(colorImageFromMsg(imageMsg(bgr, "bgr8", 3)), bgr, cv::NORM_INF), 0.0);  // padded rows
  EXPECT_EQ(cv::norm(colorImageFromMsg(imageMsg(rgb, "rgb8")), bgr, cv::NORM_INF), 0.0);
  const cv::Mat from_grey = colorImageFromMsg(imageMsg(grey, "mono8"));
  ASSERT_EQ(from_grey.type(), CV_8UC3);
  EXPECT_EQ(from_grey.at<cv::Vec3b>(2, 3), cv::Vec3b::all(grey.at<std::uint8_t>(2, 3)));
  EXPECT_EQ(cv::norm(colorImageFromMsg(colorImageToMsg(bgr, {})), bgr, cv::NORM_INF), 0.0);

  std::string msg = test::errorOf([&] { colorImageFromMsg(imageMsg(bgr, "8UC3")); });
  EXPECT_NE(msg.find("encoding \"8UC3\" is not supported for colour images (expected bgr8 (shared), rgb8"),
            std::string::npos) << msg;
  sensor_msgs::Image shortData = imageMsg(bgr, "bgr8");
  shortData.data.resize(10);
  msg = test::errorOf([&] { colorImageFromMsg(shortData); });
  EXPECT_NE(msg.find("data has 10 bytes, expected step*height = 105"), std::string::npos) << msg;
  sensor_msgs::Image shortStep = imageMsg(bgr, "bgr8");
  shortStep.step = 7;
  EXPECT_NE(test::errorOf([&] { colorImageFromMsg(shortStep); }).find("step 7 is less than"), std::string::npos);
}

// cv_bridge: bgr8 without a copy (padded rows too), every colour encoding it converts, and a message naming
// the encoding for the others.
TEST(Conversions, ColourThroughCvBridge) {
  cv::Mat bgr(6, 8, CV_8UC3);
  cv::randu(bgr, cv::Scalar::all(0), cv::Scalar::all(255));
  for (std::uint32_t pad : {0u, 5u}) {
    const auto shared = boost::make_shared<sensor_msgs::Image>(imageMsg(bgr, "bgr8", pad));
    const cv_bridge::CvImageConstPtr view = colorImageShare(shared);
    EXPECT_EQ(view->image.data, shared->data.data()) << "bgr8 is the message's own bytes (pad " << pad << ")";
    EXPECT_EQ(cv::norm(view->image, bgr, cv::NORM_INF), 0.0);
    EXPECT_NE(colorImageFromMsg(*shared).data, shared->data.data()) << "colorImageFromMsg copies";
  }
  auto expectBgr = [&](const cv::Mat& m, const std::string& encoding) {
    const auto msg = boost::make_shared<sensor_msgs::Image>(imageMsg(m, encoding));
    const cv::Mat out = colorImageShare(msg)->image;
    ASSERT_EQ(out.type(), CV_8UC3) << encoding;
    EXPECT_EQ(cv::norm(out, bgr, cv::NORM_INF), 0.0) << encoding;
  };
  // 8 and 16 bits (v * 257, which 255/65535 scales back to v), in every channel order.
  cv::Mat wide;
  bgr.convertTo(wide, CV_16UC3, 257);
  const std::vector<std::pair<int, std::string>> orders = {
      {-1, "bgr"}, {cv::COLOR_BGR2RGB, "rgb"}, {cv::COLOR_BGR2BGRA, "bgra"}, {cv::COLOR_BGR2RGBA, "rgba"}};
  for (const auto& [code, order] : orders)
    for (const cv::Mat* source : {&bgr, &wide}) {
      cv::Mat m;  // a new buffer: cvtColor into a header of *source would convert the source itself
      if (code >= 0) cv::cvtColor(*source, m, code);
      else m = *source;
      expectBgr(m, order + (source == &bgr ? "8" : "16"));
    }
  const cv::Mat grey16(4, 6, CV_16UC1, cv::Scalar(70 * 257));
  const auto mono16 = boost::make_shared<sensor_msgs::Image>(imageMsg(grey16, "mono16"));
  EXPECT_EQ(colorImageShare(mono16)->image.at<cv::Vec3b>(1, 2), cv::Vec3b::all(70));

  // Bayer, 8 and 16 bits: a uniform colour (B, G, R) = (50, 100, 200) seen through each pattern.
  const std::map<std::string, std::array<int, 4>> patterns = {  // channel (0 B, 1 G, 2 R) of the 2x2 cell
      {"rggb", {2, 1, 1, 0}}, {"bggr", {0, 1, 1, 2}}, {"gbrg", {1, 0, 2, 1}}, {"grbg", {1, 2, 0, 1}}};
  const int level[3] = {50, 100, 200};
  for (const auto& [name, cell] : patterns)
    for (int bits : {8, 16}) {
      cv::Mat raw(8, 8, bits == 8 ? CV_8UC1 : CV_16UC1);
      for (int r = 0; r < raw.rows; ++r)
        for (int c = 0; c < raw.cols; ++c) {
          const int v = level[cell[(r % 2) * 2 + c % 2]];
          if (bits == 8) raw.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(v);
          else raw.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(v * 257);
        }
      const std::string encoding = "bayer_" + name + std::to_string(bits);
      const cv::Mat out = colorImageShare(boost::make_shared<sensor_msgs::Image>(imageMsg(raw, encoding)))->image;
      ASSERT_EQ(out.type(), CV_8UC3) << encoding;
      EXPECT_EQ(out.at<cv::Vec3b>(3, 4), cv::Vec3b(50, 100, 200)) << encoding << " (debayered, an inner pixel)";
    }
  // yuv422 (UYVY): grey 128 is U = V = 128, Y = 128.
  const cv::Mat uyvy(4, 6, CV_8UC2, cv::Scalar(128, 128));
  const cv::Mat from_yuv = colorImageShare(boost::make_shared<sensor_msgs::Image>(imageMsg(uyvy, "yuv422")))->image;
  EXPECT_LE(cv::norm(from_yuv, cv::Mat(4, 6, CV_8UC3, cv::Scalar::all(128)), cv::NORM_INF), 2.0);

  for (const std::string encoding : {"32FC1", "16UC1", "8UC1", "64FC3", "jpeg"}) {
    sensor_msgs::Image other = imageMsg(cv::Mat(2, 2, CV_8UC4, cv::Scalar::all(1)), encoding);
    const std::string what = test::errorOf([&] { colorImageFromMsg(other); });
    EXPECT_NE(what.find("encoding \"" + encoding + "\" is not supported for colour images"), std::string::npos) << what;
  }
}

TEST(Conversions, DepthFollowsTheCoreConvention) {
  cv::Mat d(2, 3, CV_32FC1, cv::Scalar(5.f));
  d.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(0, 1) = -1.f;
  d.at<float>(0, 2) = std::numeric_limits<float>::infinity();
  const cv::Mat back = depthImageFromMsg(imageMsg(d, "32FC1"));
  EXPECT_EQ(back.at<float>(0, 0), 0.f);
  EXPECT_EQ(back.at<float>(0, 1), 0.f);
  EXPECT_EQ(back.at<float>(0, 2), 0.f);
  EXPECT_EQ(back.at<float>(1, 2), 5.f);
  // Out: 0 -> NaN (REP 118), and back to 0.
  const sensor_msgs::Image out = depthImageToMsg(back, {});
  EXPECT_TRUE(std::isnan(reinterpret_cast<const float*>(out.data.data())[0]));
  EXPECT_EQ(cv::norm(depthImageFromMsg(out), back, cv::NORM_INF), 0.0);
  // 16UC1 in millimetres (REP 118), 0 = none.
  cv::Mat mm(2, 3, CV_16UC1, cv::Scalar(1500));
  mm.at<std::uint16_t>(1, 1) = 0;
  const cv::Mat from_mm = depthImageFromMsg(imageMsg(mm, "16UC1"));
  EXPECT_FLOAT_EQ(from_mm.at<float>(0, 0), 1.5f);
  EXPECT_EQ(from_mm.at<float>(1, 1), 0.f);
  // The other byte order is refused (cv_bridge would not swap it), for 16-bit colour too.
  sensor_msgs::Image big = imageMsg(cv::Mat(1, 2, CV_32FC1, cv::Scalar(2.5f)), "32FC1");
  big.is_bigendian = true;
  std::string what = test::errorOf([&] { depthImageFromMsg(big); });
  EXPECT_NE(what.find("32FC1 data in the other byte order (is_bigendian 1) is not supported"), std::string::npos) << what;
  sensor_msgs::Image big16 = imageMsg(cv::Mat(2, 2, CV_16UC3, cv::Scalar::all(1)), "bgr16");
  big16.is_bigendian = true;
  what = test::errorOf([&] { colorImageFromMsg(big16); });
  EXPECT_NE(what.find("bgr16 data in the other byte order"), std::string::npos) << what;
  // Trailing bytes after step*height are malformed (sensor_msgs/Image; cv_bridge refuses them too).
  sensor_msgs::Image longer = imageMsg(d, "32FC1");
  longer.data.resize(longer.data.size() + 4);
  what = test::errorOf([&] { depthImageFromMsg(longer); });
  EXPECT_NE(what.find("data has 28 bytes, expected step*height = 24"), std::string::npos) << what;
  const cv::Mat mono(2, 3, CV_8UC1, cv::Scalar(10));
  const std::string msg = test::errorOf([&] { depthImageFromMsg(imageMsg(mono, "mono8")); });
  EXPECT_NE(msg.find("encoding \"mono8\" is not supported for depth images (expected 32FC1 [m] or 16UC1 [mm]"),
            std::string::npos)
      << msg;
}

TEST(Conversions, CloudViewWithoutCopy) {
  const LidarScan scan = someScan();
  const sensor_msgs::PointCloud2 cloud = cloudFromLidarScan(scan, {});
  const PointBuffer view = pointBufferFromCloud(cloud);
  EXPECT_EQ(view.data, cloud.data.data());  // no copy
  EXPECT_EQ(view.count, 30u);
  EXPECT_EQ(view.stride, 16u);
  EXPECT_EQ(view.intensity_offset, 12);

  // The view projects like the packed floats it came from.
  const StereoLidarRig rig = test::smallRig();
  ProjectionOptions opt;
  opt.with_intensity = true;
  const SparseDepth a = projectToSparseDepth(view, rig.T_cam_lidar, rig.camera, opt);
  const SparseDepth b = projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar,
                                             rig.camera, opt);
  EXPECT_GT(a.counts.in_image, 5u);
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.intensity, b.intensity, cv::NORM_INF), 0.0);
}

TEST(Conversions, CloudFieldsFoundByName) {
  // A velodyne-driver-like layout: x y z at 0 4 8, ring at 12, intensity at 16, point_step 24.
  const LidarScan scan = someScan();
  sensor_msgs::PointCloud2 cloud;
  cloud.header.frame_id = "velodyne";
  cloud.height = 1;
  cloud.width = static_cast<std::uint32_t>(scan.size());
  cloud.point_step = 24;
  cloud.row_step = cloud.point_step * cloud.width;
  auto add = [&](const char* name, std::uint32_t offset, std::uint8_t type) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = type;
    f.count = 1;
    cloud.fields.push_back(f);
  };
  add("x", 0, sensor_msgs::PointField::FLOAT32);
  add("y", 4, sensor_msgs::PointField::FLOAT32);
  add("z", 8, sensor_msgs::PointField::FLOAT32);
  add("ring", 12, sensor_msgs::PointField::UINT16);
  add("intensity", 16, sensor_msgs::PointField::FLOAT32);
  cloud.data.assign(cloud.row_step, 0);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    std::uint8_t* p = &cloud.data[i * 24];
    std::memcpy(p, &scan.xyzi[4 * i], 12);
    const std::uint16_t ring = static_cast<std::uint16_t>(i % 16);
    std::memcpy(p + 12, &ring, 2);
    std::memcpy(p + 16, &scan.xyzi[4 * i + 3], 4);
  }
  const LidarScan back = lidarScanFromCloud(cloud);
  EXPECT_EQ(back.xyzi, scan.xyzi);
  ASSERT_EQ(back.ring.size(), scan.size());
  EXPECT_EQ(back.ring[17], 1u);

  sensor_msgs::PointCloud2 no_z = cloud;
  no_z.fields[2].name = "w";
  std::string msg = test::errorOf([&] { pointBufferFromCloud(no_z); });
  EXPECT_NE(msg.find("PointCloud2 (frame velodyne): no field \"z\""), std::string::npos) << msg;
  sensor_msgs::PointCloud2 doubles = cloud;
  doubles.fields[0].datatype = sensor_msgs::PointField::FLOAT64;
  msg = test::errorOf([&] { pointBufferFromCloud(doubles); });
  EXPECT_NE(msg.find("field \"x\" must be one FLOAT32"), std::string::npos) << msg;
  sensor_msgs::PointCloud2 truncated = cloud;
  truncated.data.resize(100);
  EXPECT_NE(test::errorOf([&] { pointBufferFromCloud(truncated); }).find("data has 100 bytes"), std::string::npos);
  sensor_msgs::PointCloud2 padded = cloud;
  padded.height = 2;
  padded.width = 15;
  padded.row_step = 15 * 24 + 8;
  EXPECT_NE(test::errorOf([&] { pointBufferFromCloud(padded); }).find("rows are padded"), std::string::npos);
  // Without an intensity field the scan still loads, with intensity 0.
  sensor_msgs::PointCloud2 xyz_only = cloud;
  xyz_only.fields.pop_back();
  EXPECT_EQ(pointBufferFromCloud(xyz_only).intensity_offset, -1);
  EXPECT_EQ(lidarScanFromCloud(xyz_only).xyzi[4 * 5 + 3], 0.f);
}

TEST(Conversions, CameraInfoRoundTrip) {
  StereoCamera cam = test::smallRig().camera;
  cam.doffs = 1.5;  // right principal point 1.5 px left of the left one
  std_msgs::Header h;
  const sensor_msgs::CameraInfo l = cameraInfoFromStereo(cam, false, h), r = cameraInfoFromStereo(cam, true, h);
  EXPECT_EQ(r.P[3], -50 * 0.5);
  EXPECT_EQ(r.P[2], 31.5 - 1.5);
  const StereoCamera back = stereoCameraFromInfos(l, r);
  EXPECT_DOUBLE_EQ(back.fx, cam.fx);
  EXPECT_DOUBLE_EQ(back.cy, cam.cy);
  EXPECT_DOUBLE_EQ(back.baseline, cam.baseline);
  EXPECT_DOUBLE_EQ(back.doffs, 1.5);
  EXPECT_EQ(back.size, cam.size);

  sensor_msgs::CameraInfo unsized = r;
  unsized.width = 0;
  EXPECT_NE(test::errorOf([&] { stereoCameraFromInfos(l, unsized); }).find("right camera_info (frame ) has no image size"),
            std::string::npos);
  const std::string swapped = test::errorOf([&] { stereoCameraFromInfos(r, l); });
  EXPECT_NE(swapped.find("camera_info P matrices"), std::string::npos) << swapped;
  EXPECT_NE(swapped.find("not positive"), std::string::npos) << swapped;
}

// image_pipeline's rectified topics keep the raw camera's camera_info (D non-zero): only P is used, which the
// node says once; a D of zeros (this package's bags) says nothing.
TEST(Conversions, ANonZeroDistortionIsNotedNotRefused) {
  const StereoCamera cam = test::smallRig().camera;
  sensor_msgs::CameraInfo l = cameraInfoFromStereo(cam, false, {}), r = cameraInfoFromStereo(cam, true, {});
  EXPECT_EQ(distortionProblem(l), "");
  l.header.frame_id = "cam_left";
  l.D = {-0.37, 0.2, 0.0, 0.0, 0.0};
  const std::string note = distortionProblem(l);
  EXPECT_NE(note.find("camera_info (frame cam_left) has non-zero distortion D (largest |D| 0.37"), std::string::npos)
      << note;
  EXPECT_NE(note.find("subscribe to image_rect_color, not image_raw"), std::string::npos) << note;
  EXPECT_NO_THROW(stereoCameraFromInfos(l, r));
}

TEST(Conversions, StampsAreExact) {
  const std::int64_t ns = 1317043079287203584;
  const ros::Time t = rosTimeFromNs(ns);
  EXPECT_EQ(t.sec, 1317043079u);
  EXPECT_EQ(t.nsec, 287203584u);
  EXPECT_EQ(nsFromRosTime(t), ns);
  EXPECT_NE(test::errorOf([] { rosTimeFromNs(-5); }).find("outside the range of ros::Time"), std::string::npos);
}
