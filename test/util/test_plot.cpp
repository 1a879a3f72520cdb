#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "listereo/util/plot.h"

using namespace listereo;
using namespace listereo::util;

TEST(Plot, DrawsEachSeriesInItsColourAndWritesAPng) {
  const std::vector<PlotSeries> s = {{"ip-basic", {0.01, 0.1, 1}, {3000, 1800, 1200}},
                                     {"listereo", {0.01, 0.1, 1}, {2500, 1300, 900}}};
  PlotOptions o;
  o.title = "RMSE vs LoS";
  o.log_x = true;
  const cv::Mat img = renderLinePlot(s, o);
  ASSERT_EQ(img.size(), o.size);
  // Both palette colours appear (the lines are anti-aliased: count pixels near each colour).
  auto near = [&](cv::Scalar colour) {
    cv::Mat mask;
    cv::inRange(img, colour - cv::Scalar::all(8), colour + cv::Scalar::all(8), mask);
    return cv::countNonZero(mask);
  };
  EXPECT_GT(near(cv::Scalar(180, 119, 31)), 300);
  EXPECT_GT(near(cv::Scalar(14, 127, 255)), 300);
  EXPECT_LT(near(cv::Scalar(44, 160, 44)), 10);  // no third series
  const std::string path = ::testing::TempDir() + "plot.png";
  writeLinePlot(path, s, o);
  EXPECT_EQ(cv::imread(path).size(), o.size);
}

TEST(Plot, RejectsInconsistentSeries) {
  EXPECT_THROW(renderLinePlot({{"bad", {1, 2}, {1}}}, {}), std::invalid_argument);
  PlotOptions o;
  o.log_x = true;
  EXPECT_THROW(renderLinePlot({{"zero", {0, 1}, {1, 2}}}, o), std::invalid_argument);
  EXPECT_NO_THROW(renderLinePlot({{"nan", {1, NAN}, {1, 2}}}, {}));  // skipped, not drawn
}
