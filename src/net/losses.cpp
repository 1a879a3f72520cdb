#include "listereo/net/losses.h"

#include <algorithm>
#include <stdexcept>

namespace listereo::net {
namespace F = torch::nn::functional;

namespace {

void requireMap(const torch::Tensor& t, const char* what) {
  if (!t.defined() || t.dim() != 4) throw std::invalid_argument(std::string("loss: ") + what + " must be [B,C,H,W]");
}

torch::Tensor mean3x3(const torch::Tensor& x) {
  const torch::Tensor padded = F::pad(x, F::PadFuncOptions({1, 1, 1, 1}).mode(torch::kReplicate));
  return F::avg_pool2d(padded, F::AvgPool2dFuncOptions(3).stride(1));
}

// Second differences along width (dim 3) or height (dim 2): f(i+1) - 2 f(i) + f(i-1).
torch::Tensor secondDifference(const torch::Tensor& x, int64_t dim) {
  const int64_t n = x.size(dim);
  return x.narrow(dim, 2, n - 2) - 2 * x.narrow(dim, 1, n - 2) + x.narrow(dim, 0, n - 2);
}

}  // namespace

torch::Tensor sparseDepthLoss(const torch::Tensor& pred, const torch::Tensor& target, DepthNorm norm) {
  requireMap(pred, "predicted depth");
  requireMap(target, "target depth");
  if (pred.sizes() != target.sizes()) throw std::invalid_argument("sparseDepthLoss: pred and target differ in shape");
  const torch::Tensor valid = (target > 0).to(pred.dtype());
  const torch::Tensor count = valid.sum();
  // sum/max(count,1) is 0 (with a gradient path) when no pixel is valid.
  if (norm == DepthNorm::L1) return ((pred - target).abs() * valid).sum() / count.clamp_min(1.0);
  // The floor keeps sqrt's gradient finite at a perfect prediction (1e-6 m^2: 1 mm).
  return (((pred - target).square() * valid).sum() / count.clamp_min(1.0)).clamp_min(1e-6).sqrt();
}

torch::Tensor ssim(const torch::Tensor& x, const torch::Tensor& y, double L) {
  const double c1 = (0.01 * L) * (0.01 * L), c2 = (0.03 * L) * (0.03 * L);
  const torch::Tensor mx = mean3x3(x), my = mean3x3(y);
  const torch::Tensor sxx = mean3x3(x * x) - mx * mx;
  const torch::Tensor syy = mean3x3(y * y) - my * my;
  const torch::Tensor sxy = mean3x3(x * y) - mx * my;
  return ((2 * mx * my + c1) * (2 * sxy + c2)) / ((mx * mx + my * my + c1) * (sxx + syy + c2));
}

torch::Tensor warpRightToLeft(const torch::Tensor& right, const torch::Tensor& disparity, torch::Tensor* valid) {
  requireMap(right, "right image");
  requireMap(disparity, "disparity");
  const int64_t B = right.size(0), H = right.size(2), W = right.size(3);
  if (disparity.size(0) != B || disparity.size(1) != 1 || disparity.size(2) != H || disparity.size(3) != W)
    throw std::invalid_argument("warpRightToLeft: disparity must be [B,1,H,W] of the image's B, H, W");
  const auto opts = disparity.options();
  const torch::Tensor xs = torch::arange(W, opts).view({1, 1, 1, W});
  const torch::Tensor ys = torch::arange(H, opts).view({1, H, 1});
  const torch::Tensor x_src = xs - disparity;  // [B,1,H,W]: the right image column of each left pixel
  const double sx = 2.0 / std::max<int64_t>(W - 1, 1), sy = 2.0 / std::max<int64_t>(H - 1, 1);
  const torch::Tensor grid = torch::stack({(x_src * sx - 1).squeeze(1), (ys * sy - 1).expand({B, H, W})}, 3);
  if (valid) *valid = ((x_src >= 0) & (x_src <= W - 1)).to(right.dtype()).detach();
  return F::grid_sample(right, grid,
                        F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kBorder).align_corners(true));
}

torch::Tensor photometricLoss(const torch::Tensor& left, const torch::Tensor& right, const torch::Tensor& disparity,
                              const PhotometricWeights& w) {
  requireMap(left, "left image");
  if (left.sizes() != right.sizes()) throw std::invalid_argument("photometricLoss: left and right differ in shape");
  torch::Tensor valid;
  // Both terms on [0, 1] intensities (L = 1), as the paper's loss: SSIM's luminance term is not
  // shift-invariant, and on [-1, 1] images mid-grey sits at 0, where a small exposure difference
  // between the cameras gives a large dissimilarity (and mu_x mu_y < 0 flips its sign).
  const torch::Tensor left01 = (left + 1) / 2;
  const torch::Tensor warped01 = (warpRightToLeft(right, disparity, &valid) + 1) / 2;
  const torch::Tensor dissimilarity = ((1 - ssim(left01, warped01)) / 2).clamp(0.0, 1.0);
  const torch::Tensor error =
      (w.ssim * dissimilarity + w.l1 * (left01 - warped01).abs()).mean(1, /*keepdim=*/true);
  // Erode by the SSIM window: a pixel counts only if all its 3x3 neighbours sampled inside.
  const torch::Tensor inside = 1 - F::max_pool2d(1 - valid, F::MaxPool2dFuncOptions(3).stride(1).padding(1));
  return (error * inside).sum() / inside.sum().clamp_min(1.0);
}

torch::Tensor edgeAwareSmoothness(const torch::Tensor& map, const torch::Tensor& image) {
  requireMap(map, "smoothness map");
  requireMap(image, "smoothness image");
  torch::Tensor loss = torch::scalar_tensor(0.0, map.options());
  for (int64_t dim : {3, 2}) {
    if (map.size(dim) < 3) continue;
    const torch::Tensor weight = torch::exp(-secondDifference(image, dim).abs().mean(1, /*keepdim=*/true));
    loss = loss + (secondDifference(map, dim).abs() * weight).mean();
  }
  return loss;
}

torch::Tensor smoothnessLoss(const torch::Tensor& disparity, const torch::Tensor& depth, const torch::Tensor& image) {
  return edgeAwareSmoothness(disparity, image) + edgeAwareSmoothness(depth, image);
}

LossTerms totalLoss(const torch::Tensor& disparity, const torch::Tensor& depth, const torch::Tensor& left,
                    const torch::Tensor& right, const torch::Tensor& depth_target, const LossWeights& w) {
  LossTerms t;
  auto term = [](double weight, const auto& compute) {
    if (weight != 0.0) return compute();
    torch::NoGradGuard no_grad;  // logged only: no backward pass for a switched-off term
    return compute();
  };
  t.depth = term(w.alpha, [&] { return sparseDepthLoss(depth, depth_target, w.depth_norm); });
  t.photometric = term(w.beta, [&] { return photometricLoss(left, right, disparity, w.photometric); });
  t.smooth = term(w.gamma, [&] { return smoothnessLoss(disparity, depth, left); });
  t.total = torch::scalar_tensor(0.0, disparity.options());
  if (w.alpha != 0.0) t.total = t.total + w.alpha * t.depth;
  if (w.beta != 0.0) t.total = t.total + w.beta * t.photometric;
  if (w.gamma != 0.0) t.total = t.total + w.gamma * t.smooth;
  return t;
}

}  // namespace listereo::net
