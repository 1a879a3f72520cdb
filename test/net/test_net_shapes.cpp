// Output shapes and invariants of the whole network in its configurations and variants.
#include <gtest/gtest.h>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/listereo_net.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

NetOutput run(LiStereoNet& net, int64_t B, int64_t H, int64_t W, double fb = 388.8) {
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor l = torch::rand({B, 3, H, W}) * 2 - 1, r = torch::rand({B, 3, H, W}) * 2 - 1;
  const torch::Tensor sparse = invertSparseDepth((torch::rand({B, 1, H, W}) < 0.05).to(torch::kFloat32) * 20.0, 100.0);
  return net->forward(l, r, sparse, fb);
}

void expectShapes(const NetOutput& o, const ModelConfig& c, int64_t B, int64_t H, int64_t W) {
  const int64_t Hp = (H + 7) / 8 * 8, Wp = (W + 7) / 8 * 8, s = c.output_stride;
  const std::vector<int64_t> dist{B, c.disparity_bins, Hp / s, Wp / s}, map{B, 1, H, W};
  EXPECT_EQ(o.logits.sizes(), dist);
  EXPECT_EQ(o.probabilities.sizes(), dist);
  EXPECT_EQ(o.disparity_lowres.sizes(), (std::vector<int64_t>{B, 1, Hp / s, Wp / s}));
  EXPECT_EQ(o.disparity.sizes(), map);
  EXPECT_EQ(o.depth.sizes(), map);
  EXPECT_TRUE(torch::allclose(o.probabilities.sum(1), torch::ones({B, Hp / s, Wp / s}), 1e-4));
  EXPECT_GE(o.disparity.min().item<float>(), 0.f);
  EXPECT_LE(o.disparity.max().item<float>(), c.maxDisparity() + 1e-3f);
  EXPECT_TRUE(torch::isfinite(o.depth).all().item<bool>());
}

}  // namespace

TEST(LiStereoNet, LiteAtFullKittiFrame) {
  torch::manual_seed(0);
  const ModelConfig c = test::shippedConfig("lite");
  LiStereoNet net(c);
  const NetOutput o = run(net, 1, 375, 1242);  // padded to 376x1248 inside
  expectShapes(o, c, 1, 375, 1242);
  EXPECT_EQ(o.logits.size(2), 376 / c.output_stride);
}

TEST(LiStereoNet, LiteAtTrainingCropBatch2WithPerSampleFocalBaseline) {
  torch::manual_seed(0);
  const ModelConfig c = test::shippedConfig("lite");
  LiStereoNet net(c);
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor l = torch::rand({2, 3, 256, 1024}) * 2 - 1, r = torch::rand({2, 3, 256, 1024}) * 2 - 1;
  const torch::Tensor s = torch::zeros({2, 1, 256, 1024});
  const NetOutput o = net->forward(l, r, s, torch::tensor({400.0, 200.0}));
  expectShapes(o, c, 2, 256, 1024);
  // depth = f*B / disparity per sample (where the d_max clamp is not active).
  const torch::Tensor active = o.disparity >= 4.0;
  EXPECT_TRUE(torch::allclose((o.depth[0] * o.disparity[0]).masked_select(active[0]),
                              torch::full({active[0].sum().item<int64_t>()}, 400.f), 1e-3));
  EXPECT_TRUE(torch::allclose((o.depth[1] * o.disparity[1]).masked_select(active[1]),
                              torch::full({active[1].sum().item<int64_t>()}, 200.f), 1e-3));
}

TEST(LiStereoNet, PaperConfigAtSmallSize) {
  torch::manual_seed(0);
  const ModelConfig c = test::shippedConfig("paper");
  LiStereoNet net(c);
  const NetOutput o = run(net, 1, 64, 128);
  expectShapes(o, c, 1, 64, 128);
  EXPECT_EQ(o.logits.size(1), 193);
  EXPECT_EQ(o.logits.size(2), 64);  // full resolution
}

TEST(LiStereoNet, AnyInputSizeIsPaddedAndCroppedBack) {
  torch::manual_seed(0);
  const ModelConfig c = test::shippedConfig("lite");
  LiStereoNet net(c);
  for (auto [h, w] : {std::pair<int64_t, int64_t>{37, 61}, {1, 1}, {8, 200}}) {
    SCOPED_TRACE(std::to_string(h) + "x" + std::to_string(w));
    expectShapes(run(net, 1, h, w), c, 1, h, w);
  }
  // Channels-last, as the Engine runs it: 1x1 features at 8x8 px and less crashed the correlation.
  torch::NoGradGuard no_grad;
  net->eval();
  for (const int64_t side : {1, 8, 16}) {
    SCOPED_TRACE("channels-last " + std::to_string(side));
    const auto cl = torch::MemoryFormat::ChannelsLast;
    const NetOutput o = net->forward(torch::rand({1, 3, side, side}).contiguous(cl),
                                     torch::rand({1, 3, side, side}).contiguous(cl),
                                     torch::zeros({1, 1, side, side}).contiguous(cl), 388.8);
    EXPECT_EQ(o.depth.size(2), side);
    EXPECT_TRUE(torch::isfinite(o.depth).all().item<bool>());
  }
}

