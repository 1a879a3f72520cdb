// The full-resolution fill fusion: the classical fills it chooses from, its starting point, and
// the network that carries it (grafted onto a trained model by copyMatchingWeights).
#include <gtest/gtest.h>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/fill_fusion.h"
#include "listereo/net/lidar_fill.h"
#include "listereo/net/listereo_net.h"
#include "listereo/net/weight_transfer.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

float pixel(const torch::Tensor& t, int64_t r, int64_t c) { return t[0][0][r][c].item<float>(); }

ModelConfig liteWithFill() {
  ModelConfig c = test::shippedConfig("lite");
  c.fill_fusion_channels = 8;
  c.fill_levels = 4;
  return c;
}

}  // namespace

TEST(LidarFill, ReturnsStayAndHolesTakeTheirCellsReturns) {
  torch::Tensor d = torch::zeros({1, 1, 16, 16});
  d[0][0][4][4] = 10.f;  // a far return ...
  d[0][0][4][5] = 30.f;  // ... and a near one in the same 2x2 cell at level 1 (rows 4-5, columns 4-5)
  const LidarFill f = lidarFill(d, 3);
  EXPECT_FLOAT_EQ(pixel(f.mean, 4, 4), 10.f);
  EXPECT_FLOAT_EQ(pixel(f.nearest, 4, 5), 30.f);
  EXPECT_FLOAT_EQ(pixel(f.level, 4, 4), 0.f);
  // (5, 4) is in their level-1 cell: the nearest fill is the closer return, the mean lies between.
  EXPECT_FLOAT_EQ(pixel(f.level, 5, 4), 1.f);
  EXPECT_FLOAT_EQ(pixel(f.nearest, 5, 4), 30.f);
  EXPECT_GT(pixel(f.mean, 5, 4), 10.f);
  EXPECT_LT(pixel(f.mean, 5, 4), 30.f);
  // Farther pixels are filled at coarser levels, and beyond 2^3 px cells not at all.
  EXPECT_GT(pixel(f.level, 0, 0), 1.f);
  EXPECT_FLOAT_EQ(pixel(f.filled, 0, 0), 1.f);
  EXPECT_FLOAT_EQ(pixel(f.filled, 15, 15), 0.f);
  EXPECT_FLOAT_EQ(pixel(f.nearest, 15, 15), 0.f);
  EXPECT_FLOAT_EQ(pixel(f.level, 15, 15), 3.f);
  // Every filled value is one of the returns' range: the fills never extrapolate.
  EXPECT_LE(f.nearest.max().item<float>(), 30.f);
  EXPECT_GE(f.mean.masked_select(f.filled > 0).min().item<float>(), 10.f - 1e-4f);
}

TEST(LidarFill, NoReturnsFillNothing) {
  const LidarFill f = lidarFill(torch::zeros({2, 1, 9, 13}), 6);
  EXPECT_EQ(f.filled.sum().item<float>(), 0.f);
  EXPECT_EQ(f.mean.abs().sum().item<float>(), 0.f);
  EXPECT_THROW(lidarFill(torch::zeros({1, 2, 9, 13}), 2), std::invalid_argument);
}

TEST(FillFusion, StartsAsAnEvenChoiceWhereTheLidarReachesAndTheNetworkElsewhere) {
  torch::manual_seed(1);
  FillFusion fusion(8, 2, 192.f, 0.2f);
  torch::Tensor lidar = torch::zeros({1, 1, 32, 32});
  lidar[0][0][2][2] = 40.f;  // reaches a 4x4 cell at most (2 levels): the far corner stays unfilled
  const torch::Tensor network = torch::full({1, 1, 32, 32}, 10.f), image = torch::rand({1, 3, 32, 32}) * 2 - 1;
  const FillFusionOutput out = fusion->forward(network, image, lidar);
  EXPECT_TRUE(torch::allclose(out.weights.sum(1), torch::ones({1, 32, 32}), 1e-5));
  EXPECT_NEAR(pixel(out.disparity, 2, 2), (10.f + 40.f + 40.f) / 3.f, 1e-3);
  EXPECT_NEAR(pixel(out.disparity, 31, 31), 10.f, 1e-3);
  EXPECT_NEAR(out.weights[0][0][31][31].item<float>(), 1.f, 1e-5);
}

TEST(FillFusion, LearnsToTrustTheFillWhereItIsRight) {
  // A scene where the LiDAR fill is exact and the network is off by 5 px: a few steps on the L1
  // error move the weight to the fills.
  torch::manual_seed(2);
  FillFusion fusion(8, 3, 192.f, 0.2f);
  torch::Tensor lidar = torch::zeros({1, 1, 24, 24});
  for (int r = 0; r < 24; r += 2) lidar[0][0][r] = 20.f;  // every second row holds returns
  const torch::Tensor network = torch::full({1, 1, 24, 24}, 25.f), truth = torch::full({1, 1, 24, 24}, 20.f);
  const torch::Tensor image = torch::rand({1, 3, 24, 24}) * 2 - 1;
  torch::optim::Adam adam(fusion->parameters(), torch::optim::AdamOptions(1e-2));
  const double before = (fusion->forward(network, image, lidar).disparity - truth).abs().mean().item<double>();
  for (int i = 0; i < 60; ++i) {
    adam.zero_grad();
    const torch::Tensor loss = (fusion->forward(network, image, lidar).disparity - truth).abs().mean();
    loss.backward();
    adam.step();
  }
  const double after = (fusion->forward(network, image, lidar).disparity - truth).abs().mean().item<double>();
  EXPECT_NEAR(before, 5.0 / 3.0, 1e-3);
  EXPECT_LT(after, 0.25 * before);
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
  // At a return (20 m: 19.44 px) the fills are the return: the fused disparity is pulled towards it.
  const torch::Tensor at_return = sparse > 0;
  const torch::Tensor gap_fused = (o.disparity - 388.8 / 20.0).abs().masked_select(at_return);
  const torch::Tensor gap_network = (o.disparity_network - 388.8 / 20.0).abs().masked_select(at_return);
  EXPECT_TRUE(torch::allclose(gap_fused, gap_network / 3.0, 1e-3, 1e-3));
  EXPECT_TRUE(torch::isfinite(o.depth).all().item<bool>());
  // The config round trip keeps the stage.
  EXPECT_EQ(ModelConfig::fromYaml(c.toYaml()).differences(c), "");
}

TEST(WeightTransfer, GraftsATrainedNetworkOntoOneWithAnAddedStage) {
  torch::manual_seed(4);
  LiStereoNet trained(test::shippedConfig("lite"));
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
