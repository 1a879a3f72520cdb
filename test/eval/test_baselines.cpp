// The classical baselines: nearest-neighbour fill, IP-Basic (LiDAR only), SGBM (stereo only).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/metrics.h"
#include "listereo/core/projection.h"
#include "listereo/core/ip_basic.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/eval/baselines/sgbm_stereo.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";

// A road seen from 1.65 m: depth = fy * h / (v - cy) below the horizon, with a box standing on it.
cv::Mat roadScene(cv::Size size, double fy = 720, double cy = 170) {
  cv::Mat depth(size, CV_32FC1, cv::Scalar(0));
  for (int r = 0; r < size.height; ++r)
    for (int c = 0; c < size.width; ++c) {
      const double z = r > cy + 5 ? fy * 1.65 / (r - cy) : 0.0;
      depth.at<float>(r, c) = static_cast<float>(z > 80 ? 0 : z);
    }
  depth(cv::Rect(size.width / 3, static_cast<int>(cy) - 20, size.width / 6, 80)).setTo(12.f);  // a van 12 m ahead
  return depth;
}

// LiDAR-like sampling: every 4th row, every 2nd column, only where there is depth.
cv::Mat sampleSparse(const cv::Mat& dense) {
  cv::Mat sparse = cv::Mat::zeros(dense.size(), CV_32FC1);
  for (int r = 0; r < dense.rows; r += 4)
    for (int c = 0; c < dense.cols; c += 2) sparse.at<float>(r, c) = dense.at<float>(r, c);
  return sparse;
}

}  // namespace

TEST(NearestFill, TakesTheNearestReturn) {
  cv::Mat sparse = cv::Mat::zeros(5, 20, CV_32FC1);
  sparse.at<float>(2, 2) = 5.f;
  sparse.at<float>(2, 17) = 30.f;
  const cv::Mat dense = nearestFill(sparse);
  EXPECT_FLOAT_EQ(dense.at<float>(0, 0), 5.f);
  EXPECT_FLOAT_EQ(dense.at<float>(4, 8), 5.f);
  EXPECT_FLOAT_EQ(dense.at<float>(4, 11), 30.f);
  EXPECT_FLOAT_EQ(dense.at<float>(0, 19), 30.f);
  EXPECT_EQ(cv::countNonZero(nearestFill(cv::Mat::zeros(4, 4, CV_32FC1))), 0);
}

TEST(IpBasic, DenseAndCloseToTheTruthOnARoadScene) {
  const cv::Mat truth = roadScene(cv::Size(400, 300));
  const DepthMetrics m = computeDepthMetrics(ipBasicComplete(sampleSparse(truth)), truth);
  EXPECT_GT(m.coverage, 0.99);
  // Dilation of inverted depth takes the nearer of two LiDAR rows, a bias that grows towards the
  // horizon; still, the relative error stays small.
  EXPECT_LT(m.abs_rel, 0.05);
  EXPECT_GT(m.delta1, 0.97);
}

TEST(IpBasic, ExtrapolationFillsAboveTheTopReturn) {
  cv::Mat sparse = cv::Mat::zeros(200, 100, CV_32FC1);
  for (int r = 120; r < 200; r += 4)
    for (int c = 0; c < 100; c += 2) sparse.at<float>(r, c) = 10.f;
  IpBasicOptions opt;
  opt.extrapolate = true;
  EXPECT_NEAR(ipBasicComplete(sparse, opt).at<float>(5, 50), 10.f, 1e-3);
  opt.extrapolate = false;
  EXPECT_EQ(ipBasicComplete(sparse, opt).at<float>(5, 50), 0.f);
  opt.blur = IpBasicOptions::Blur::Gaussian;
  EXPECT_NEAR(ipBasicComplete(sparse, opt).at<float>(160, 50), 10.f, 1e-3);
}

TEST(IpBasic, NearerReturnWinsAtAnEdge) {
  // Dilating inverted depth keeps foreground edges: a pixel between a 5 m and a 50 m return takes 5 m.
  cv::Mat sparse = cv::Mat::zeros(9, 9, CV_32FC1);
  sparse.at<float>(4, 3) = 5.f;
  sparse.at<float>(4, 5) = 50.f;
  IpBasicOptions opt;
  opt.extrapolate = false;
  EXPECT_NEAR(ipBasicComplete(sparse, opt).at<float>(4, 4), 5.f, 0.5f);
}

namespace {

// Random texture and its copy shifted by `shift` px: right(x) = left(x + shift), disparity `shift` everywhere.
struct ShiftedPair {
  cv::Mat left, right;
  StereoCamera camera;
};
ShiftedPair shiftedTexture(int shift) {
  std::mt19937 rng(7);
  cv::Mat tex(120, 300, CV_8UC1);
  for (auto it = tex.begin<uchar>(); it != tex.end<uchar>(); ++it) *it = static_cast<uchar>(rng() % 256);
  ShiftedPair p;
  cv::cvtColor(tex, p.left, cv::COLOR_GRAY2BGR);
  p.right = cv::Mat::zeros(p.left.size(), p.left.type());
  p.left(cv::Rect(shift, 0, p.left.cols - shift, p.left.rows)).copyTo(p.right(cv::Rect(0, 0, p.left.cols - shift, p.left.rows)));
  p.camera.fx = p.camera.fy = 500;
  p.camera.baseline = 0.5;
  p.camera.size = p.left.size();
  return p;
}

// The disparity is `shift` in the window of columns [first_col, 280) (at least 90 % valid, 95 % of those within
// 1 px) and the depth f*B/d there.
void expectShiftRecovered(const StereoResult& r, int shift, int first_col) {
  int good = 0, valid = 0;
  for (int y = 10; y < 110; ++y)
    for (int x = first_col; x < 280; ++x) {
      const float d = r.disparity.at<float>(y, x);
      if (d <= 0) continue;
      ++valid;
      good += std::abs(d - shift) < 1.f;
      ASSERT_NEAR(r.depth.at<float>(y, x), std::min(250.f / d, 100.f), 1e-3);
    }
  EXPECT_GT(valid, 0.9 * 100 * (280 - first_col));
  EXPECT_GT(good, 0.95 * valid);
}

}  // namespace

