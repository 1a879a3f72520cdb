#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "output_messages.h"

using namespace listereo;

namespace {

StereoCamera camera() {
  StereoCamera c;
  c.fx = c.fy = 700;
  c.cx = 4;
  c.cy = 3;
  c.baseline = 0.5;
  c.size = cv::Size(9, 7);
  return c;
}

std_msgs::Header header() {
  std_msgs::Header h;
  h.frame_id = "camera_color_left";
  h.stamp = ros::Time(12, 34);
  return h;
}

}  // namespace

TEST(OutputMessages, DisparityImageAsStereoImageProcFillsIt) {
  cv::Mat disp(7, 9, CV_32FC1, cv::Scalar(35.f));
  disp.at<float>(0, 0) = NAN;
  const auto msg = nodelets::disparityMsg(disp, camera(), 192.0, header());
  EXPECT_EQ(msg.header.stamp, header().stamp);
  EXPECT_EQ(msg.image.header.frame_id, "camera_color_left");
  EXPECT_FLOAT_EQ(msg.f, 700.f);
  EXPECT_FLOAT_EQ(msg.T, 0.5f);
  EXPECT_FLOAT_EQ(msg.min_disparity, 0.f);
  EXPECT_FLOAT_EQ(msg.max_disparity, 192.f);
  EXPECT_GT(msg.delta_d, 0.f);
  EXPECT_EQ(msg.valid_window.width, 9u);
  EXPECT_EQ(msg.valid_window.height, 7u);
  EXPECT_EQ(msg.image.encoding, "32FC1");
  EXPECT_EQ(msg.image.step, 9u * 4);
  float v0, v1;
  std::memcpy(&v0, &msg.image.data[0], 4);
  std::memcpy(&v1, &msg.image.data[4], 4);
  EXPECT_LT(v0, msg.min_disparity);  // invalid
  EXPECT_FLOAT_EQ(v1, 35.f);
  // The consumer's depth: f*T/d = 700*0.5/35 = 10 m.
  EXPECT_FLOAT_EQ(msg.f * msg.T / v1, 10.f);
}

TEST(OutputMessages, OrganizedXyzrgbCloud) {
  cv::Mat depth(7, 9, CV_32FC1, cv::Scalar(10.f));
  depth.at<float>(2, 4) = 100.f;  // beyond max range
  cv::Mat bgr(7, 9, CV_8UC3, cv::Scalar(1, 2, 3));
  const auto msg = nodelets::pointsMsg(depth, bgr, camera(), 2, 80.0, header());
  EXPECT_EQ(msg.width, 5u);
  EXPECT_EQ(msg.height, 4u);
  EXPECT_EQ(msg.point_step, 16u);
  EXPECT_EQ(msg.data.size(), 5u * 4 * 16);
  EXPECT_FALSE(msg.is_dense);
  ASSERT_EQ(msg.fields.size(), 4u);
  EXPECT_EQ(msg.fields[3].name, "rgb");
  auto point = [&](int r, int c, int k) {
    float v;
    std::memcpy(&v, &msg.data[(r * msg.width + c) * 16 + 4 * k], 4);
    return v;
  };
  EXPECT_TRUE(std::isnan(point(1, 2, 2)));  // pixel (row 2, col 4): decimated row 1, column 2
  EXPECT_FLOAT_EQ(point(0, 0, 2), 10.f);
  EXPECT_FLOAT_EQ(point(0, 0, 0), (0 - 4) * 10.f / 700);
  std::uint32_t rgb;
  std::memcpy(&rgb, &msg.data[12], 4);
  EXPECT_EQ(rgb, (3u << 16) | (2u << 8) | 1u);
}

TEST(OutputMessages, ConfidenceImage) {
  cv::Mat conf(2, 3, CV_32FC1, cv::Scalar(0.25f));
  const auto msg = nodelets::floatImageMsg(conf, header());
  EXPECT_EQ(msg.encoding, "32FC1");
  EXPECT_EQ(msg.data.size(), 24u);
  EXPECT_THROW(nodelets::floatImageMsg(cv::Mat(2, 2, CV_8UC1), header()), std::invalid_argument);
}
