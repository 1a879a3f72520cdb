#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "../common/tiny_model.h"
#include "dense_depth_processor.h"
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

// The network's ceiling d_max means "that far or farther": published as NaN, not as d_max.
TEST(OutputMessages, SaturatedDepthBecomesNaN) {
  const float d_max = 100.f, fb = 350.f;  // fb = f*B [px*m]
  cv::Mat depth(2, 3, CV_32FC1, cv::Scalar(20.f));
  depth.at<float>(0, 0) = fb / (fb / d_max);  // the clamped disparity's depth, as the network computes it
  depth.at<float>(0, 1) = d_max;
  depth.at<float>(0, 2) = 99.9f;  // a deep but real depth stays
  depth.at<float>(1, 0) = NAN;    // already "no depth" (above the scan)
  cv::Mat disparity = fb / depth, confidence(2, 3, CV_32FC1, cv::Scalar(0.7f));
  const double share = nodelets::blankSaturatedDepth(depth, disparity, confidence, d_max);
  EXPECT_DOUBLE_EQ(share, 2.0 / 6);
  EXPECT_TRUE(std::isnan(depth.at<float>(0, 0)));
  EXPECT_TRUE(std::isnan(depth.at<float>(0, 1)));
  EXPECT_TRUE(std::isnan(disparity.at<float>(0, 1)));
  EXPECT_FLOAT_EQ(confidence.at<float>(0, 1), 0.f);
  EXPECT_FLOAT_EQ(depth.at<float>(0, 2), 99.9f);
  EXPECT_FLOAT_EQ(confidence.at<float>(0, 2), 0.7f);
  EXPECT_TRUE(std::isnan(depth.at<float>(1, 0)));
  EXPECT_FLOAT_EQ(depth.at<float>(1, 1), 20.f);
  cv::Mat wrong(2, 2, CV_32FC1);
  EXPECT_THROW(nodelets::blankSaturatedDepth(depth, wrong, confidence, d_max), std::invalid_argument);
}

// min_confidence (#34): depth and disparity NaN exactly where the confidence is below it, so no point there; the
// confidence itself is published as it is.
TEST(OutputMessages, MinConfidenceBlanksExactlyThePixelsBelowIt) {
  torch::manual_seed(5);
  const net::ModelConfig c = test::tinyModel();  // small, random weights: a confidence that varies over the image
  net::EngineOptions o;
  o.device = "cpu";
  o.threads = 1;
  nodelets::DenseDepthProcessor processor(std::make_unique<net::Engine>(net::LiStereoNet(c), o), {});
  StereoCamera cam = camera();
  cam.size = cv::Size(64, 48);
  cam.cx = 32;
  cam.cy = 24;
  cv::Mat left(48, 64, CV_8UC3), right(48, 64, CV_8UC3), sparse = cv::Mat::zeros(48, 64, CV_32FC1);
  cv::randu(left, 0, 255);
  cv::randu(right, 0, 255);
  for (int r = 24; r < 48; r += 4) sparse.row(r).setTo(12.f);
  const cv::Mat confidence = processor.processSparse(left, right, sparse, cam).confidence.clone();
  std::vector<float> v(confidence.begin<float>(), confidence.end<float>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  const float t = v[v.size() / 2];
  processor.setMinConfidence(t);
  const nodelets::DenseDepthResult& r = processor.processSparse(left, right, sparse, cam);
  EXPECT_EQ(cv::norm(r.confidence, confidence, cv::NORM_INF), 0.0) << "published as it is";
  const auto msg = nodelets::pointsMsg(r.depth, left, cam, 1, 80.0, header());
  int below = 0;
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      float z;
      std::memcpy(&z, &msg.data[(y * msg.width + x) * 16 + 8], 4);
      const bool blank = confidence.at<float>(y, x) < t;
      below += blank;
      ASSERT_EQ(std::isnan(r.depth.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(r.disparity.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(z), blank) << y << "," << x;
    }
  EXPECT_GT(below, 0);
  EXPECT_DOUBLE_EQ(r.below_confidence_fraction, below / 3072.0);
}
