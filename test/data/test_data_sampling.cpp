#include <gtest/gtest.h>

#include <set>

#include "listereo/data/sampling.h"
#include "listereo/data/scan_rings.h"
#include "listereo/data/sparsity.h"
#include "listereo/data/training_sample.h"

using namespace listereo;
using namespace listereo::data;

namespace {

// Pixel values encode their coordinates, so a crop can be located in the result.
TrainingSample codedSample(int rows = 60, int cols = 200) {
  TrainingSample s;
  s.left.create(rows, cols, CV_8UC3);
  s.right.create(rows, cols, CV_8UC3);
  s.sparse = cv::Mat::zeros(rows, cols, CV_32FC1);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      s.left.at<cv::Vec3b>(r, c) = cv::Vec3b(r, c % 256, 1);
      s.right.at<cv::Vec3b>(r, c) = cv::Vec3b(r, c % 256, 2);
      s.sparse.at<float>(r, c) = 1.f + r * 1000.f + c;  // dense: every pixel valid
    }
  s.gt = s.sparse * 2;
  s.camera.fx = s.camera.fy = 721.5;
  s.camera.cx = 100.5;
  s.camera.cy = 30.5;
  s.camera.baseline = 0.54;
  s.camera.size = {cols, rows};
  return s;
}

}  // namespace

TEST(Sampling, BottomCropTouchesTheBottomAndStaysInside) {
  const cv::Size image(200, 60), crop(64, 16);
  std::set<int> xs;
  for (std::uint64_t seed = 0; seed < 2000; ++seed) {
    const cv::Rect w = randomBottomCrop(image, crop, seed);
    EXPECT_EQ(w.size(), crop);
    EXPECT_EQ(w.y + w.height, image.height);
    ASSERT_GE(w.x, 0);
    ASSERT_LE(w.x + w.width, image.width);
    xs.insert(w.x);
  }
  // Uniform over the 137 possible columns: 2000 draws reach nearly all, both ends included.
  EXPECT_GT(xs.size(), 125u);
  EXPECT_EQ(*xs.begin(), 0);
  EXPECT_EQ(*xs.rbegin(), image.width - crop.width);
}

TEST(Sampling, CropIsAFunctionOfTheSeed) {
  const cv::Size image(1242, 375), crop(1024, 256);
  EXPECT_EQ(randomBottomCrop(image, crop, 7), randomBottomCrop(image, crop, 7));
  int differ = 0;
  for (std::uint64_t s = 0; s < 20; ++s) differ += randomBottomCrop(image, crop, s) != randomBottomCrop(image, crop, s + 100);
  EXPECT_GT(differ, 15);
}

TEST(Sampling, ZeroCropIsTheWholeImageAndOversizeIsAnError) {
  EXPECT_EQ(randomBottomCrop({200, 60}, {0, 0}, 3), cv::Rect(0, 0, 200, 60));
  EXPECT_EQ(randomBottomCrop({200, 60}, {200, 60}, 3), cv::Rect(0, 0, 200, 60));
  try {
    randomBottomCrop({200, 60}, {1024, 256}, 3);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1024x256"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("200x60"), std::string::npos) << e.what();
  }
}

TEST(Sampling, CroppedSampleIsTheSameWindowOfEveryImage) {
  const TrainingSample s = codedSample();
  const cv::Rect w(30, 44, 64, 16);
  const TrainingSample c = cropSample(s, w);
  EXPECT_EQ(c.focalBaseline(), s.focalBaseline());
  EXPECT_EQ(c.camera.size, w.size());
  EXPECT_DOUBLE_EQ(c.camera.cx, 100.5 - 30);  // the principal point moves with the window
  EXPECT_DOUBLE_EQ(c.camera.cy, 30.5 - 44);
  ASSERT_EQ(c.size(), w.size());
  for (const cv::Mat* m : {&c.left, &c.right}) {
    EXPECT_EQ(m->at<cv::Vec3b>(0, 0)[0], 44);
    EXPECT_EQ(m->at<cv::Vec3b>(0, 0)[1], 30);
    EXPECT_EQ(m->at<cv::Vec3b>(15, 63)[0], 59);
  }
  EXPECT_EQ(c.right.at<cv::Vec3b>(0, 0)[2], 2);
  EXPECT_FLOAT_EQ(c.sparse.at<float>(0, 0), 1.f + 44 * 1000.f + 30);
  EXPECT_FLOAT_EQ(c.gt.at<float>(15, 63), 2 * (1.f + 59 * 1000.f + 93));
  EXPECT_EQ(c.left.data, s.left.ptr(44, 30)) << "a crop is a view, not a copy";
}

