// Training-time augmentation: rings of a projected depth, ring dropout, random LoS, extrinsic jitter, the
// stereo flip and the photometric changes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include <opencv2/imgproc.hpp>

#include "listereo/data/augmentation.h"
#include "listereo/data/scan_rings.h"

using namespace listereo;
using namespace listereo::data;

namespace {

// A rectified pair of a textured fronto-parallel plane: right(x - d) = left(x), d = f*B / depth.
// LiDAR returns on every 2nd row of the lower half, every column; ring = (rows - row) / 2 - 1.
TrainingSample planePair(int d = 4, int rows = 32, int cols = 64) {
  TrainingSample s;
  s.camera.fx = s.camera.fy = 100;
  s.camera.cx = cols / 2.0;
  s.camera.cy = rows / 2.0;
  s.camera.baseline = 0.5;
  s.camera.size = {cols, rows};
  cv::Mat wide(rows, cols + d, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(wide, cv::RNG::UNIFORM, 0, 256);
  s.left = wide(cv::Rect(0, 0, cols, rows)).clone();   // left(x) = wide(x)
  s.right = wide(cv::Rect(d, 0, cols, rows)).clone();  // right(x - d) = wide(x)
  s.sparse = cv::Mat::zeros(rows, cols, CV_32FC1);
  s.rings = cv::Mat(rows, cols, CV_16UC1, cv::Scalar(kNoRing));
  const float depth = static_cast<float>(s.focalBaseline() / d);
  for (int r = rows / 2; r < rows; r += 2)
    for (int c = 0; c < cols; ++c) {
      s.sparse.at<float>(r, c) = depth;
      s.rings.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>((rows - r) / 2 - 1);
    }
  return s;
}

std::set<int> ringsOf(const cv::Mat& sparse, const cv::Mat& rings) {
  std::set<int> out;
  for (int r = 0; r < sparse.rows; ++r)
    for (int c = 0; c < sparse.cols; ++c)
      if (sparse.at<float>(r, c) > 0) out.insert(rings.at<std::uint16_t>(r, c));
  return out;
}

}  // namespace

TEST(ScanRings, FromElevationOfAProjectedDepth) {
  const TrainingSample s = planePair();
  const cv::Mat rings = ringsFromElevation(s.sparse, s.camera, 0.5);
  EXPECT_EQ(cv::countNonZero(rings != kNoRing), cv::countNonZero(s.sparse));
  // One row: one ring near the centre column; lower rows: lower rings.
  EXPECT_EQ(rings.at<std::uint16_t>(16, 31), rings.at<std::uint16_t>(16, 33));
  EXPECT_GT(rings.at<std::uint16_t>(16, 32), rings.at<std::uint16_t>(18, 32));
  EXPECT_GT(rings.at<std::uint16_t>(18, 32), rings.at<std::uint16_t>(30, 32));
}

TEST(LidarAugmentation, RingDropoutKeepsEveryKthRing) {
  const TrainingSample s = planePair();
  LidarAugmentation o;
  o.ring_keep_every = {2};
  std::set<int> phases;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const TrainingSample a = augmentLidar(s, o, seed, false);
    const std::set<int> kept = ringsOf(a.sparse, s.rings);
    ASSERT_EQ(kept.size(), 4u);  // 8 rings, every 2nd
    phases.insert(*kept.begin() % 2);
    for (int r : kept) EXPECT_EQ(r % 2, *kept.begin() % 2);
    EXPECT_TRUE(a.sparse_target.empty()) << "depth_target input: the target is the input";
    const TrainingSample full = augmentLidar(s, o, seed, true);
    EXPECT_EQ(cv::countNonZero(full.sparse_target), cv::countNonZero(s.sparse)) << "depth_target scan";
  }
  EXPECT_EQ(phases.size(), 2u) << "the phase is drawn per sample";
  o.ring_keep_every = {4};
  EXPECT_EQ(ringsOf(augmentLidar(s, o, 3, false).sparse, s.rings).size(), 2u);
  // Without rings, they come from the elevation.
  TrainingSample no_rings = s;
  no_rings.rings = cv::Mat();
  o.ring_keep_every = {2};
  const int kept = cv::countNonZero(augmentLidar(no_rings, o, 1, false).sparse);
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, cv::countNonZero(s.sparse));
  o.ring_keep_every = {0};
  EXPECT_THROW(augmentLidar(s, o, 1, false), std::invalid_argument);
}

