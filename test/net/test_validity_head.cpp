// The validity head (#34): the shipped model carries one fitted onto the 17 Dec network, whose depth it leaves bit
// for bit; without a head, the published confidence is the depth spread as before; grafted, the depth stays bit for
// bit and the head starts at 1/2; its label and loss on constructed pixels.
#include <cmath>

#include <gtest/gtest.h>

#include "listereo/net/checkpoint.h"
#include "listereo/net/disparity_regression.h"
#include "listereo/net/engine.h"
#include "listereo/net/listereo_net.h"
#include "listereo/net/preprocessing.h"
#include "listereo/net/validity_loss.h"
#include "listereo/net/weight_transfer.h"
#include "net_test_utils.h"

using namespace listereo;
using namespace listereo::net;

namespace {

const std::string kShipped = std::string(LISTEREO_MODEL_DIR) + "/listereo_lite.pt";

// The Engine's reference path: float32, NCHW, no anchoring (the network's own output).
EngineOptions referenceOptions() {
  EngineOptions o;
  o.device = "cpu";
  o.threads = 1;
  o.precision = "float32";
  o.channels_last = false;
  o.anchoring.enabled = false;
  o.network_stages = true;  // depth_network too, compared below
  return o;
}

struct Frame {
  cv::Mat left, right, sparse;
  StereoCamera camera;
};

// A textured plane at 12 m with returns on every 4th row of the lower half.
Frame planeFrame(int h = 64, int w = 96) {
  cv::Mat wide(h, w + 8, CV_8UC3);
  cv::randu(wide, 0, 255);
  Frame f;
  f.left = wide.colRange(0, w).clone();
  f.right = wide.colRange(8, w + 8).clone();
  f.sparse = cv::Mat::zeros(h, w, CV_32FC1);
  for (int r = h / 2; r < h; r += 4) f.sparse.row(r).setTo(12.f);
  f.camera.fx = f.camera.fy = 200;
  f.camera.cx = w / 2.0;
  f.camera.cy = h / 2.0;
  f.camera.baseline = 0.48;  // f*B = 96: 8 px at 12 m
  f.camera.size = {w, h};
  return f;
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

torch::Tensor row(std::vector<float> v) { return torch::tensor(v).view({1, 1, 1, -1}); }

// The shipped model's network without its head (the 17 Dec file's weights).
LiStereoNet shippedWithoutHead() {
  LiStereoNet shipped = loadModel(kShipped);
  ModelConfig c = shipped->config();
  c.validity_channels = 0;
  LiStereoNet plain(c);
  copyMatchingWeights(shipped, plain);
  return plain;
}

}  // namespace

TEST(ValidityHead, TheShippedHeadLeavesEveryDepthBitOfItsNetwork) {
  LiStereoNet shipped = loadModel(kShipped);
  EXPECT_EQ(shipped->config().validity_channels, 8);
  EXPECT_EQ(shipped->parameterCount(), 911885);
  const Frame f = planeFrame();
  Engine with(shipped, referenceOptions()), without(shippedWithoutHead(), referenceOptions());
  const EngineOutput a = with.infer(f.left, f.right, f.sparse, f.camera);
  const EngineOutput b = without.infer(f.left, f.right, f.sparse, f.camera);
  EXPECT_TRUE(sameBits(a.depth, b.depth));
  EXPECT_TRUE(sameBits(a.disparity, b.disparity));
  EXPECT_TRUE(sameBits(a.depth_network, b.depth_network));
  EXPECT_FALSE(sameBits(a.confidence, b.confidence)) << "the head's probability, not the depth spread";
}

TEST(ValidityHead, WithoutAHeadTheModelPublishesTheDepthSpreadAsBefore) {
  LiStereoNet model = shippedWithoutHead();
  EXPECT_EQ(model->config().validity_channels, 0);
  EXPECT_FALSE(model->validity_head);
  EXPECT_EQ(model->parameterCount(), 910884);  // docs/network.md: the 17 Dec network
  const Frame f = planeFrame();
  Engine engine(model, referenceOptions());
  const EngineOutput out = engine.infer(f.left, f.right, f.sparse, f.camera);
  // The same inputs through the network by hand: today's depth and today's confidence, bit for bit.
  torch::Tensor left, right, sparse;
  cv::Mat scratch;
  imageToTensor(f.left, scratch, left);
  imageToTensor(f.right, scratch, right);
  sparseDepthToTensor(f.sparse, model->config().d_max, sparse);
  torch::NoGradGuard no_grad;
  const torch::Tensor fb = torch::full({1}, f.camera.focalBaseline());
  const NetOutput net = engine.model()->forward(left, right, sparse, fb);
  EXPECT_FALSE(net.validity.defined());
  cv::Mat depth, confidence;
  tensorToMat(net.depth, depth);
  tensorToMat(engine.model()->toInputSize(depthSpreadConfidence(net.probabilities, engine.model()->bins(), fb,
                                                                model->config().d_max),
                                          f.left.rows, f.left.cols),
              confidence);
  EXPECT_TRUE(sameBits(out.depth, depth));
  EXPECT_TRUE(sameBits(out.confidence, confidence));
}

TEST(ValidityHead, GraftedOntoTheShippedNetworkItKeepsEveryDepthBitAndStartsAtOneHalf) {
  LiStereoNet shipped = shippedWithoutHead();
  ModelConfig c = shipped->config();
  c.validity_channels = 8;
  LiStereoNet grafted(c);
  const WeightTransfer report = copyMatchingWeights(shipped, grafted);
  EXPECT_TRUE(report.dropped.empty());
  ASSERT_FALSE(report.kept.empty());
  for (const auto& k : report.kept) EXPECT_NE(k.find("validity_head"), std::string::npos) << k;
  const Frame f = planeFrame();
  Engine a(shipped, referenceOptions()), b(grafted, referenceOptions());
  const EngineOutput without = a.infer(f.left, f.right, f.sparse, f.camera);
  const EngineOutput with = b.infer(f.left, f.right, f.sparse, f.camera);
  EXPECT_TRUE(sameBits(without.depth, with.depth));
  EXPECT_TRUE(sameBits(without.disparity, with.disparity));
  ASSERT_FALSE(without.depth_network.empty());
  EXPECT_TRUE(sameBits(without.depth_network, with.depth_network));
  // The confidence is now the head's probability: 1/2 until it is fitted.
  double lo = 0, hi = 0;
  cv::minMaxLoc(with.confidence, &lo, &hi);
  EXPECT_FLOAT_EQ(static_cast<float>(lo), 0.5f);
  EXPECT_FLOAT_EQ(static_cast<float>(hi), 0.5f);
  // And the config round trip keeps the head; a config without the key has none.
  EXPECT_EQ(ModelConfig::fromYaml(c.toYaml()).differences(c), "");
  EXPECT_EQ(ModelConfig::fromYaml("name: x").validity_channels, 0);
}

TEST(ValidityHead, ItsProbabilityFollowsItsLogitAtTheInputSizeInEveryPrecision) {
  torch::manual_seed(3);
  ModelConfig c = test::tinyConfig();
  c.validity_channels = 4;
  LiStereoNet net(c);
  {
    torch::NoGradGuard no_grad;
    net->validity_head->logit->conv->weight.normal_(0.0, 0.1);
  }
  net->eval();
  torch::NoGradGuard no_grad;
  const auto p = test::syntheticPair(44, 70, 6);  // not multiples of 8: padded and cropped
  const NetOutput o = net->forward(p.left, p.right, p.sparse, p.focal_baseline);
  ASSERT_TRUE(o.validity.defined());
  EXPECT_EQ(o.validity.sizes(), o.depth.sizes());
  EXPECT_TRUE(torch::allclose(o.validity, torch::sigmoid(o.validity_logit)));
  EXPECT_GT((o.validity - 0.5).abs().max().item<float>(), 1e-4) << "the head's output varies with its inputs";
  const Frame f = planeFrame(44, 70);
  EngineOptions bf16 = referenceOptions();
  bf16.precision = "bfloat16";
  bf16.channels_last = true;
  Engine engine(net, bf16);
  const EngineOutput out = engine.infer(f.left, f.right, f.sparse, f.camera);
  double lo = 0, hi = 0;
  cv::minMaxLoc(out.confidence, &lo, &hi);
  EXPECT_GT(lo, 0.0);
  EXPECT_LT(hi, 1.0);
}

TEST(ValidityLabel, RightIsWithinMaxOfOneMetreAndFivePercentAndSkyIsWrong) {
  // Pixels: right (0.5 m off at 10 m), wrong (2 m off at 10 m), sky, right at 40 m (1.9 m < 2 m), wrong at
  // 40 m (2.1 m), and one with no target and no sky (no label).
  const torch::Tensor depth = row({10.5f, 12.f, 20.f, 41.9f, 37.9f, 50.f});
  const torch::Tensor target = row({10.f, 10.f, 0.f, 40.f, 40.f, 0.f});
  const torch::Tensor sky = row({0, 0, 1, 0, 0, 0});
  const ValidityTarget t = validityTarget(depth, target, sky, 3.0);
  EXPECT_TRUE(torch::equal(t.label, row({1, 0, 0, 1, 0, 0})));
  EXPECT_TRUE(torch::equal(t.weight, row({1, 1, 3, 1, 1, 0})));
  // Without a mask the sky pixel has no label.
  EXPECT_TRUE(torch::equal(validityTarget(depth, target, {}).weight, row({1, 1, 0, 1, 1, 0})));
}

TEST(ValidityLoss, IsTheWeightedMeanCrossEntropyAndPushesTheSkyDown) {
  const ValidityTarget t{row({1, 0, 0, 0}), row({1, 1, 3, 0})};
  torch::Tensor logit = row({2.f, -1.f, 0.5f, 7.f}).requires_grad_(true);
  const torch::Tensor loss = validityLoss(logit, t);
  const double expected = (std::log1p(std::exp(-2.0)) + std::log1p(std::exp(-1.0)) + 3 * std::log1p(std::exp(0.5))) / 5;
  EXPECT_NEAR(loss.item<double>(), expected, 1e-6);
  loss.backward();
  const torch::Tensor g = logit.grad().flatten();
  EXPECT_LT(g[0].item<float>(), 0.f);  // a right pixel: its probability goes up
  EXPECT_GT(g[1].item<float>(), 0.f);  // a wrong one: down
  EXPECT_GT(g[2].item<float>(), g[1].item<float>());  // the sky, weighted 3: down, harder
  EXPECT_EQ(g[3].item<float>(), 0.f);  // no label
  // No label anywhere: 0, with a gradient path.
  torch::Tensor z = row({1.f}).requires_grad_(true);
  const torch::Tensor none = validityLoss(z, {row({0}), row({0})});
  EXPECT_EQ(none.item<float>(), 0.f);
  none.backward();
  EXPECT_TRUE(z.grad().defined());
}

TEST(ReturnDistance, IsInFullResolutionPixelsOnTheCellGrid) {
  torch::Tensor inv = torch::zeros({2, 1, 16, 32});
  inv[0][0][1][1] = 50;  // a return in cell (0, 0) of a 4-px grid
  const torch::Tensor d = returnDistance(inv, 4, 64);
  ASSERT_EQ(d.sizes(), (std::vector<int64_t>{2, 1, 4, 8}));
  EXPECT_FLOAT_EQ(d[0][0][0][0].item<float>(), 0.f);
  EXPECT_NEAR(d[0][0][0][3].item<float>(), 12.f, 0.1f);  // three cells to the right
  EXPECT_FLOAT_EQ(d[1][0][2][2].item<float>(), 64.f);    // a sample without returns: the cap
}
