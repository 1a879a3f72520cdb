#include <gtest/gtest.h>

#include "listereo/data/sparsity.h"

using namespace listereo;
using namespace listereo::data;

namespace {

cv::Mat denseOnes(int rows = 200, int cols = 300) { return cv::Mat(rows, cols, CV_32FC1, cv::Scalar(7.f)); }

}  // namespace

TEST(Sparsity, LevelOfSparsityKeepsTheRequestedFraction) {
  const cv::Mat in = denseOnes();
  for (double keep : {0.01, 0.1, 0.3, 0.6, 0.8}) {
    const double kept = cv::countNonZero(subsampleSparse(in, keep, 1)) / static_cast<double>(in.total());
    EXPECT_NEAR(kept, keep, 0.01) << keep;
  }
  EXPECT_EQ(cv::countNonZero(subsampleSparse(in, 1.0, 1)), static_cast<int>(in.total()));
  EXPECT_EQ(cv::countNonZero(subsampleSparse(in, 0.0, 1)), 0);
}

TEST(Sparsity, SameSeedSamePixelsAndNested) {
  const cv::Mat in = denseOnes();
  const cv::Mat a = subsampleSparse(in, 0.3, 5), b = subsampleSparse(in, 0.3, 5), c = subsampleSparse(in, 0.3, 6);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  EXPECT_GT(cv::countNonZero(a != c), 0);
  // One hash per pixel: a sparser level keeps a subset of a denser one (the sweep is monotone).
  const cv::Mat sparser = subsampleSparse(in, 0.1, 5);
  EXPECT_EQ(cv::countNonZero((sparser > 0) & (a == 0)), 0);
}

TEST(Sparsity, HeldOutSplitIsDisjointAndComplete) {
  cv::Mat in = denseOnes();
  in(cv::Rect(0, 0, 50, 50)).setTo(0);  // empty pixels stay empty on both sides
  const HeldOutSplit s = holdOutSparse(in, 0.2, 42);
  EXPECT_EQ(cv::countNonZero((s.input > 0) & (s.target > 0)), 0);
  EXPECT_EQ(cv::countNonZero((s.input > 0) | (s.target > 0)), cv::countNonZero(in));
  EXPECT_NEAR(cv::countNonZero(s.target) / static_cast<double>(cv::countNonZero(in)), 0.2, 0.01);
  // The split depends on the pixel, not on which other pixels are valid.
  cv::Mat other = denseOnes();
  const HeldOutSplit t = holdOutSparse(other, 0.2, 42);
  EXPECT_EQ(s.target.at<float>(100, 100) > 0, t.target.at<float>(100, 100) > 0);
  EXPECT_EQ(cv::countNonZero((s.target > 0) != (t.target > 0) & (in > 0)), 0);
}

TEST(Sparsity, RejectsBadArguments) {
  EXPECT_THROW(subsampleSparse(denseOnes(), 1.5, 0), std::invalid_argument);
  EXPECT_THROW(holdOutSparse(denseOnes(), 0.0), std::invalid_argument);
  EXPECT_THROW(holdOutSparse(cv::Mat::zeros(3, 3, CV_8UC1)), std::invalid_argument);
}