TEST(LiStereoNet, LiMonoHasNoRightBranchAndIgnoresTheRightImage) {
  torch::manual_seed(0);
  ModelConfig c = test::shippedConfig("lite");
  c.stereo = false;
  LiStereoNet mono(c);
  EXPECT_TRUE(mono->correlation.is_empty());
  EXPECT_LT(mono->parameterCount(), LiStereoNet(test::shippedConfig("lite"))->parameterCount());
  torch::NoGradGuard no_grad;
  mono->eval();
  const torch::Tensor l = torch::rand({1, 3, 64, 128}), s = torch::zeros({1, 1, 64, 128});
  const NetOutput a = mono->forward(l, torch::Tensor(), s, 388.8);
  const NetOutput b = mono->forward(l, torch::rand({1, 3, 64, 128}), s, 388.8);
  expectShapes(a, c, 1, 64, 128);
  EXPECT_TRUE(torch::equal(a.disparity, b.disparity));
}

TEST(LiStereoNet, SparseInvariantLidarBranchBuildsAndRuns) {
  torch::manual_seed(0);
  ModelConfig c = test::shippedConfig("lite");
  c.lidar_conv = LidarConv::sparse_invariant;
  LiStereoNet net(c);
  EXPECT_TRUE(net->lidar_branch.is_empty());
  ASSERT_FALSE(net->sparse_lidar_branch.is_empty());
  for (const auto& m : net->sparse_lidar_branch->modules(false))
    EXPECT_EQ(m->as<torch::nn::BatchNorm2dImpl>(), nullptr) << "no BatchNorm in the sparsity-invariant branch";
  expectShapes(run(net, 1, 64, 256), c, 1, 64, 256);
  // The paper's layout (bottlenecks) too.
  ModelConfig p = c;
  p.backbone = Backbone::resnet50;
  p.stage_channels = {32, 64};
  p.stage_blocks = {1, 1};
  LiStereoNet bottlenecks(p);
  expectShapes(run(bottlenecks, 1, 32, 64), p, 1, 32, 64);
}

TEST(LiStereoNet, TheRightImageMatters) {
  torch::manual_seed(0);
  LiStereoNet net(test::shippedConfig("lite"));
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor l = torch::rand({1, 3, 64, 128}), s = torch::zeros({1, 1, 64, 128});
  const NetOutput a = net->forward(l, l, s, 388.8);
  const NetOutput b = net->forward(l, torch::rand({1, 3, 64, 128}), s, 388.8);
  EXPECT_FALSE(torch::allclose(a.disparity, b.disparity));
}

TEST(LiStereoNet, BadInputsAreRejectedWithTheShape) {
  LiStereoNet net(test::shippedConfig("lite"));
  torch::NoGradGuard no_grad;
  const torch::Tensor l = torch::rand({1, 3, 32, 32}), s = torch::zeros({1, 1, 32, 32});
  EXPECT_THROW(net->forward(torch::rand({1, 1, 32, 32}), l, s, 1.0), std::invalid_argument);
  EXPECT_THROW(net->forward(l, torch::rand({1, 3, 32, 40}), s, 1.0), std::invalid_argument);
  EXPECT_THROW(net->forward(l, torch::Tensor(), s, 1.0), std::invalid_argument);  // stereo needs the right image
  EXPECT_THROW(net->forward(l, l, torch::zeros({1, 1, 16, 32}), 1.0), std::invalid_argument);
  EXPECT_THROW(net->forward(l, l, s, torch::tensor({1.0, 2.0})), std::invalid_argument);
  try {
    net->forward(l, l, torch::zeros({1, 2, 32, 32}), 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("[1,2,32,32]"), std::string::npos) << e.what();
  }
}

TEST(LidarDisparity, MeanDisparityOfTheReturnsInEachCellAndTheirFraction) {
  // One 4x4 cell with returns at 10 m and 20 m, f*B = 400: disparities 40 and 20 px; one at 1 m: 400 px,
  // above the ceiling of 192 px.
  torch::Tensor depth = torch::zeros({1, 1, 4, 8});
  depth[0][0][0][1] = 10.0;
  depth[0][0][3][2] = 20.0;
  depth[0][0][1][5] = 1.0;
  const torch::Tensor inverted = invertSparseDepth(depth, 100.0), fb = torch::tensor({400.0});
  const LidarDisparity full = lidarDisparity(inverted, fb, 100.0, 192.0, 1);
  EXPECT_NEAR(full.disparity[0][0][0][1].item<float>(), 40.f, 1e-4);
  EXPECT_NEAR(full.disparity[0][0][1][5].item<float>(), 192.f, 1e-4);
  EXPECT_EQ(full.fraction.sum().item<float>(), 3.f);
  EXPECT_EQ((full.disparity * (1 - full.fraction)).abs().sum().item<float>(), 0.f);  // 0 where there is no return
  const LidarDisparity cells = lidarDisparity(inverted, fb, 100.0, 192.0, 4);
  ASSERT_EQ(cells.disparity.sizes(), (std::vector<int64_t>{1, 1, 1, 2}));
  EXPECT_NEAR(cells.disparity[0][0][0][0].item<float>(), 30.f, 1e-4);
  EXPECT_NEAR(cells.fraction[0][0][0][0].item<float>(), 2.f / 16.f, 1e-6);
  EXPECT_NEAR(cells.disparity[0][0][0][1].item<float>(), 192.f, 1e-4);
}