TEST(LidarAugmentation, RandomLevelOfSparsityPerSample) {
  const TrainingSample s = planePair();
  const double all = cv::countNonZero(s.sparse);
  LidarAugmentation o;
  o.los_min = 0.2;
  double lo = 1, hi = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const double kept = cv::countNonZero(augmentLidar(s, o, seed, false).sparse) / all;
    lo = std::min(lo, kept);
    hi = std::max(hi, kept);
  }
  EXPECT_GT(lo, 0.1);
  EXPECT_LT(lo, 0.5);
  EXPECT_GT(hi, 0.7);
}

TEST(LidarAugmentation, ExtrinsicJitterMovesTheInputNotTheTarget) {
  TrainingSample s = planePair();
  cv::Mat sparse = s.sparse.clone(), rings = s.rings.clone();
  const float z = s.sparse.at<float>(16, 10);
  jitterExtrinsics(sparse, rings, s.camera, {0, 0, 0}, {0.25 * z / 100.0, 0, 0});  // fx * tx / z = 0.25 ... px
  jitterExtrinsics(sparse, rings, s.camera, {0, 0, 0}, {0, 0, 0});
  EXPECT_EQ(cv::norm(sparse, s.sparse, cv::NORM_INF), 0) << "below half a pixel: no move";
  cv::Mat moved = s.sparse.clone(), moved_rings = s.rings.clone();
  jitterExtrinsics(moved, moved_rings, s.camera, {0, 0, 0}, {3.0 * z / 100.0, 0, 0});  // 3 px to the right
  EXPECT_FLOAT_EQ(moved.at<float>(16, 13), z);
  EXPECT_EQ(moved.at<float>(16, 0), 0.f);
  EXPECT_EQ(moved_rings.at<std::uint16_t>(16, 13), s.rings.at<std::uint16_t>(16, 10));
  cv::Mat tilted = s.sparse.clone(), tilted_rings;
  jitterExtrinsics(tilted, tilted_rings, s.camera, {2.0 / 100, 0, 0}, {0, 0, 0});  // pitch: about 2 rows
  EXPECT_GT(cv::countNonZero(tilted.row(14)), 50);
  EXPECT_TRUE(tilted_rings.empty());

  LidarAugmentation o;
  o.extrinsic_deg = 1.0;
  o.extrinsic_m = 0.05;
  const TrainingSample a = augmentLidar(s, o, 5, false);
  EXPECT_GT(cv::norm(a.sparse, s.sparse, cv::NORM_L1), 0) << "the input moved";
  EXPECT_EQ(cv::norm(a.sparse_target, s.sparse, cv::NORM_INF), 0) << "the target did not";
}