TEST(Sampling, LevelOfSparsityKeepsTheFractionAndOnlyOriginalValues) {
  const TrainingSample s = codedSample(120, 400);
  SamplingOptions opt;
  opt.crop = {256, 64};
  opt.los = 0.3;
  const TrainingSample p = prepareTrainingInput(s, opt, 11);
  const TrainingSample full = cropSample(s, randomBottomCrop(s.size(), opt.crop, 11));
  EXPECT_NEAR(cv::countNonZero(p.sparse) / static_cast<double>(p.sparse.total()), 0.3, 0.02);
  cv::Mat kept_differs = (p.sparse != full.sparse) & (p.sparse != 0);
  EXPECT_EQ(cv::countNonZero(kept_differs), 0);
  EXPECT_EQ(cv::countNonZero(p.gt != full.gt), 0) << "LoS thins the LiDAR input, never the ground truth";
  // Another seed drops other pixels; LoS 1 keeps every pixel.
  const TrainingSample q = prepareTrainingInput(s, opt, 12);
  EXPECT_GT(cv::countNonZero(p.sparse != q.sparse), 0);
  opt.los = 1;
  EXPECT_EQ(cv::countNonZero(prepareTrainingInput(s, opt, 11).sparse), 256 * 64);
  opt.los = 1.5;
  EXPECT_THROW(prepareTrainingInput(s, opt, 11), std::invalid_argument);
}

TEST(Sampling, FullScanTargetKeepsTheReturnsLoSDroppedFromTheInput) {
  const TrainingSample s = codedSample(120, 400);
  SamplingOptions opt;
  opt.crop = {256, 64};
  opt.los = 0.5;
  EXPECT_TRUE(prepareTrainingInput(s, opt, 11).sparse_target.empty()) << "the paper's target: the input itself";
  opt.target_full_scan = true;
  const TrainingSample p = prepareTrainingInput(s, opt, 11);
  const TrainingSample full = cropSample(s, randomBottomCrop(s.size(), opt.crop, 11));
  ASSERT_FALSE(p.sparse_target.empty());
  EXPECT_EQ(cv::countNonZero(p.sparse_target != full.sparse), 0);
  EXPECT_NEAR(cv::countNonZero(p.sparse) / static_cast<double>(p.sparse.total()), 0.5, 0.03);
  opt.los = 1;
  EXPECT_TRUE(prepareTrainingInput(s, opt, 11).sparse_target.empty()) << "nothing dropped: the input is the scan";
}

TEST(Sampling, HeldOutReturnsNeverReachInputOrTarget) {
  const TrainingSample s = codedSample(120, 400);
  const HeldOutSplit split = holdOutSparse(s.sparse, 0.2, 20181001);  // what listereo_eval scores
  SamplingOptions opt;
  opt.crop = {256, 64};
  opt.los = 0.7;
  opt.target_full_scan = true;
  opt.held_out_fraction = 0.2;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const cv::Rect window = randomBottomCrop(s.size(), opt.crop, seed);
    const TrainingSample p = prepareTrainingInput(s, opt, seed);
    const cv::Mat scored = split.target(window) > 0;
    EXPECT_GT(cv::countNonZero(scored), 0);
    EXPECT_EQ(cv::countNonZero(scored & (p.sparse > 0)), 0) << "a scored pixel in the input";
    EXPECT_EQ(cv::countNonZero(scored & (p.sparse_target > 0)), 0) << "a scored pixel in the loss";
    EXPECT_EQ(cv::countNonZero(p.sparse_target != split.input(window)), 0) << "every other return is a target";
  }
  opt.held_out_fraction = 1;
  EXPECT_THROW(prepareTrainingInput(s, opt, 3), std::invalid_argument);
}

