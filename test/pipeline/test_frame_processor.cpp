// The frame processor (pipeline/frame_processor.h) and its masks, on constructed frames.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/test_util.h"
#include "common/tiny_model.h"
#include "listereo/core/depth_conversions.h"
#include "listereo/pipeline/frame_processor.h"
#include "listereo/pipeline/saturation_mask.h"

using namespace listereo;
using namespace listereo::pipeline;

namespace {

// The tiny network (small, random weights: a confidence that varies over the image) on one thread; with
// `validity_channels` > 0 its confidence is a validity head's probability, which the thresholds apply to.
FrameProcessor tinyProcessor(const FrameOptions& options = {}, int validity_channels = 0) {
  torch::manual_seed(5);
  net::EngineOptions o;
  o.device = "cpu";
  o.threads = 1;
  net::ModelConfig config = test::tinyModel();
  config.validity_channels = validity_channels;
  net::LiStereoNet network(config);
  if (validity_channels > 0) {  // a fresh head says 1/2 everywhere: random weights give a confidence that varies
    torch::NoGradGuard no_grad;
    for (auto& p : network->validity_head->parameters()) p.normal_(0.0, 0.5);
  }
  return FrameProcessor(std::make_unique<net::Engine>(network, o), options);
}

// The thresholds off: the confidence as the network gives it, every pixel with its depth.
FrameOptions withoutThresholds() {
  FrameOptions o;
  o.min_confidence = 0;
  o.pipeline.mask_above_scan.min_confidence = 0;
  return o;
}

// The median of a confidence map.
float median(const cv::Mat& confidence) {
  std::vector<float> v(confidence.begin<float>(), confidence.end<float>());
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// The small rig's camera (64x32, cy 15.5) and images (test/common/test_util.h), and no LiDAR depth yet.
struct Scene {
  StereoCamera cam = test::smallRig().camera;
  StereoLidarFrame frame = test::smallFrame(test::smallRig(), 0, 0);
  cv::Mat sparse = cv::Mat::zeros(cam.size, CV_32FC1);
};

// Four scan rows in the lower half: a top of the scan with sky above it.
Scene sceneWithRings() {
  Scene scene;
  for (int r = 16; r < 32; r += 4) scene.sparse.row(r).setTo(12.f);
  return scene;
}

}  // namespace

// The network's ceiling d_max means "that far or farther": published as NaN, not as d_max.
TEST(SaturationMask, SaturatedDepthBecomesNaN) {
  const float d_max = 100.f, fb = 350.f;  // fb = f*B [px*m]
  cv::Mat depth(2, 3, CV_32FC1, cv::Scalar(20.f));
  depth.at<float>(0, 0) = fb / (fb / d_max);  // the clamped disparity's depth, as the network computes it
  depth.at<float>(0, 1) = d_max;
  depth.at<float>(0, 2) = 99.9f;  // a deep but real depth stays
  depth.at<float>(1, 0) = NAN;    // already "no depth" (above the scan)
  cv::Mat disparity = fb / depth, confidence(2, 3, CV_32FC1, cv::Scalar(0.7f));
  const double share = blankSaturatedDepth(depth, disparity, confidence, d_max);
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
  EXPECT_THROW(blankSaturatedDepth(depth, wrong, confidence, d_max), std::invalid_argument);
}

// min_confidence (#34): depth and disparity NaN exactly where the confidence is below it, so no point there; the
// confidence itself is published as it is.
TEST(FrameProcessor, MinConfidenceBlanksExactlyThePixelsBelowIt) {
  FrameProcessor processor = tinyProcessor(withoutThresholds(), 2);
  ASSERT_TRUE(processor.confidenceIsProbability());
  Scene scene = sceneWithRings();
  const StereoCamera& cam = scene.cam;
  const cv::Mat &left = scene.frame.left, &right = scene.frame.right;
  const cv::Mat& sparse = scene.sparse;
  const cv::Mat confidence = processor.processSparse(left, right, sparse, cam).confidence.clone();
  const float t = median(confidence);
  FrameOptions options = withoutThresholds();
  options.min_confidence = t;
  processor.setOptions(options);
  const FrameResult& r = processor.processSparse(left, right, sparse, cam);
  EXPECT_EQ(cv::norm(r.confidence, confidence, cv::NORM_INF), 0.0) << "published as it is";
  const OrganizedCloud cloud = backProject(r.depth, left, cam);  // the node's points message, without its range limit
  int below = 0;
  for (int y = 0; y < cam.size.height; ++y)
    for (int x = 0; x < cam.size.width; ++x) {
      const float z = cloud.points[y * cloud.width + x].z;
      const bool blank = confidence.at<float>(y, x) < t;
      below += blank;
      ASSERT_EQ(std::isnan(r.depth.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(r.disparity.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(z), blank) << y << "," << x;
    }
  EXPECT_GT(below, 0);
  EXPECT_DOUBLE_EQ(r.below_confidence_fraction, below / static_cast<double>(cam.size.area()));
}

// mask_above_scan_min_confidence: above the top ring (no return constrains it) the stricter threshold, below it
// min_confidence alone.
TEST(FrameProcessor, AboveTheScanTheStricterThresholdApplies) {
  FrameProcessor processor = tinyProcessor(withoutThresholds(), 2);
  Scene scene = sceneWithRings();
  const StereoCamera& cam = scene.cam;
  const cv::Mat &left = scene.frame.left, &right = scene.frame.right;
  const cv::Mat& sparse = scene.sparse;
  const cv::Mat confidence = processor.processSparse(left, right, sparse, cam).confidence.clone();
  const cv::Mat above = aboveScanMask(sparse, aboveScanRegion(FrameOptions().pipeline.mask_above_scan));
  ASSERT_GT(cv::countNonZero(above), 0);
  ASSERT_LT(cv::countNonZero(above), cam.size.area());
  const float t = median(confidence);
  FrameOptions options = withoutThresholds();
  options.pipeline.mask_above_scan.min_confidence = t;
  processor.setOptions(options);
  const FrameResult& r = processor.processSparse(left, right, sparse, cam);
  int blanked_above = 0;
  for (int y = 0; y < cam.size.height; ++y)
    for (int x = 0; x < cam.size.width; ++x) {
      const bool blank = above.at<uchar>(y, x) && confidence.at<float>(y, x) < t;
      blanked_above += blank;
      ASSERT_EQ(std::isnan(r.depth.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(r.disparity.at<float>(y, x)), blank) << y << "," << x;
    }
  EXPECT_GT(blanked_above, 0);
}

// A model without a validity head has a depth-spread confidence, which states no probability: never thresholded.
TEST(FrameProcessor, ADepthSpreadConfidenceIsNeverThresholded) {
  FrameOptions options;
  options.min_confidence = 0.99;
  options.pipeline.mask_above_scan.min_confidence = 0.99;
  FrameProcessor processor = tinyProcessor(options);
  ASSERT_FALSE(processor.confidenceIsProbability());
  Scene scene = sceneWithRings();
  const FrameResult& r = processor.processSparse(scene.frame.left, scene.frame.right, scene.sparse, scene.cam);
  EXPECT_EQ(cv::countNonZero(r.depth != r.depth), 0) << "no pixel blanked";
  EXPECT_EQ(r.below_confidence_fraction, 0.0);
}

// mask_above_scan: NaN depth and disparity, 0 confidence above the top ring; a frame without returns is masked above
// the last scan's top, or above the horizon before any scan.
TEST(FrameProcessor, AFrameWithoutReturnsIsMaskedAboveTheLastScansTopOrTheHorizon) {
  FrameOptions options;
  options.pipeline.mask_above_scan.enabled = true;
  FrameProcessor processor = tinyProcessor(options);
  Scene scene;
  const StereoCamera& cam = scene.cam;
  const cv::Mat &left = scene.frame.left, &right = scene.frame.right;
  cv::Mat& sparse = scene.sparse;
  const cv::Mat none = sparse.clone();

  const FrameResult& first = processor.processSparse(left, right, none, cam);  // before any scan
  EXPECT_EQ(first.sky_fallback, "the horizon (row 16)");
  EXPECT_EQ(cv::countNonZero(first.above_scan.rowRange(0, 15)), 15 * 64) << "the rows above row 15.5";
  EXPECT_EQ(cv::countNonZero(first.above_scan.rowRange(15, 32)), 0);

  for (int r = 20; r < 32; r += 4) sparse.row(r).setTo(12.f);
  const FrameResult& scan = processor.processSparse(left, right, sparse, cam);
  EXPECT_TRUE(scan.sky_fallback.empty());
  const cv::Mat above = scan.above_scan.clone();
  ASSERT_GT(cv::countNonZero(above), 0);
  EXPECT_DOUBLE_EQ(scan.above_scan_fraction, cv::countNonZero(above) / static_cast<double>(cam.size.area()));
  for (int y = 0; y < cam.size.height; ++y)
    for (int x = 0; x < cam.size.width; ++x) {
      const bool blank = above.at<std::uint8_t>(y, x) != 0;
      ASSERT_EQ(std::isnan(scan.depth.at<float>(y, x)), blank) << y << "," << x;
      ASSERT_EQ(std::isnan(scan.disparity.at<float>(y, x)), blank) << y << "," << x;
      if (blank) ASSERT_EQ(scan.confidence.at<float>(y, x), 0.f) << y << "," << x;
    }

  const FrameResult& after = processor.processSparse(left, right, none, cam);
  EXPECT_EQ(after.sky_fallback, "the last scan's top");
  EXPECT_EQ(cv::norm(after.above_scan, above, cv::NORM_INF), 0.0);
}
