#pragma once
/// @file The training losses of LiStereo: Loss = alpha*L_depth + beta*L_photometric + gamma*L_smooth.
///
/// All maps are [B, C, H, W] float tensors; images are the network inputs in [-1, 1].

#include <torch/torch.h>

namespace listereo::net {

/// How L_depth averages the error: the paper's mean absolute error, or its root mean square (the KITTI ranking's
/// RMSE; a choice stage trained on L1 picks one candidate per pixel, the median, where RMSE rewards blending).
enum class DepthNorm { L1, Rmse };

/// L_depth: mean |pred - target| (or the root mean square) over pixels with target > 0 [m]. The target is the
/// sparse input depth (self-supervised) or the ground truth (supervised). 0, still differentiable, when no
/// pixel is valid.
/// @param pred, target [B, 1, H, W] [m]
torch::Tensor sparseDepthLoss(const torch::Tensor& pred, const torch::Tensor& target, DepthNorm norm = DepthNorm::L1);

/// SSIM on 3x3 windows (mean filters, edges replicated), per pixel and channel.
/// @param x, y images in [0, L]: SSIM is not shift-invariant, so pass intensities, not [-1, 1] inputs
/// @param dynamic_range L of the images; C1 = (0.01 L)^2, C2 = (0.03 L)^2
/// @return [B, C, H, W], 1 where x and y agree
torch::Tensor ssim(const torch::Tensor& x, const torch::Tensor& y, double dynamic_range = 1.0);

/// I_L' = F(I_R, D_L): samples the right image at x - d for each left pixel (bilinear grid_sample).
/// @param right [B, C, H, W];  @param disparity [B, 1, H, W] [px]
/// @param valid out (optional): [B, 1, H, W], 1 where x - d lies inside the right image
torch::Tensor warpRightToLeft(const torch::Tensor& right, const torch::Tensor& disparity, torch::Tensor* valid = nullptr);

/// Weights of the photometric error (the paper's values).
struct PhotometricWeights {
  double ssim = 0.85;  ///< lambda1, on (1 - SSIM) / 2
  double l1 = 0.2;     ///< lambda2, on |I_L - I_L'|
};

/// L_photometric: mean over valid pixels (x - d inside the right image for the pixel and its 3x3
/// SSIM window) and channels of
/// lambda1 * (1 - SSIM(I_L, I_L')) / 2 + lambda2 * |I_L - I_L'|, with I_L' = warpRightToLeft,
/// both terms on the [0, 1] intensities (I + 1) / 2 of the inputs, with L = 1.
/// @param left, right [B, 3, H, W] in [-1, 1];  @param disparity [B, 1, H, W] [px]
torch::Tensor photometricLoss(const torch::Tensor& left, const torch::Tensor& right, const torch::Tensor& disparity,
                              const PhotometricWeights& weights = {});

/// Edge-aware second-order smoothness of one map: mean(|d2x D| e^-|d2x I| + |d2y D| e^-|d2y I|),
/// the image term averaged over channels.
/// @param map [B, 1, H, W];  @param image [B, C, H, W]
torch::Tensor edgeAwareSmoothness(const torch::Tensor& map, const torch::Tensor& image);

/// L_smooth: edgeAwareSmoothness of the disparity [px] plus that of the depth [m].
torch::Tensor smoothnessLoss(const torch::Tensor& disparity, const torch::Tensor& depth, const torch::Tensor& image);

/// alpha, beta, gamma. Defaults: self-supervised (the paper); supervised() sets gamma = 0.001.
struct LossWeights {
  double alpha = 1.0;   ///< L_depth
  double beta = 0.5;    ///< L_photometric
  double gamma = 0.01;  ///< L_smooth
  PhotometricWeights photometric;
  DepthNorm depth_norm = DepthNorm::L1;  ///< L_depth's average (the paper: L1)
  static LossWeights supervised() { return {1.0, 0.5, 0.001, {}}; }
};

/// Each term and the weighted total (all scalars; log them with .item<double>()).
struct LossTerms {
  torch::Tensor total, depth, photometric, smooth;
};

/// The weighted total. A term whose weight is 0 is still computed and returned for logging, but
/// under NoGradGuard, so it costs no backward pass.
/// @param disparity, depth [B, 1, H, W] the network's outputs (NetOutput::disparity, ::depth)
/// @param left, right the input images in [-1, 1];  @param depth_target sparse depth or ground truth [m]
LossTerms totalLoss(const torch::Tensor& disparity, const torch::Tensor& depth, const torch::Tensor& left,
                    const torch::Tensor& right, const torch::Tensor& depth_target, const LossWeights& weights = {});

}  // namespace listereo::net
