// The full-resolution fill fusion: the classical fills it chooses from, its starting point, and
// the network that carries it (grafted onto a trained model by copyMatchingWeights).
#include <gtest/gtest.h>

#include "listereo/core/ip_basic.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/net/disparity_regression.h"
#include "listereo/net/fill_fusion.h"
#include "listereo/net/lidar_fill.h"
#include "listereo/net/listereo_net.h"
#include "listereo/net/weight_transfer.h"
#include "net_test_utils.h"

using namespace listereo;
using namespace listereo::net;

namespace {

float pixel(const torch::Tensor& t, int64_t r, int64_t c) { return t[0][0][r][c].item<float>(); }

ModelConfig liteWithFill() {
  ModelConfig c = test::shippedConfig("lite");
  c.fill_fusion_channels = 8;
  c.fill_levels = 4;
  return c;
}

// One sample's sparse input as the network gets it: D_max - d at the returns [m], 0 elsewhere.
torch::Tensor invertedInput(const cv::Mat& depth, double d_max = 100.0) {
  torch::Tensor t = torch::from_blob(depth.data, {1, 1, depth.rows, depth.cols}, torch::kFloat32).clone();
  return torch::where(t > 0, d_max - t, torch::zeros_like(t));
}

cv::Mat plane(const torch::Tensor& t, int64_t b = 0) {
  const torch::Tensor p = t[b][0].contiguous();
  return cv::Mat(static_cast<int>(p.size(0)), static_cast<int>(p.size(1)), CV_32FC1, p.data_ptr<float>()).clone();
}

}  // namespace

TEST(LidarFill, TheCandidatesAreTheBaselinesInDisparity) {
  // A scan-like pattern: every 4th row, every 3rd column, depths 5..45 m.
  cv::Mat depth = cv::Mat::zeros(40, 60, CV_32FC1);
  for (int r = 1; r < 40; r += 4)
    for (int c = 0; c < 60; c += 3) depth.at<float>(r, c) = 5.f + static_cast<float>((r * 7 + c * 13) % 40);
  const double fb = 388.8;
  const LidarFill f = lidarFill(invertedInput(depth), torch::full({1}, fb), 100.0, 192.0);
  // Independently: the core fills in metres, then f*B / d.
  const cv::Mat nearest_m = nearestFill(depth), ip_m = ipBasicComplete(depth);
  const cv::Mat nearest = plane(f.nearest), ip = plane(f.ip_basic), distance = plane(f.distance);
  for (int r = 0; r < 40; ++r)
    for (int c = 0; c < 60; ++c) {
      EXPECT_NEAR(nearest.at<float>(r, c), fb / nearest_m.at<float>(r, c), 1e-3) << r << "," << c;
      const float ip_expected = ip_m.at<float>(r, c) > 0 ? static_cast<float>(fb / ip_m.at<float>(r, c)) : 0.f;
      EXPECT_NEAR(ip.at<float>(r, c), ip_expected, 1e-3) << r << "," << c;
    }
  // At a return the nearest fill is the return itself, at distance 0; two rows below a ring, 2 px.
  EXPECT_NEAR(nearest.at<float>(5, 6), fb / depth.at<float>(5, 6), 1e-3);
  EXPECT_FLOAT_EQ(distance.at<float>(5, 6), 0.f);
  EXPECT_NEAR(distance.at<float>(7, 6), 2.f, 0.1f);
}

TEST(LidarFill, EachSampleUsesItsOwnFocalBaselineAndTheCeiling) {
  cv::Mat depth = cv::Mat::zeros(8, 8, CV_32FC1);
  depth.at<float>(3, 3) = 10.f;
  depth.at<float>(5, 5) = 0.5f;  // 0.5 m: 777 px at f*B 388.8, above a 192 px ceiling
  const torch::Tensor input = torch::cat({invertedInput(depth), invertedInput(depth)}, 0);
  const LidarFill f = lidarFill(input, torch::tensor({388.8, 194.4}), 100.0, 192.0);
  EXPECT_NEAR(f.nearest[0][0][3][3].item<float>(), 38.88f, 1e-3);
  EXPECT_NEAR(f.nearest[1][0][3][3].item<float>(), 19.44f, 1e-3);
  EXPECT_FLOAT_EQ(f.nearest[0][0][5][5].item<float>(), 192.f);
}

TEST(LidarFill, NoReturnsFillNothing) {
  const LidarFill f = lidarFill(torch::zeros({2, 1, 9, 13}), torch::full({2}, 388.8), 100.0, 192.0);
  EXPECT_EQ(f.nearest.abs().sum().item<float>(), 0.f);
  EXPECT_EQ(f.ip_basic.abs().sum().item<float>(), 0.f);
  EXPECT_TRUE(torch::isinf(f.distance).all().item<bool>());
  EXPECT_THROW(lidarFill(torch::zeros({1, 2, 9, 13}), torch::full({1}, 1.0), 100.0, 192.0), std::invalid_argument);
  EXPECT_THROW(lidarFill(torch::zeros({2, 1, 9, 13}), torch::full({1}, 1.0), 100.0, 192.0), std::invalid_argument);
}

