// ros <-> core conversions: encodings, clouds without copies, camera_info, stamps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "listereo/ros/conversions.h"
#include "test_util.h"

using namespace listereo;
using namespace listereo::ros;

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

  std::string msg = test::errorOf([&] { colorImageFromMsg(imageMsg(bgr, "bgra8")); });
  EXPECT_NE(msg.find("encoding \"bgra8\" is not supported for colour images"), std::string::npos) << msg;
  sensor_msgs::Image shortData = imageMsg(bgr, "bgr8");
  shortData.data.resize(10);
  msg = test::errorOf([&] { colorImageFromMsg(shortData); });
  EXPECT_NE(msg.find("data has 10 bytes, expected step*height = 105"), std::string::npos) << msg;
  sensor_msgs::Image shortStep = imageMsg(bgr, "bgr8");
  shortStep.step = 7;
  EXPECT_NE(test::errorOf([&] { colorImageFromMsg(shortStep); }).find("step 7 is less than"), std::string::npos);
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
  cv::Mat mm(2, 3, CV_16UC1, cv::Scalar(1000));
  const std::string msg = test::errorOf([&] { depthImageFromMsg(imageMsg(mm, "16UC1")); });
  EXPECT_NE(msg.find("encoding \"16UC1\" is not supported for depth images (expected 32FC1"), std::string::npos)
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
  const KittiStereoCalib rig = test::smallRig();
  ProjectionOptions opt;
  opt.with_intensity = true;
  const SparseDepth a = projectToSparseDepth(view, rig.T_cam_velo, rig.camera, opt);
  const SparseDepth b = projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_velo,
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

TEST(Conversions, StampsAreExact) {
  const std::int64_t ns = 1317043079287203584;
  const ::ros::Time t = rosTimeFromNs(ns);
  EXPECT_EQ(t.sec, 1317043079u);
  EXPECT_EQ(t.nsec, 287203584u);
  EXPECT_EQ(nsFromRosTime(t), ns);
  EXPECT_NE(test::errorOf([] { rosTimeFromNs(-5); }).find("outside the range of ros::Time"), std::string::npos);
}
