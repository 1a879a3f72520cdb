#include <iostream>

#include <gtest/gtest.h>

#include "listereo/net/losses.h"
#include "net_test_utils.h"

using namespace listereo::net;

TEST(Ssim, IdenticalImagesGiveOne) {
  torch::manual_seed(0);
  const torch::Tensor x = test::texture(20, 30);
  EXPECT_TRUE(torch::allclose(ssim(x, x), torch::ones_like(x), 1e-5, 1e-5));
  const torch::Tensor noisy = (x + 0.3 * torch::randn_like(x)).clamp(-1, 1);
  EXPECT_LT(ssim(x, noisy).mean().item<float>(), 0.9f);
}

TEST(PhotometricLoss, NearZeroAtTheTrueDisparityAndLargerTwoPixelsOff) {
  torch::manual_seed(0);
  const int true_d = 6;
  const test::SyntheticPair p = test::syntheticPair(48, 96, true_d);
  auto loss = [&](double d) { return photometricLoss(p.left, p.right, torch::full({1, 1, 48, 96}, d)).item<double>(); };
  const double at = loss(true_d), below = loss(true_d - 2), above = loss(true_d + 2);
  std::cout << "photometric loss at d-2, d, d+2: " << below << ", " << at << ", " << above << "\n";
  EXPECT_LT(at, 1e-4);
  EXPECT_GT(below, 50 * std::max(at, 1e-5));
  EXPECT_GT(above, 50 * std::max(at, 1e-5));
  EXPECT_GT(below, 0.01);
  EXPECT_GT(above, 0.01);
}

TEST(PhotometricLoss, SamplesFromOutsideTheRightImageAreMasked) {
  torch::manual_seed(0);
  const test::SyntheticPair p = test::syntheticPair(16, 40, 4);
  torch::Tensor valid;
  warpRightToLeft(p.right, torch::full({1, 1, 16, 40}, 10.0), &valid);
  // x - 10 < 0 for the first 10 columns.
  EXPECT_EQ(valid.narrow(3, 0, 10).sum().item<float>(), 0.f);
  EXPECT_EQ(valid.narrow(3, 10, 30).sum().item<float>(), 16.f * 30);
  // Garbage in the masked columns of the left image does not change the loss.
  torch::Tensor left2 = p.left.clone();
  left2.narrow(3, 0, 3).fill_(1.0);  // columns 0..2 sample x - 4 < 0
  const torch::Tensor d = torch::full({1, 1, 16, 40}, 4.0);
  // SSIM windows reach one column further; compare the masked L1 term alone.
  const PhotometricWeights l1_only{0.0, 1.0};
  EXPECT_NEAR(photometricLoss(p.left, p.right, d, l1_only).item<double>(),
              photometricLoss(left2, p.right, d, l1_only).item<double>(), 1e-6);
}

TEST(PhotometricLoss, GradientPointsTowardsTheTrueDisparity) {
  torch::manual_seed(0);
  const test::SyntheticPair p = test::syntheticPair(48, 96, 6);
  torch::Tensor d = torch::full({1, 1, 48, 96}, 5.0).requires_grad_(true);
  photometricLoss(p.left, p.right, d).backward();
  EXPECT_LT(d.grad().sum().item<double>(), 0.0) << "increasing d from 5 towards 6 must lower the loss";
}

TEST(SparseDepthLoss, MeanAbsoluteErrorOnValidPixelsOnly) {
  const torch::Tensor pred = torch::tensor({10.f, 20.f, 30.f, 40.f}).view({1, 1, 2, 2});
  const torch::Tensor target = torch::tensor({12.f, 0.f, 25.f, 0.f}).view({1, 1, 2, 2});
  EXPECT_FLOAT_EQ(sparseDepthLoss(pred, target).item<float>(), (2.f + 5.f) / 2);
  const torch::Tensor none = torch::zeros({1, 1, 2, 2});
  torch::Tensor p = pred.clone().requires_grad_(true);
  const torch::Tensor l = sparseDepthLoss(p, none);
  EXPECT_EQ(l.item<float>(), 0.f);
  l.backward();  // still differentiable
  EXPECT_EQ(p.grad().abs().sum().item<float>(), 0.f);
}

TEST(SmoothnessLoss, ZeroForPlanesAndEdgeAware) {
  const torch::Tensor image = torch::zeros({1, 3, 10, 12});
  const torch::Tensor xs = torch::arange(12, torch::kFloat32).view({1, 1, 1, 12}).expand({1, 1, 10, 12});
  const torch::Tensor plane = 3 * xs + 2;  // second derivative 0: a slanted plane costs nothing
  EXPECT_NEAR(edgeAwareSmoothness(plane, image).item<float>(), 0.f, 1e-5);
  const torch::Tensor step = (xs >= 6).to(torch::kFloat32) * 10;
  const double flat = edgeAwareSmoothness(step, image).item<double>();
  EXPECT_GT(flat, 0.1);
  // The same step where the image has an edge too costs less.
  const torch::Tensor edge_image = (xs >= 6).to(torch::kFloat32).expand({1, 3, 10, 12}) * 2 - 1;
  EXPECT_LT(edgeAwareSmoothness(step, edge_image).item<double>(), 0.5 * flat);
  // L_smooth sums the disparity and the depth terms.
  EXPECT_NEAR(smoothnessLoss(step, 2 * step, image).item<double>(), 3 * flat, 1e-5);
}

TEST(TotalLoss, WeightsTheTermsAndReturnsEach) {
  torch::manual_seed(0);
  const test::SyntheticPair p = test::syntheticPair(32, 64, 4, 0.1);
  const torch::Tensor disparity = (torch::rand({1, 1, 32, 64}) * 8 + 1).requires_grad_(true);
  const torch::Tensor depth = p.focal_baseline / disparity;
  const LossWeights w;
  EXPECT_DOUBLE_EQ(w.alpha, 1.0);
  EXPECT_DOUBLE_EQ(w.beta, 0.5);
  EXPECT_DOUBLE_EQ(w.gamma, 0.01);
  EXPECT_DOUBLE_EQ(LossWeights::supervised().gamma, 0.001);
  const LossTerms t = totalLoss(disparity, depth, p.left, p.right, p.sparse, w);
  EXPECT_NEAR(t.depth.item<double>(), sparseDepthLoss(depth, p.sparse).item<double>(), 1e-6);
  EXPECT_NEAR(t.photometric.item<double>(), photometricLoss(p.left, p.right, disparity).item<double>(), 1e-6);
  EXPECT_NEAR(t.smooth.item<double>(), smoothnessLoss(disparity, depth, p.left).item<double>(), 1e-6);
  EXPECT_NEAR(t.total.item<double>(),
              t.depth.item<double>() + 0.5 * t.photometric.item<double>() + 0.01 * t.smooth.item<double>(), 1e-5);
  // beta = 0 (the paper's ablation): photometric still reported, but outside the graph.
  LossWeights no_photo = w;
  no_photo.beta = 0;
  const LossTerms u = totalLoss(disparity, depth, p.left, p.right, p.sparse, no_photo);
  EXPECT_NEAR(u.photometric.item<double>(), t.photometric.item<double>(), 1e-6);
  EXPECT_FALSE(u.photometric.requires_grad());
  EXPECT_NEAR(u.total.item<double>(), t.depth.item<double>() + 0.01 * t.smooth.item<double>(), 1e-5);
}
