// The three outputs of a checkpoint that listereo_eval scores, on a crop of the bundled real KITTI frame:
// listereo (as the node publishes it), listereo_fused (the final output, not anchored) and listereo_net (the
// network's own depth before the fill fusion, with the stage's weights).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/ip_basic.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/core/projection.h"
#include "listereo/eval/listereo_method.h"
#include "listereo/net/fill_fusion.h"
#include "listereo/net/checkpoint.h"

using namespace listereo;
using namespace listereo::eval;

namespace {

const std::string kFrame = std::string(LISTEREO_TEST_DATA) + "/kitti_object/";
const std::string kModel = std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt";

// 128x320 px of the road and the cars in front (bottom middle of the 1242x375 frame), with its scan.
struct Crop {
  cv::Mat left, right, sparse;
  StereoCamera camera;
};
const Crop& crop() {
  static const Crop c = [] {
    const cv::Rect roi(460, 375 - 128, 320, 128);
    const cv::Mat left = cv::imread(kFrame + "left.png"), right = cv::imread(kFrame + "right.png");
    const StereoLidarRig rig = loadKittiObjectCalib(kFrame + "calib.txt", left.size());
    const LidarScan scan = readVelodyneBin(kFrame + "lidar.bin");
    const cv::Mat sparse =
        projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera).depth;
    Crop out{left(roi).clone(), right(roi).clone(), sparse(roi).clone(), rig.camera};
    out.camera.cx -= roi.x;
    out.camera.cy -= roi.y;
    out.camera.size = roi.size();
    return out;
  }();
  return c;
}

// float32: in bfloat16 the network's sparse input (D_max - d) is rounded to 0.25-0.5 m, its fills then differ
// from the core fills of the input that the identity below recomputes.
cv::Mat run(const std::string& checkpoint, LiStereoOutput output, std::unique_ptr<DepthMethod>* keep = nullptr) {
  LiStereoMethodOptions o;
  o.device = "cpu";
  o.precision = "float32";
  o.output = output;
  o.frame.min_confidence = 0;  // the confidence thresholds off: every pixel's depth
  o.frame.pipeline.mask_above_scan.min_confidence = 0;
  auto m = makeLiStereoMethod(checkpoint, o);
  const Crop& c = crop();
  const cv::Mat depth = m->complete({c.left, c.right, c.sparse, c.camera});
  if (keep) *keep = std::move(m);
  return depth;
}

double maxDifference(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

}  // namespace

TEST(LiStereoOutputs, NamesSayWhichOutput) {
  EXPECT_EQ(outputName(LiStereoOutput::Published), "listereo");
  EXPECT_EQ(outputName(LiStereoOutput::Fused), "listereo_fused");
  EXPECT_EQ(outputName(LiStereoOutput::Network), "listereo_net");
  EXPECT_EQ(outputName(LiStereoOutput::Network, false), "limono_net");
  LiStereoMethodOptions o;
  o.device = "cpu";
  o.output = LiStereoOutput::Network;
  EXPECT_EQ(makeLiStereoMethod(kModel, o)->name(), "listereo_net:listereo_lite");
}

TEST(LiStereoOutputs, TheFusedOutputIsTheStagesWeightedSumOfTheNetworkAndTheTwoFills) {
  // The shipped model has the fill fusion: its fused disparity is sum_k w_k * candidate_k, with the network's
  // own disparity (f*B / listereo_net's depth) and the core fills of the input in disparity. A wrong channel
  // order of the weights, or the fused depth passed off as the network's, breaks the identity.
  std::unique_ptr<DepthMethod> net_method;
  const cv::Mat network = run(kModel, LiStereoOutput::Network, &net_method);
  const cv::Mat fused = run(kModel, LiStereoOutput::Fused), published = run(kModel, LiStereoOutput::Published);
  const CandidateWeights w = net_method->candidateWeights();
  ASSERT_EQ(w.names, net::fillFusionCandidates());
  ASSERT_EQ(w.names, (std::vector<std::string>{"network", "nearest", "ip_basic"}));
  const Crop& c = crop();
  const double fb = c.camera.focalBaseline();
  const cv::Mat nearest = nearestFill(c.sparse), ip = ipBasicComplete(c.sparse);
  int checked = 0, agree = 0;
  for (int r = 0; r < fused.rows; ++r)
    for (int col = 0; col < fused.cols; ++col) {
      const float sum = w.maps[0].at<float>(r, col) + w.maps[1].at<float>(r, col) + w.maps[2].at<float>(r, col);
      ASSERT_NEAR(sum, 1.f, 1e-4f);
      const float ip_d = ip.at<float>(r, col) > 0 ? static_cast<float>(fb / ip.at<float>(r, col)) : 0.f;
      const double disparity = w.maps[0].at<float>(r, col) * fb / network.at<float>(r, col) +
                               w.maps[1].at<float>(r, col) * fb / nearest.at<float>(r, col) +
                               w.maps[2].at<float>(r, col) * ip_d;
      const double expected = std::min(fb / disparity, 100.0);  // at most the model's d_max
      ++checked;
      agree += std::abs(expected - fused.at<float>(r, col)) < 0.01 * expected;
    }
  EXPECT_GT(agree, 0.99 * checked);
  EXPECT_GT(maxDifference(network, fused), 0.5);    // the stage changes the network's depth
  EXPECT_GT(maxDifference(published, fused), 0.05);  // and the anchoring the fused one
}

