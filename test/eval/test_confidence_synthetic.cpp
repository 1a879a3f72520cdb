// The published confidence ranks the error: on a synthetic street with ground truth (held-out seed 1000,
// which the shipped model never saw), the depth's mean absolute error falls from the lowest confidence
// quartile to the highest, anchored (as the node runs) and for the network alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <vector>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/engine.h"
#include "common/synthetic_street.h"
#include "listereo/sim/generator.h"

using namespace listereo;
using namespace listereo::net;

namespace {

const sim::Generator& street() { return test::syntheticStreet(1000, 1).generator; }

const sim::SimFrame& frame() { return test::syntheticStreet(1000, 1).frames.front(); }

// [m] MAE of `depth` against the ground truth in each confidence quartile, lowest confidence first.
std::vector<double> maeByConfidenceQuartile(const cv::Mat& depth, const cv::Mat& confidence, const cv::Mat& gt) {
  std::vector<std::pair<float, float>> pixels;  // (confidence, |error| [m])
  for (int r = 0; r < gt.rows; ++r)
    for (int c = 0; c < gt.cols; ++c)
      if (gt.at<float>(r, c) > 0)
        pixels.emplace_back(confidence.at<float>(r, c), std::abs(depth.at<float>(r, c) - gt.at<float>(r, c)));
  std::sort(pixels.begin(), pixels.end());
  std::vector<double> mae;
  for (std::size_t q = 0; q < 4; ++q) {
    const std::size_t a = pixels.size() * q / 4, b = pixels.size() * (q + 1) / 4;
    double sum = 0;
    for (std::size_t i = a; i < b; ++i) sum += pixels[i].second;
    mae.push_back(sum / static_cast<double>(b - a));
  }
  return mae;
}

std::vector<double> quartilesOf(bool anchored) {
  static Engine engine(std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt", EngineOptions{"cpu", 2});
  engine.setAnchored(anchored);
  const StereoLidarFrame& f = frame().frame;
  const EngineOutput out = engine.infer(f.left, f.right, f.depth_sparse, street().rig().camera);
  double lo, hi;
  cv::minMaxLoc(out.confidence, &lo, &hi);
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  return maeByConfidenceQuartile(out.depth, out.confidence, f.depth_gt);
}

void expectFalling(const std::vector<double>& mae) {
  std::cout << "MAE [m] by confidence quartile, lowest first: " << mae[0] << ", " << mae[1] << ", " << mae[2] << ", "
            << mae[3] << "\n";
  for (std::size_t q = 1; q < mae.size(); ++q)
    EXPECT_LT(mae[q], mae[q - 1]) << "quartile " << q;
}

}  // namespace

// The formula (engine.h): 1 / (1 + sigma_z / 1 m), sigma_z the spread of the bins' depths.
TEST(Confidence, IsOneForOneDepthAndFallsWithTheSpreadInMetres) {
  const torch::Tensor bins = torch::arange(5, torch::kFloat32) * 4;  // 0, 4, 8, 12, 16 px
  const torch::Tensor fb = torch::full({1}, 400.0);                  // f*B [px*m]: 4 px = 100 m, 8 px = 50 m
  torch::Tensor p = torch::zeros({1, 5, 1, 3});
  p[0][2][0][0] = 1;                       // one bin: 50 m
  p[0][1][0][1] = p[0][2][0][1] = 0.5;     // 100 and 50 m: sigma 25 m
  p[0][3][0][2] = p[0][4][0][2] = 0.5;     // 33.3 and 25 m: sigma 4.17 m, the same 4 px apart
  const torch::Tensor c = depthSpreadConfidence(p, bins, fb, 100.0);
  EXPECT_NEAR(c[0][0][0][0].item<float>(), 1.0, 1e-6);
  EXPECT_NEAR(c[0][0][0][1].item<float>(), 1.0 / 26.0, 1e-5);
  EXPECT_NEAR(c[0][0][0][2].item<float>(), 1.0 / (1.0 + (100.0 / 3.0 - 25.0) / 2.0), 1e-5);
  // Disparity 0 (the first bin) is depth d_max, not infinity.
  p = torch::zeros({1, 5, 1, 1});
  p[0][0][0][0] = p[0][1][0][0] = 0.5;  // d_max and 100 m
  EXPECT_NEAR(depthSpreadConfidence(p, bins, fb, 100.0).item<float>(), 1.0, 1e-6);
}

TEST(Confidence, ErrorFallsOverTheConfidenceQuartilesAnchored) { expectFalling(quartilesOf(true)); }

TEST(Confidence, ErrorFallsOverTheConfidenceQuartilesNetworkAlone) { expectFalling(quartilesOf(false)); }