TEST(StereoFlip, MirrorsAndSwapsSoTheDisparityKeepsItsSign) {
  const int d = 4;
  const TrainingSample s = planePair(d);
  const int w = s.left.cols;
  // Before: left(x) = right(x - d).
  EXPECT_EQ(cv::norm(s.left.colRange(d, w), s.right.colRange(0, w - d), cv::NORM_INF), 0);
  const TrainingSample f = flipStereo(s);
  EXPECT_EQ(cv::norm(f.left.colRange(d, w), f.right.colRange(0, w - d), cv::NORM_INF), 0) << "still x - d";
  EXPECT_EQ(cv::norm(f.left.col(0), s.right.col(w - 1), cv::NORM_INF), 0);
  // A return at left column c is at c - d in the right image, then mirrored.
  const float z = s.sparse.at<float>(20, 30);
  EXPECT_FLOAT_EQ(f.sparse.at<float>(20, (w - 1) - (30 - d)), z);
  EXPECT_EQ(f.rings.at<std::uint16_t>(20, (w - 1) - (30 - d)), s.rings.at<std::uint16_t>(20, 30));
  EXPECT_EQ(cv::countNonZero(f.sparse), cv::countNonZero(s.sparse) - 8 * d) << "x - d < 0 leaves the image";
  EXPECT_DOUBLE_EQ(f.camera.cx, (w - 1) - s.camera.cx);
  EXPECT_DOUBLE_EQ(f.focalBaseline(), s.focalBaseline());
  // Twice is the identity for the images (and the returns that stayed inside).
  const TrainingSample back = flipStereo(f);
  EXPECT_EQ(cv::norm(back.left, s.left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(back.right, s.right, cv::NORM_INF), 0);
  EXPECT_DOUBLE_EQ(back.camera.cx, s.camera.cx);
  EXPECT_FLOAT_EQ(back.sparse.at<float>(20, 30), z);
}

TEST(ImageAugmentation, ChangesWithinTheRangesAndSmallLeftRightDifferences) {
  TrainingSample s = planePair();
  s.right = s.left.clone();
  ImageAugmentation o;
  EXPECT_EQ(augmentImages(s, o, 1).left.data, s.left.data) << "off: the same pixels";
  o.brightness = 0.1;
  const TrainingSample same = augmentImages(s, o, 1);
  EXPECT_EQ(cv::norm(same.left, same.right, cv::NORM_INF), 0) << "stereo_difference 0: one change for both";
  const double shift = cv::mean(same.left)[0] - cv::mean(s.left)[0];
  EXPECT_GT(std::abs(shift), 0.5);
  EXPECT_LE(std::abs(shift), 0.1 * 255 + 1);
  o.stereo_difference = 0.2;
  const TrainingSample differ = augmentImages(s, o, 1);
  const double lr = std::abs(cv::mean(differ.left)[0] - cv::mean(differ.right)[0]);
  EXPECT_GT(lr, 0.0);
  EXPECT_LE(lr, 0.2 * 2 * 0.1 * 255 + 1) << "a small difference";
  EXPECT_EQ(cv::norm(augmentImages(s, o, 1).left, differ.left, cv::NORM_INF), 0) << "a function of the seed";

  ImageAugmentation all{0.05, 0.2, 0.2, 0.1, 0.02, 1.5, 0.1};
  const TrainingSample a = augmentImages(s, all, 9);
  EXPECT_GT(cv::norm(a.left, s.left, cv::NORM_L1), 0);
  EXPECT_EQ(a.sparse.data, s.sparse.data) << "geometry untouched";
  ImageAugmentation blur;
  blur.blur = 3;
  cv::Mat dx_before, dx_after;
  cv::Sobel(s.left, dx_before, CV_32F, 1, 0);
  cv::Sobel(augmentImages(s, blur, 2).left, dx_after, CV_32F, 1, 0);
  EXPECT_LT(cv::norm(dx_after), cv::norm(dx_before)) << "blur removes detail";
  all.stereo_difference = 2;
  EXPECT_THROW(augmentImages(s, all, 1), std::invalid_argument);
}

TEST(Augmentation, OffIsTheIdentityAndOnIsAFunctionOfTheSeed) {
  const TrainingSample s = planePair();
  Augmentation off;
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(augmentSample(s, off, 3, false).sparse.data, s.sparse.data);
  Augmentation on;
  on.flip = 0.5;
  on.lidar.ring_keep_every = {1, 2, 4};
  on.image.contrast = 0.2;
  int flips = 0;
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    const TrainingSample a = augmentSample(s, on, seed, false), b = augmentSample(s, on, seed, false);
    EXPECT_EQ(cv::norm(a.left, b.left, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(a.sparse, b.sparse, cv::NORM_INF), 0);
    flips += a.camera.cx != s.camera.cx;
  }
  EXPECT_GT(flips, 2);
  EXPECT_LT(flips, 14);
}