TEST(LiStereoOutputs, WithoutTheStageTheNetworksOutputIsTheFusedOne) {
  net::CheckpointInfo info;
  net::LiStereoNet shipped = net::loadModel(kModel, &info);
  net::ModelConfig config = info.config;
  config.fill_fusion_channels = 0;
  net::LiStereoNet no_stage(config);
  const std::string path = (std::filesystem::temp_directory_path() / "listereo_test_no_fill_fusion.pt").string();
  net::saveWeights(path, no_stage, {});
  std::unique_ptr<DepthMethod> method;
  const cv::Mat network = run(path, LiStereoOutput::Network, &method), fused = run(path, LiStereoOutput::Fused);
  EXPECT_LT(maxDifference(network, fused), 1e-3);
  EXPECT_TRUE(method->candidateWeights().maps.empty());
  EXPECT_NE(method->description().find("the same as its fused output"), std::string::npos) << method->description();
  std::filesystem::remove(path);
}

TEST(LiStereoOutputs, MinConfidenceBlanksExactlyThePixelsBelowItAsTheNode) {
  // The published output with the node's min_confidence at the crop's median confidence: NaN exactly where the
  // confidence (reported as it is) is below it, the same depth bits everywhere else.
  std::unique_ptr<DepthMethod> plain_method;
  const cv::Mat plain = run(kModel, LiStereoOutput::Published, &plain_method);
  const cv::Mat confidence = plain_method->confidence().clone();
  ASSERT_EQ(confidence.size(), plain.size());
  std::vector<float> values(confidence.begin<float>(), confidence.end<float>());
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const float t = values[values.size() / 2];
  LiStereoMethodOptions o;
  o.device = "cpu";
  o.precision = "float32";
  o.frame.pipeline.anchoring.enabled = true;
  o.frame.min_confidence = t;
  o.frame.pipeline.mask_above_scan.min_confidence = 0;
  auto m = makeLiStereoMethod(kModel, o);
  const Crop& c = crop();
  const cv::Mat depth = m->complete({c.left, c.right, c.sparse, c.camera});
  EXPECT_EQ(cv::norm(m->confidence(), confidence, cv::NORM_INF), 0.0) << "the confidence is reported as it is";
  int blanked = 0;
  for (int r = 0; r < depth.rows; ++r)
    for (int col = 0; col < depth.cols; ++col) {
      const float d = depth.at<float>(r, col);
      if (confidence.at<float>(r, col) < t) {
        ++blanked;
        ASSERT_TRUE(std::isnan(d)) << r << "," << col;
      } else {
        ASSERT_EQ(d, plain.at<float>(r, col)) << r << "," << col;
      }
    }
  EXPECT_GT(blanked, 0);
  EXPECT_LT(blanked, static_cast<int>(depth.total()));
  EXPECT_NE(m->description().find("below confidence"), std::string::npos) << m->description();
  // The other outputs are the network's, without the node's threshold.
  o.output = LiStereoOutput::Fused;
  auto fused = makeLiStereoMethod(kModel, o);
  const cv::Mat fused_depth = fused->complete({c.left, c.right, c.sparse, c.camera});
  EXPECT_EQ(cv::countNonZero(fused_depth != fused_depth), 0);
}
