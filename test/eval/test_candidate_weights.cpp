// The mean weight of a fusion stage's candidates over a band: per image, then averaged over images.
#include <gtest/gtest.h>

#include "listereo/eval/candidate_weights.h"

using namespace listereo::eval;

namespace {

CandidateWeights constant(float network) {
  return {{"network", "nearest"},
          {cv::Mat(4, 4, CV_32FC1, cv::Scalar(network)), cv::Mat(4, 4, CV_32FC1, cv::Scalar(1.f - network))}};
}

}  // namespace

TEST(CandidateWeightMeans, PerImageMeansAveragedOverTheImagesWithPixelsInTheBand) {
  CandidateWeightMeans m;
  CandidateWeights first = constant(0.f);
  first.maps[0].at<float>(0, 0) = 1.f;  // the one pixel of the band in the first image
  first.maps[1].at<float>(0, 0) = 0.f;
  cv::Mat one = cv::Mat::zeros(4, 4, CV_8UC1), three = one.clone();
  one.at<uchar>(0, 0) = 255;
  three.rowRange(1, 2).colRange(0, 3).setTo(255);
  m.add(first, one);
  m.add(constant(0.f), three);
  m.add(constant(0.7f), cv::Mat::zeros(4, 4, CV_8UC1));  // no pixel in the band: skipped
  m.add({}, three);                                       // a method without weights: skipped
  ASSERT_EQ(m.images(), 2u);
  EXPECT_EQ(m.names(), (std::vector<std::string>{"network", "nearest"}));
  ASSERT_EQ(m.mean().size(), 2u);
  EXPECT_DOUBLE_EQ(m.mean()[0], 0.5);  // (1 + 0) / 2 images; pooled over the 4 pixels it would be 0.25
  EXPECT_DOUBLE_EQ(m.mean()[1], 0.5);
  CandidateWeights renamed = constant(0.5f);
  renamed.names = {"network", "ip_basic"};
  EXPECT_THROW(m.add(renamed, one), std::invalid_argument);
  EXPECT_TRUE(CandidateWeightMeans().mean().empty());
}
