#include <algorithm>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include <cmath>

#include "listereo/net/losses.h"
#include "net_test_utils.h"

using namespace listereo::net;

namespace {

// SSIM of one channel written out from its definition, pixel by pixel (no tensor ops): 3x3 window
// with edges replicated, population (co)variances, L = 1.
double directSsim(const std::vector<double>& x, const std::vector<double>& y, int h, int w, int r, int c) {
  double mx = 0, my = 0, xx = 0, yy = 0, xy = 0;
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const int rr = std::clamp(r + dr, 0, h - 1), cc = std::clamp(c + dc, 0, w - 1);
      const double a = x[rr * w + cc], b = y[rr * w + cc];
      mx += a / 9, my += b / 9, xx += a * a / 9, yy += b * b / 9, xy += a * b / 9;
    }
  const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
  const double sxx = xx - mx * mx, syy = yy - my * my, sxy = xy - mx * my;
  return (2 * mx * my + c1) * (2 * sxy + c2) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
}

std::vector<double> channel(const torch::Tensor& image, int k) {
  const torch::Tensor t = image[0][k].to(torch::kFloat64).contiguous();
  return {t.data_ptr<double>(), t.data_ptr<double>() + t.numel()};
}

}  // namespace

TEST(Ssim, IdenticalImagesGiveOne) {
  torch::manual_seed(0);
  const torch::Tensor x = (test::texture(20, 30) + 1) / 2;
  EXPECT_TRUE(torch::allclose(ssim(x, x), torch::ones_like(x), 1e-5, 1e-5));
  const torch::Tensor noisy = (x + 0.15 * torch::randn_like(x)).clamp(0, 1);
  EXPECT_LT(ssim(x, noisy).mean().item<float>(), 0.9f);
}

TEST(Ssim, MatchesTheDirectFormulaOnAOnePixelShift) {
  torch::manual_seed(3);
  const int h = 12, w = 17;
  const torch::Tensor wide = (test::texture(h, w + 1) + 1) / 2;
  const torch::Tensor x = wide.narrow(3, 1, w).contiguous(), y = wide.narrow(3, 0, w).contiguous();
  const torch::Tensor s = ssim(x.to(torch::kFloat64), y.to(torch::kFloat64));  // float32 rounds its variances
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> xs = channel(x, k), ys = channel(y, k);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        ASSERT_NEAR(s[0][k][r][c].item<double>(), directSsim(xs, ys, h, w, r, c), 1e-9) << k << " " << r << " " << c;
  }
}

// The photometric loss feeds SSIM [0, 1] intensities: a +0.02 exposure offset at mid-grey is
// nearly free (it cost (1 - SSIM)/2 = 0.40 when SSIM saw the [-1, 1] inputs).
TEST(PhotometricLoss, SmallExposureOffsetAtMidGreyIsNearlyFree) {
  torch::manual_seed(0);
  const torch::Tensor left = 0.05 * test::texture(24, 40);  // mid-grey (0 in [-1, 1]) with faint texture
  const torch::Tensor right = left + 2 * 0.02;               // +0.02 in [0, 1] intensity
  const torch::Tensor zero = torch::zeros({1, 1, 24, 40});
  const double dissimilarity = photometricLoss(left, right, zero, {1.0, 0.0}).item<double>();
  EXPECT_LT(dissimilarity, 0.01);
  EXPECT_NEAR(photometricLoss(left, right, zero, {0.0, 1.0}).item<double>(), 0.02, 1e-5);  // L1 on [0, 1] too
}

// The SSIM term of the loss on a textured pair one pixel apart equals the direct formula on
// (I + 1) / 2, averaged over the pixels the loss keeps (x - 1 and its window inside: columns >= 2).
TEST(PhotometricLoss, SsimTermOfAOnePixelShiftMatchesTheDirectFormula) {
  torch::manual_seed(1);
  const int h = 10, w = 16;
  const torch::Tensor image = test::texture(h, w);
  const torch::Tensor one = torch::ones({1, 1, h, w});
  const double loss = photometricLoss(image, image, one, {1.0, 0.0}).item<double>();
  // I_L' (x) = image(x - 1): the warped image is the left one shifted right by a pixel.
  const torch::Tensor x01 = (image + 1) / 2;
  const torch::Tensor y01 = torch::cat({x01.narrow(3, 0, 1), x01.narrow(3, 0, w - 1)}, 3);
  double sum = 0;
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> xs = channel(x01, k), ys = channel(y01, k);
    for (int r = 0; r < h; ++r)
      for (int c = 2; c < w; ++c, ++n) sum += std::clamp((1 - directSsim(xs, ys, h, w, r, c)) / 2, 0.0, 1.0);
  }
  EXPECT_GT(sum / n, 0.01) << "a one-pixel shift of a texture must cost something";
  EXPECT_NEAR(loss, sum / n, 1e-4);  // float32 variances in the loss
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

TEST(SparseDepthLoss, RootMeanSquareOnValidPixelsOnly) {
  const torch::Tensor pred = torch::tensor({10.f, 20.f, 30.f, 40.f}).view({1, 1, 2, 2});
  const torch::Tensor target = torch::tensor({12.f, 0.f, 25.f, 0.f}).view({1, 1, 2, 2});
  EXPECT_NEAR(sparseDepthLoss(pred, target, DepthNorm::Rmse).item<float>(), std::sqrt((4.f + 25.f) / 2), 1e-5);
  // A perfect prediction, and none at all: finite gradients.
  torch::Tensor p = target.clone().requires_grad_(true);
  sparseDepthLoss(p, target, DepthNorm::Rmse).backward();
  EXPECT_TRUE(torch::isfinite(p.grad()).all().item<bool>());
  torch::Tensor q = pred.clone().requires_grad_(true);
  sparseDepthLoss(q, torch::zeros({1, 1, 2, 2}), DepthNorm::Rmse).backward();
  EXPECT_EQ(q.grad().abs().sum().item<float>(), 0.f);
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