TEST(TrainingSample, ProjectsTheScanWithTheCalibration) {
  StereoLidarRig rig;
  rig.camera.fx = rig.camera.fy = 100;
  rig.camera.cx = 50;
  rig.camera.cy = 20;
  rig.camera.baseline = 0.5;
  rig.camera.size = {100, 40};
  StereoLidarFrame frame;
  frame.stamp_ns = 5;
  frame.left = cv::Mat(40, 100, CV_8UC3, cv::Scalar(1, 2, 3));
  frame.right = frame.left.clone();
  frame.scan.xyzi = {0.f, 0.f, 10.f, 0.f, 1.f, 0.f, 5.f, 0.f};  // identity T_cam_lidar: camera coordinates
  const TrainingSample s = makeTrainingSample(frame, rig, ProjectionOptions{});
  EXPECT_DOUBLE_EQ(s.focalBaseline(), 50.0);
  EXPECT_FLOAT_EQ(s.sparse.at<float>(20, 50), 10.f);
  EXPECT_FLOAT_EQ(s.sparse.at<float>(20, 70), 5.f);
  EXPECT_EQ(cv::countNonZero(s.sparse), 2);
  EXPECT_FALSE(s.hasGroundTruth());
  // Each return carries its ring: with no ring field and one sweep, from the elevation (0 and 1).
  ASSERT_EQ(s.rings.type(), CV_16UC1);
  EXPECT_EQ(cv::countNonZero(s.rings != kNoRing), 2);
  EXPECT_EQ(cv::countNonZero((s.rings != kNoRing) & (s.sparse == 0)), 0);
  EXPECT_EQ(s.rings.at<std::uint16_t>(20, 70), 0) << "the lower return: ring 0";
  StereoLidarFrame with_rings = frame;
  with_rings.scan.ring = {7, 3};
  const TrainingSample r = makeTrainingSample(with_rings, rig, ProjectionOptions{});
  EXPECT_EQ(r.rings.at<std::uint16_t>(20, 50), 7);
  EXPECT_EQ(r.rings.at<std::uint16_t>(20, 70), 3);
  EXPECT_EQ(cv::countNonZero(cropSample(r, {40, 10, 40, 20}).rings != kNoRing), 2) << "a crop keeps the rings";

  ProjectionOptions near_only;
  near_only.max_range = 8;
  EXPECT_EQ(cv::countNonZero(makeTrainingSample(frame, rig, near_only).sparse), 1) << "settings are applied";

  StereoLidarFrame no_lidar = frame;
  no_lidar.scan = {};
  EXPECT_THROW(makeTrainingSample(no_lidar, rig, {}), std::invalid_argument);
  no_lidar.depth_sparse = cv::Mat(40, 100, CV_32FC1, cv::Scalar(3.f));
  EXPECT_EQ(cv::countNonZero(makeTrainingSample(no_lidar, rig, {}).sparse), 4000);
  EXPECT_TRUE(makeTrainingSample(no_lidar, rig, {}).rings.empty()) << "no scan: rings unknown";
  no_lidar.depth_gt = cv::Mat(10, 10, CV_32FC1, cv::Scalar(3.f));
  EXPECT_THROW(makeTrainingSample(no_lidar, rig, {}), std::invalid_argument);
  StereoLidarFrame small = frame;
  small.left = cv::Mat(20, 50, CV_8UC3);
  EXPECT_THROW(makeTrainingSample(small, rig, {}), std::invalid_argument);
}
