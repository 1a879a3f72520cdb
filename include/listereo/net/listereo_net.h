#pragma once
/// @file LiStereoNet: stereo images + sparse LiDAR depth -> disparity distribution, disparity [px],
/// depth [m] (Zhang et al., "LiStereo"). LiMono when config.stereo is false.

#include <torch/torch.h>

#include "listereo/net/convex_upsampling.h"
#include "listereo/net/correlation.h"
#include "listereo/net/decoder.h"
#include "listereo/net/feature_branch.h"
#include "listereo/net/fill_fusion.h"
#include "listereo/net/layers.h"
#include "listereo/net/model_config.h"
#include "listereo/net/pyramid_pooling.h"
#include "listereo/net/refinement.h"
#include "listereo/net/validity_head.h"

namespace listereo::net {

/// What one forward pass returns. The distribution lives at 1/output_stride of the input padded
/// to a multiple of 8 (Hp = ceil(H/8)*8); disparity and depth are cropped back to the input size.
struct NetOutput {
  torch::Tensor logits;            ///< [B, K, Hp/s, Wp/s] before the softmax, K = disparity_bins
  torch::Tensor probabilities;     ///< [B, K, Hp/s, Wp/s] softmax over K
  torch::Tensor disparity_lowres;  ///< [B, 1, Hp/s, Wp/s] soft argmax [px, full-resolution units]
  torch::Tensor disparity;         ///< [B, 1, H, W] [px]: the soft argmax (plus the refinement's correction, if any),
                                   ///< upsampled (bilinearly, or by the learned convex weights), then fused with
                                   ///< the LiDAR fills when the model has a fill fusion
  torch::Tensor depth;             ///< [B, 1, H, W] [m] = f*B / disparity, at most d_max
  /// With the fill fusion only (else undefined): the network's own upsampled disparity [B, 1, H, W] [px] and its
  /// depth [m], and the fusion's weights [B, 3, H, W] of the network, the nearest fill and IP-Basic.
  torch::Tensor disparity_network, depth_network, fill_weights;
  /// With the validity head only (else undefined): the logit [B, 1, H, W] of P(|depth error| < max(1 m, 5 %))
  /// for `depth`, and that probability (the published confidence).
  torch::Tensor validity_logit, validity;
};

/// The LiStereo network (see docs/network.md for the module list and shapes).
struct LiStereoNetImpl : torch::nn::Module {
  explicit LiStereoNetImpl(const ModelConfig& config);

  /// @param left, right [B, 3, H, W] images in [-1, 1] (right is ignored, may be undefined, for LiMono)
  /// @param sparse_inverted [B, 1, H, W] inverted sparse depth (invertSparseDepth), 0 = none
  /// @param focal_baseline [B] f*B per sample [px*m], on any device
  /// Any H, W >= 1: inputs are padded to a multiple of 8 inside (images by edge replication,
  /// the sparse depth with "no measurement") and outputs cropped back.
  NetOutput forward(const torch::Tensor& left, const torch::Tensor& right, const torch::Tensor& sparse_inverted,
                    const torch::Tensor& focal_baseline);
  /// The same with one f*B for the whole batch.
  NetOutput forward(const torch::Tensor& left, const torch::Tensor& right, const torch::Tensor& sparse_inverted,
                    double focal_baseline);

  /// Brings a map at the distribution's resolution ([B, C, Hp/s, Wp/s]) to the input size [B, C, H, W]:
  /// bilinear upsampling to the padded size, then the crop.
  torch::Tensor toInputSize(const torch::Tensor& lowres, int64_t height, int64_t width) const;

  /// Disparity of each output channel [px] (a buffer: follows the module's device).
  const torch::Tensor& bins() const { return bins_; }
  const ModelConfig& config() const { return config_; }
  /// Number of trainable parameters.
  int64_t parameterCount() const;

  FeatureBranch image_branch{nullptr};  ///< shared by the left and right image (Siamese)
  CorrelationLayer correlation{nullptr};  ///< null for LiMono
  ConvLayer transform{nullptr};
  PyramidPooling pyramid_pooling{nullptr};
  FeatureBranch lidar_branch{nullptr};               ///< lidar_conv = regular
  SparseFeatureBranch sparse_lidar_branch{nullptr};  ///< lidar_conv = sparse_invariant
  torch::nn::Sequential fusion;                      ///< the residual blocks after the concatenation
  Decoder decoder{nullptr};
  ConvLayer head{nullptr};  ///< plain convolution to disparity_bins channels
  DisparityRefinement refinement{nullptr};  ///< refinement_channels > 0
  ConvexUpsampling upsampling{nullptr};     ///< upsampling_channels > 0 and output_stride > 1
  FillFusion fill_fusion{nullptr};          ///< fill_fusion_channels > 0
  ValidityHead validity_head{nullptr};      ///< validity_channels > 0

 private:
  ModelConfig config_;
  torch::Tensor bins_;
};
TORCH_MODULE(LiStereoNet);

}  // namespace listereo::net