TEST(Sgbm, RecoversAKnownShiftOnTexture) {
  const ShiftedPair p = shiftedTexture(20);
  SgbmOptions opt;
  opt.num_disparities = 64;
  expectShiftRecovered(sgbmStereo(p.left, p.right, p.camera, opt), 20, 80);
  opt.max_depth = 10.0;  // 12.5 m everywhere: capped
  double max_depth = 0;
  cv::minMaxLoc(sgbmStereo(p.left, p.right, p.camera, opt).depth, nullptr, &max_depth);
  EXPECT_DOUBLE_EQ(max_depth, 10.0);
}

TEST(Sgbm, TheHhConfigurationIsIssue33sAndRecoversAKnownShift) {
  const SgbmOptions hh = sgbmHhOptions();
  EXPECT_EQ(hh.mode, SgbmMode::FullHH);
  EXPECT_EQ(hh.num_disparities, 128);
  EXPECT_EQ(hh.block_size, 5);
  EXPECT_EQ(hh.p1_per_pixel * 3 * hh.block_size * hh.block_size, 8 * 3 * 25);
  EXPECT_EQ(hh.p2_per_pixel * 3 * hh.block_size * hh.block_size, 32 * 3 * 25);
  EXPECT_EQ(hh.disp12_max_diff, 1);
  EXPECT_EQ(hh.uniqueness_ratio, 10);
  EXPECT_EQ(hh.speckle_window, 100);
  EXPECT_EQ(hh.speckle_range, 2);
  EXPECT_EQ(hh.pre_filter_cap, 63);
  const ShiftedPair p = shiftedTexture(20);
  const StereoResult r = sgbmStereo(p.left, p.right, p.camera, hh);
  // 128 disparities: the left 128 columns have no match (OpenCV marks them invalid; 64 would leave 64).
  expectShiftRecovered(r, 20, 128);
  EXPECT_EQ(cv::countNonZero(r.disparity.colRange(0, 127)), 0);
}

TEST(Baselines, RealKittiFrameWithHeldOutLidar) {
  // 80 % of the returns in, 20 % held out for scoring (fixed seed): every baseline gives finite
  // errors, and the complete ones beat nothing-at-all by far.
  const cv::Mat left = cv::imread(kFrame + "left.png"), right = cv::imread(kFrame + "right.png");
  const auto rig = loadKittiObjectCalib(kFrame + "calib.txt", left.size());
  const auto scan = readVelodyneBin(kFrame + "lidar.bin");
  const cv::Mat sparse =
      projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera).depth;
  cv::Mat input = sparse.clone(), held = cv::Mat::zeros(sparse.size(), CV_32FC1);
  std::mt19937 rng(42);
  for (int r = 0; r < sparse.rows; ++r)
    for (int c = 0; c < sparse.cols; ++c)
      if (sparse.at<float>(r, c) > 0 && rng() % 5 == 0) {
        held.at<float>(r, c) = sparse.at<float>(r, c);
        input.at<float>(r, c) = 0;
      }
  const DepthMetrics nn = computeDepthMetrics(nearestFill(input), held);
  const DepthMetrics ip = computeDepthMetrics(ipBasicComplete(input), held);
  const DepthMetrics sgbm = computeDepthMetrics(sgbmStereo(left, right, rig.camera).depth, held);
  EXPECT_GT(nn.pixels, 3000u);
  for (const auto* m : {&nn, &ip, &sgbm}) {
    EXPECT_TRUE(std::isfinite(m->rmse_mm));
    EXPECT_TRUE(std::isfinite(m->irmse_km));
  }
  EXPECT_LT(nn.rmse_mm, 5000.0);
  EXPECT_LT(ip.rmse_mm, nn.rmse_mm);  // IP-Basic beats the nearest-neighbour floor
  EXPECT_GT(sgbm.coverage, 0.6);
  // SGBM leaves pixels invalid: the devkit's fill scores them from their row, below the full-miss figure.
  const DepthMetrics sgbm_strict =
      computeDepthMetrics(sgbmStereo(left, right, rig.camera).depth, held, {}, MissPolicy::kAsError);
  EXPECT_LT(sgbm.rmse_mm, 0.9 * sgbm_strict.rmse_mm);
  EXPECT_DOUBLE_EQ(sgbm.coverage, sgbm_strict.coverage);
  std::cout << "held-out RMSE [mm]: nn " << nn.rmse_mm << ", ip-basic " << ip.rmse_mm << ", sgbm " << sgbm.rmse_mm
            << " (coverage " << sgbm.coverage << "; " << sgbm_strict.rmse_mm << " with a miss as an error)" << std::endl;
}
