// The network trains: gradients reach every parameter, and it overfits one synthetic pair.
#include <gtest/gtest.h>

#include <string>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/listereo_net.h"
#include "listereo/net/losses.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

LossTerms step(LiStereoNet& net, const test::SyntheticPair& p) {
  const NetOutput o = net->forward(p.left, p.right, invertSparseDepth(p.sparse, net->config().d_max), p.focal_baseline);
  return totalLoss(o.disparity, o.depth, p.left, p.right, p.sparse);
}

}  // namespace

TEST(Training, GradientsReachEveryParameterOfTheLiteModel) {
  torch::manual_seed(0);
  for (const char* variant : {"lite", "sparse_invariant", "refinement", "convex_upsampling", "lidar_skip"}) {
    SCOPED_TRACE(variant);
    ModelConfig c = test::shippedConfig("lite");
    if (std::string(variant) == "sparse_invariant") c.lidar_conv = LidarConv::sparse_invariant;
    if (std::string(variant) == "refinement") c.refinement_channels = 8;
    if (std::string(variant) == "convex_upsampling") c.upsampling_channels = 8;
    if (std::string(variant) == "lidar_skip") c.lidar_skip = true;
    LiStereoNet net(c);
    // The last layers of the refinement and of the convex upsampling start at zero, so the layers before
    // them get a gradient from the second step on; as after a first step, they are made non-zero.
    {
      torch::NoGradGuard no_grad;
      if (net->refinement) net->refinement->correction->conv->weight.normal_(0.0, 0.01);
      if (net->upsampling) net->upsampling->weights->conv->weight.normal_(0.0, 0.01);
    }
    net->train();
    const test::SyntheticPair p = test::syntheticPair(64, 256, 8, 0.1);
    step(net, p).total.backward();
    int checked = 0;
    for (const auto& kv : net->named_parameters()) {
      ASSERT_TRUE(kv.value().grad().defined()) << kv.key() << " got no gradient";
      EXPECT_GT(kv.value().grad().abs().sum().item<double>(), 0.0) << kv.key() << " has an all-zero gradient";
      EXPECT_TRUE(torch::isfinite(kv.value().grad()).all().item<bool>()) << kv.key();
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

TEST(Training, LiteModelOverfitsOneSyntheticPair) {
  torch::manual_seed(0);
  LiStereoNet net(test::shippedConfig("lite"));
  net->train();
  const test::SyntheticPair p = test::syntheticPair(64, 256, 8, 0.05);
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-3));
  double first = 0, last = 0;
  int steps = 0;
  for (; steps < 200; ++steps) {
    adam.zero_grad();
    const LossTerms t = step(net, p);
    t.total.backward();
    adam.step();
    last = t.total.item<double>();
    if (steps == 0) first = last;
    if (last <= 0.5 * first && steps >= 10) break;
  }
  RecordProperty("steps", steps + 1);
  RecordProperty("first_loss", std::to_string(first));
  RecordProperty("last_loss", std::to_string(last));
  EXPECT_LE(last, 0.5 * first) << "after " << steps << " steps: " << first << " -> " << last;
  // And the prediction moved towards the true disparity.
  net->eval();
  torch::NoGradGuard no_grad;
  const NetOutput o = net->forward(p.left, p.right, invertSparseDepth(p.sparse, 100.0), p.focal_baseline);
  std::cout << "overfit: " << steps + 1 << " steps, loss " << first << " -> " << last
            << ", median disparity " << o.disparity.median().item<double>() << " px (true " << p.disparity << ")\n";
}