TEST(FillFusion, StartsAsAnEvenChoiceOfTheCandidatesThatReach) {
  torch::manual_seed(1);
  FillFusion fusion(8, 2, 192.f, 100.f, 0.2f);
  cv::Mat depth = cv::Mat::zeros(32, 32, CV_32FC1);
  depth.at<float>(2, 2) = 10.f;  // 40 px at f*B 400; IP-Basic's kernels do not reach the far corner
  const torch::Tensor fb = torch::full({1}, 400.0);
  const torch::Tensor network = torch::full({1, 1, 32, 32}, 10.f), image = torch::rand({1, 3, 32, 32}) * 2 - 1;
  const FillFusionOutput out = fusion->forward(network, image, invertedInput(depth), fb);
  const LidarFill fill = lidarFill(invertedInput(depth), fb, 100.0, 192.0);
  ASSERT_EQ(fill.ip_basic[0][0][31][31].item<float>(), 0.f);
  EXPECT_TRUE(torch::allclose(out.weights.sum(1), torch::ones({1, 32, 32}), 1e-5));
  EXPECT_NEAR(pixel(out.disparity, 2, 2), (10.f + 40.f + pixel(fill.ip_basic, 2, 2)) / 3.f, 1e-3);
  EXPECT_NEAR(pixel(out.disparity, 31, 31), (10.f + 40.f) / 2.f, 1e-3);
  EXPECT_NEAR(out.weights[0][2][31][31].item<float>(), 0.f, 1e-5);
  // Without returns the network is the only candidate.
  const FillFusionOutput empty = fusion->forward(network, image, torch::zeros({1, 1, 32, 32}), fb);
  EXPECT_TRUE(torch::allclose(empty.disparity, network, 1e-5, 1e-5));
}

TEST(FillFusion, LearnsToTrustTheFillWhereItIsRight) {
  // A scene where the LiDAR fills are exact and the network is off by 5 px: a few steps on the L1
  // error move the weight to the fills.
  torch::manual_seed(2);
  FillFusion fusion(8, 3, 192.f, 100.f, 0.2f);
  cv::Mat depth = cv::Mat::zeros(24, 24, CV_32FC1);
  for (int r = 0; r < 24; r += 2) depth.row(r).setTo(20.f);  // every second row holds returns: 20 px at f*B 400
  const torch::Tensor sparse = invertedInput(depth), fb = torch::full({1}, 400.0);
  const torch::Tensor network = torch::full({1, 1, 24, 24}, 25.f), truth = torch::full({1, 1, 24, 24}, 20.f);
  const torch::Tensor image = torch::rand({1, 3, 24, 24}) * 2 - 1;
  torch::optim::Adam adam(fusion->parameters(), torch::optim::AdamOptions(1e-2));
  const auto error = [&] { return (fusion->forward(network, image, sparse, fb).disparity - truth).abs().mean(); };
  const double before = error().item<double>();
  for (int i = 0; i < 60; ++i) {
    adam.zero_grad();
    error().backward();
    adam.step();
  }
  EXPECT_NEAR(before, 5.0 / 3.0, 1e-3);
  EXPECT_LT(error().item<double>(), 0.25 * before);
}

TEST(LiStereoNet, WithFillFusionKeepsTheNetworksDisparityBesideTheFusedOne) {
  torch::manual_seed(3);
  const ModelConfig c = liteWithFill();
  LiStereoNet net(c);
  net->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor l = torch::rand({1, 3, 60, 90}) * 2 - 1, r = torch::rand({1, 3, 60, 90}) * 2 - 1;
  const torch::Tensor sparse = invertSparseDepth((torch::rand({1, 1, 60, 90}) < 0.05).to(torch::kFloat32) * 20.0, 100.0);
  const NetOutput o = net->forward(l, r, sparse, 388.8);
  ASSERT_TRUE(o.disparity_network.defined());
  EXPECT_EQ(o.disparity.sizes(), (std::vector<int64_t>{1, 1, 60, 90}));
  EXPECT_EQ(o.fill_weights.sizes(), (std::vector<int64_t>{1, 3, 60, 90}));
  // Untrained, the stage averages the network and the fills where both fills reach (at the returns, 20 m:
  // 19.44 px, the nearest fill is the return itself).
  const LidarFill fill = lidarFill(sparse, torch::full({1}, 388.8), 100.0, c.maxDisparity());
  const torch::Tensor both = fill.ip_basic > 0;
  const torch::Tensor mean = (o.disparity_network + fill.nearest + fill.ip_basic) / 3.0;
  EXPECT_TRUE(torch::allclose(o.disparity.masked_select(both), mean.masked_select(both), 1e-3, 1e-3));
  EXPECT_TRUE(torch::allclose(fill.nearest.masked_select(sparse > 0), torch::full({1}, 19.44f), 1e-3, 1e-3));
  EXPECT_TRUE(torch::isfinite(o.depth).all().item<bool>());
  // The config round trip keeps the stage.
  EXPECT_EQ(ModelConfig::fromYaml(c.toYaml()).differences(c), "");
}

TEST(WeightTransfer, GraftsATrainedNetworkOntoOneWithAnAddedStage) {
  torch::manual_seed(4);
  ModelConfig plain = test::shippedConfig("lite");
  plain.fill_fusion_channels = 0;  // the paper's output
  LiStereoNet trained(plain);
  LiStereoNet grafted(liteWithFill());
  const WeightTransfer report = copyMatchingWeights(trained, grafted);
  EXPECT_TRUE(report.dropped.empty());
  ASSERT_FALSE(report.kept.empty());
  for (const auto& k : report.kept) EXPECT_NE(k.find("fill_fusion"), std::string::npos) << k;
  trained->eval();
  grafted->eval();
  torch::NoGradGuard no_grad;
  const torch::Tensor l = torch::rand({1, 3, 48, 64}) * 2 - 1, r = torch::rand({1, 3, 48, 64}) * 2 - 1;
  const torch::Tensor sparse = torch::zeros({1, 1, 48, 64});
  // Without returns the fusion passes the network through: the graft computes what the trained net does.
  EXPECT_TRUE(torch::allclose(grafted->forward(l, r, sparse, 388.8).disparity,
                              trained->forward(l, r, sparse, 388.8).disparity, 1e-4, 1e-4));
}
