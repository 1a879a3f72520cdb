// The network trains: gradients reach every parameter, and it overfits one synthetic pair.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/listereo_net.h"
#include "listereo/net/losses.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

struct Step {
  NetOutput out;
  LossTerms loss;
};

Step step(LiStereoNet& net, const test::SyntheticPair& p) {
  NetOutput o = net->forward(p.left, p.right, invertSparseDepth(p.sparse, net->config().d_max), p.focal_baseline);
  LossTerms t = totalLoss(o.disparity, o.depth, p.left, p.right, p.sparse);
  return {std::move(o), std::move(t)};
}

// Median |d - d_true| [px] over the pixels whose match lies inside the right image (x >= d).
double medianDisparityError(const torch::Tensor& disparity, const test::SyntheticPair& p) {
  const auto d = static_cast<int64_t>(p.disparity);
  return (disparity.detach().narrow(3, d, disparity.size(3) - d) - p.disparity).abs().median().item<double>();
}

void expectEveryParameterHasAGradient(LiStereoNet& net) {
  int checked = 0;
  for (const auto& kv : net->named_parameters()) {
    ASSERT_TRUE(kv.value().grad().defined()) << kv.key() << " got no gradient";
    EXPECT_GT(kv.value().grad().abs().sum().item<double>(), 0.0) << kv.key() << " has an all-zero gradient";
    EXPECT_TRUE(torch::isfinite(kv.value().grad()).all().item<bool>()) << kv.key();
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

// Adam on one pair until the disparity (not only the loss: a global depth shift can halve that)
// is within `tolerance` px of the truth, at most `max_steps`; returns the last median error.
double overfit(LiStereoNet& net, const test::SyntheticPair& p, int max_steps, double tolerance, const char* what) {
  net->train();
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  double first_loss = 0, last_loss = 0, first_error = 0, error = 0;
  int steps = 0;
  for (; steps < max_steps; ++steps) {
    adam.zero_grad();
    const Step s = step(net, p);
    s.loss.total.backward();
    adam.step();
    last_loss = s.loss.total.item<double>();
    error = medianDisparityError(s.out.disparity, p);
    if (steps == 0) first_loss = last_loss, first_error = error;
    if (error < tolerance) break;
  }
  std::cout << what << " overfit: " << steps + 1 << " steps, loss " << first_loss << " -> " << last_loss
            << ", median |d - d_true| " << first_error << " -> " << error << " px (true " << p.disparity << ")\n";
  ::testing::Test::RecordProperty(std::string(what) + "_steps", steps + 1);
  EXPECT_LT(last_loss, first_loss);
  return error;
}

}  // namespace

TEST(Training, GradientsReachEveryParameterOfTheLiteModel) {
  torch::manual_seed(0);
  for (const char* variant :
       {"lite", "no_fill_fusion", "sparse_invariant", "refinement", "convex_upsampling", "lidar_skip", "limono"}) {
    SCOPED_TRACE(variant);
    ModelConfig c = test::shippedConfig("lite");
    if (std::string(variant) == "sparse_invariant") c.lidar_conv = LidarConv::sparse_invariant;
    if (std::string(variant) == "refinement") c.refinement_channels = 8;
    if (std::string(variant) == "convex_upsampling") c.upsampling_channels = 8;
    if (std::string(variant) == "lidar_skip") c.lidar_skip = true;
    if (std::string(variant) == "limono") c.stereo = false;
    if (std::string(variant) == "no_fill_fusion") c.fill_fusion_channels = 0;
    LiStereoNet net(c);
    // The last layers of the refinement, the convex upsampling and the fill fusion start at zero, so the layers before
    // them get a gradient from the second step on; as after a first step, they are made non-zero.
    {
      torch::NoGradGuard no_grad;
      if (net->refinement) net->refinement->correction->conv->weight.normal_(0.0, 0.01);
      if (net->upsampling) net->upsampling->weights->conv->weight.normal_(0.0, 0.01);
      if (net->fill_fusion) net->fill_fusion->logits->conv->weight.normal_(0.0, 0.01);
    }
    net->train();
    const test::SyntheticPair p = test::syntheticPair(64, 256, 8, 0.1);
    step(net, p).loss.total.backward();
    expectEveryParameterHasAGradient(net);
  }
}

// The paper's configuration (ResNet-50 branches, 193 bins at full resolution) on a small pair.
TEST(Training, GradientsReachEveryParameterOfThePaperModel) {
  torch::manual_seed(0);
  LiStereoNet net(test::shippedConfig("paper"));
  net->train();
  const test::SyntheticPair p = test::syntheticPair(32, 128, 8, 0.1);
  const Step s = step(net, p);
  EXPECT_EQ(s.out.disparity.sizes(), (std::vector<int64_t>{1, 1, 32, 128}));
  s.loss.total.backward();
  expectEveryParameterHasAGradient(net);
}

TEST(Training, LiteModelOverfitsOneSyntheticPair) {
  torch::manual_seed(0);
  LiStereoNet net(test::shippedConfig("lite"));
  const test::SyntheticPair p = test::syntheticPair(32, 128, 8, 0.05);
  const double error = overfit(net, p, 300, 1.0, "lite");
  EXPECT_LT(error, 1.5) << "median disparity error on the pair it was trained on [px]";
  // The same in inference mode (BatchNorm's running statistics).
  net->eval();
  torch::NoGradGuard no_grad;
  const double eval_error = medianDisparityError(step(net, p).out.disparity, p);
  std::cout << "lite eval-mode median |d - d_true| " << eval_error << " px\n";
  EXPECT_LT(eval_error, 2.0);
}

TEST(Training, LiMonoOverfitsOneSyntheticPair) {
  torch::manual_seed(0);
  ModelConfig c = test::shippedConfig("lite");
  c.stereo = false;
  LiStereoNet net(c);
  const test::SyntheticPair p = test::syntheticPair(32, 128, 8, 0.05);
  EXPECT_LT(overfit(net, p, 300, 1.0, "LiMono"), 1.5) << "median disparity error on the pair it was trained on [px]";
}
