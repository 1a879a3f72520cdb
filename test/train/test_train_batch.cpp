#include <gtest/gtest.h>

#include "listereo/data/sampling.h"
#include "listereo/train/batch.h"
#include "train_test_util.h"

using namespace listereo;
using namespace listereo::train;

TEST(Batch, StacksCropsIntoNetworkInputsAndTargets) {
  const data::TrainingSample a = test::planeSample(1, 10.0, true), b = test::planeSample(2, 20.0, true);
  const std::vector<data::TrainingSample> crops{data::cropSample(a, {16, 8, 256, 64}), data::cropSample(b, {0, 8, 256, 64})};
  const Batch self = makeBatch(crops, 100.f, Supervision::kSelf);
  ASSERT_EQ(self.size(), 2u);
  EXPECT_EQ(self.left.sizes(), (std::vector<int64_t>{2, 3, 64, 256}));
  EXPECT_EQ(self.sparse_inverted.sizes(), (std::vector<int64_t>{2, 1, 64, 256}));
  EXPECT_EQ(self.depth_target.sizes(), (std::vector<int64_t>{2, 1, 64, 256}));
  EXPECT_FLOAT_EQ(self.focal_baseline[1].item<float>(), 100.f);
  // Images: RGB planes in [-1, 1] of the crop's pixels (channel 0 is the BGR image's red).
  const cv::Vec3b px = a.left.at<cv::Vec3b>(8 + 5, 16 + 7);
  EXPECT_NEAR(self.left[0][0][5][7].item<float>(), px[2] / 127.5f - 1.f, 1e-6);
  EXPECT_NEAR(self.right[1][2][3][9].item<float>(), b.right.at<cv::Vec3b>(8 + 3, 9)[0] / 127.5f - 1.f, 1e-6);
  // LiDAR input inverted (D_max - d), target in metres, both only where the scan has a return.
  const torch::Tensor valid = self.depth_target > 0;
  EXPECT_EQ(valid.sum().item<int64_t>(), cv::countNonZero(crops[0].sparse) + cv::countNonZero(crops[1].sparse));
  EXPECT_TRUE(torch::allclose(self.sparse_inverted.masked_select(valid), 100.f - self.depth_target.masked_select(valid)));
  EXPECT_EQ(self.sparse_inverted.masked_select(valid.logical_not()).abs().sum().item<float>(), 0.f);
  EXPECT_FLOAT_EQ(self.depth_target[1].max().item<float>(), 20.f);
  // Supervised: the ground truth (dense here) is the target; the input stays the scan.
  const Batch sup = makeBatch(crops, 100.f, Supervision::kGroundTruth);
  EXPECT_EQ((sup.depth_target > 0).sum().item<int64_t>(), 2 * 64 * 256);
  EXPECT_TRUE(torch::equal(sup.sparse_inverted, self.sparse_inverted));
}

TEST(Batch, TheSampleSparseTargetReplacesTheInputAsTarget) {
  data::TrainingSample a = data::cropSample(test::planeSample(1, 10.0, false), {0, 8, 256, 64});
  a.sparse_target = a.sparse.clone();
  a.sparse = cv::Mat::zeros(a.sparse.size(), CV_32FC1);  // everything dropped from the input
  const Batch b = makeBatch({a}, 100.f, Supervision::kSelf);
  EXPECT_EQ(b.sparse_inverted.abs().sum().item<float>(), 0.f);
  EXPECT_EQ((b.depth_target > 0).sum().item<int64_t>(), cv::countNonZero(a.sparse_target));
}

TEST(Batch, BadInputsAreClearErrors) {
  const data::TrainingSample a = test::planeSample(1, 10.0, false);
  EXPECT_THROW(makeBatch({}, 100.f, Supervision::kSelf), std::invalid_argument);
  try {
    makeBatch({a}, 100.f, Supervision::kGroundTruth);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ground truth"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeBatch({a, data::cropSample(a, {0, 0, 64, 32})}, 100.f, Supervision::kSelf), std::invalid_argument);
}

TEST(Batch, TargetsBeyondDMaxAreMasked) {
  // Returns at 110 m (inside max_range 120, beyond D_max 100) are not in the input: no target either.
  data::TrainingSample a = data::cropSample(test::planeSample(1, 110.0, true), {0, 8, 256, 64});
  a.sparse.at<float>(40, 3) = 50.f;
  const Batch self = makeBatch({a}, 100.f, Supervision::kSelf);
  EXPECT_EQ((self.sparse_inverted > 0).sum().item<int64_t>(), 1);
  EXPECT_EQ((self.depth_target > 0).sum().item<int64_t>(), 1);
  EXPECT_FLOAT_EQ(self.depth_target.max().item<float>(), 50.f);
  EXPECT_EQ((makeBatch({a}, 100.f, Supervision::kGroundTruth).depth_target > 0).sum().item<int64_t>(), 0);
}

TEST(Batch, MixedSupervisionUsesTheGroundTruthWhereASampleHasOne) {
  const data::TrainingSample with_gt = data::cropSample(test::planeSample(1, 10.0, true), {0, 8, 256, 64});
  const data::TrainingSample without = data::cropSample(test::planeSample(2, 20.0, false), {0, 8, 256, 64});
  const Batch b = makeBatch({with_gt, without}, 100.f, Supervision::kMixed);
  EXPECT_EQ((b.depth_target[0] > 0).sum().item<int64_t>(), 64 * 256);                      // dense ground truth
  EXPECT_EQ((b.depth_target[1] > 0).sum().item<int64_t>(), cv::countNonZero(without.sparse));  // its returns
  EXPECT_THROW(makeBatch({with_gt, without}, 100.f, Supervision::kGroundTruth), std::invalid_argument);
}
