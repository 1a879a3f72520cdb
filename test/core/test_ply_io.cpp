#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cstring>

#include "listereo/core/ply_io.h"
#include "listereo/core/visualization.h"

using namespace listereo;

namespace {

OrganizedCloud threePoints() {
  OrganizedCloud c;
  c.width = 3;
  c.height = 1;
  c.points = {{1.f, 2.f, 3.f, 10, 20, 30}, {NAN, NAN, NAN, 0, 0, 0}, {-1.f, 0.5f, 40.f, 255, 0, 0}};
  return c;
}

}  // namespace

TEST(Ply, WritesFinitePointsAsBinaryLittleEndian) {
  const std::string path = ::testing::TempDir() + "cloud.ply";
  EXPECT_EQ(writePly(path, threePoints()), 2u);
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  const auto end = bytes.find("end_header\n");
  ASSERT_NE(end, std::string::npos);
  EXPECT_NE(bytes.find("element vertex 2\n"), std::string::npos);
  const std::size_t body = end + 11;
  EXPECT_EQ(bytes.size() - body, 2u * 15);
  float xyz[3];
  std::memcpy(xyz, bytes.data() + body + 15, 12);
  EXPECT_FLOAT_EQ(xyz[2], 40.f);
  EXPECT_EQ(static_cast<unsigned char>(bytes[body + 15 + 12]), 255);
  EXPECT_THROW(writePly("/nonexistent/dir/c.ply", threePoints()), std::runtime_error);
}

TEST(CloudView, DrawsThePointsInFrontOfTheViewer) {
  OrganizedCloud road;
  for (int i = 0; i < 400; ++i) road.points.push_back({float(i % 20) - 10.f, 1.65f, 5.f + float(i / 20), 0, 200, 0});
  const cv::Mat view = renderCloudView(road, cv::Size(320, 200), 300.0);
  ASSERT_EQ(view.size(), cv::Size(320, 200));
  std::vector<cv::Mat> ch;
  cv::split(view, ch);
  EXPECT_GT(cv::countNonZero(ch[1] == 200), 300);  // the green road shows up
}