TEST(LiStereoNet, RefinementStartsAsTheIdentityAndSeesTheLidar) {
  torch::manual_seed(0);
  ModelConfig c = test::shippedConfig("lite");
  c.refinement_channels = 8;
  c.fill_fusion_channels = 0;  // the output is the upsampled disparity itself
  LiStereoNet net(c);
  ASSERT_TRUE(net->refinement);
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor l = torch::rand({1, 3, 64, 128}) * 2 - 1, r = torch::rand({1, 3, 64, 128}) * 2 - 1;
  torch::Tensor depth = (torch::rand({1, 1, 64, 128}) < 0.05).to(torch::kFloat32) * 20.0;
  const NetOutput untrained = net->forward(l, r, invertSparseDepth(depth, 100.0), 388.8);
  expectShapes(untrained, c, 1, 64, 128);
  EXPECT_TRUE(torch::allclose(untrained.disparity, net->toInputSize(untrained.disparity_lowres, 64, 128)));

  // Once its last layer is not zero, other LiDAR depths change the refinement's correction.
  net->refinement->correction->conv->weight.normal_(0.0, 0.1);
  auto correction = [&](const torch::Tensor& d) {
    const NetOutput o = net->forward(l, r, invertSparseDepth(d, 100.0), 388.8);
    expectShapes(o, c, 1, 64, 128);
    return o.disparity - net->toInputSize(o.disparity_lowres, 64, 128);
  };
  const torch::Tensor a = correction(depth), b = correction(depth * 0.5);
  EXPECT_GT(a.abs().max().item<float>(), 1e-3f);
  EXPECT_GT((a - b).abs().max().item<float>(), 1e-3f);
}

TEST(LiStereoNet, ConvexUpsamplingStartsAsBilinearAndStaysWithinTheCells) {
  torch::manual_seed(0);
  ModelConfig c = test::shippedConfig("lite");
  c.upsampling_channels = 8;
  c.fill_fusion_channels = 0;  // the output is the upsampled disparity itself
  LiStereoNet net(c);
  ASSERT_TRUE(net->upsampling);
  torch::NoGradGuard no_grad;
  net->eval();
  const NetOutput untrained = run(net, 2, 60, 125);  // padded to 64x128 inside
  expectShapes(untrained, c, 2, 60, 125);
  // Bilinear up to the 0.1 % leak to the cells bilinear does not use.
  const float range = (untrained.disparity_lowres.max() - untrained.disparity_lowres.min()).item<float>();
  EXPECT_LT((untrained.disparity - net->toInputSize(untrained.disparity_lowres, 60, 125)).abs().max().item<float>(),
            0.01f * range + 1e-3f);

  // With other weights, still a convex combination: each pixel within the range of the 3x3 cells around its own.
  net->upsampling->weights->conv->weight.normal_(0.0, 1.0);
  const torch::Tensor features = torch::randn({1, c.decoder_channels.back(), 8, 16});
  const torch::Tensor image = torch::rand({1, 3, 32, 64}) * 2 - 1, coarse = torch::rand({1, 1, 8, 16}) * 192;
  const torch::Tensor up = net->upsampling->forward(features, image, coarse);
  ASSERT_EQ(up.sizes(), (std::vector<int64_t>{1, 1, 32, 64}));
  namespace F = torch::nn::functional;
  const torch::Tensor padded = F::pad(coarse, F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReplicate));
  const auto pool = F::MaxPool2dFuncOptions(3).stride(1);
  auto toPixels = [](const torch::Tensor& t) { return t.repeat_interleave(4, 2).repeat_interleave(4, 3); };
  const torch::Tensor hi = toPixels(F::max_pool2d(padded, pool)), lo = toPixels(-F::max_pool2d(-padded, pool));
  EXPECT_TRUE((up >= lo - 1e-3).all().item<bool>());
  EXPECT_TRUE((up <= hi + 1e-3).all().item<bool>());
  // and no longer bilinear: the weights depend on the image.
  const torch::Tensor other = net->upsampling->forward(features, torch::rand({1, 3, 32, 64}) * 2 - 1, coarse);
  EXPECT_GT((up - other).abs().max().item<float>(), 1e-2f);
}
