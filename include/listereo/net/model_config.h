#pragma once
/// @file ModelConfig: every architectural choice of a LiStereo network, loadable from YAML and
/// stored inside every checkpoint (so a checkpoint always rebuilds the network it was trained as).

#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace listereo::net {

/// How the LiDAR branch convolves the inverted sparse depth.
enum class LidarConv {
  regular,           ///< conv + BatchNorm + LeakyReLU, as in the image branch (the paper's main model)
  sparse_invariant,  ///< sparsity-invariant convolutions (Uhrig et al. 2017), no BatchNorm (the ablation)
};

/// The residual unit of the image and LiDAR branches.
enum class Backbone {
  resnet50,  ///< bottlenecks (1x1, 3x3, 1x1; expansion 4): the paper
  resnet18,  ///< basic blocks (3x3, 3x3): the lite model
};

/// Architecture of a LiStereoNet. Defaults are the paper's configuration (config/model_paper.yaml).
///
/// Scales are relative to the (padded) input: the branches produce features at 1/feature_stride,
/// skips at 1/4 and 1/2, and the disparity distribution is predicted at 1/output_stride.
struct ModelConfig {
  std::string name = "paper";  ///< free text, shown in logs and checkpoints

  // --- image branch (Siamese, shared weights) and LiDAR branch (same layout, own weights)
  Backbone backbone = Backbone::resnet50;
  int stem_channels = 64;                   ///< conv1 (7x7/2 image, 5x5/2 LiDAR), then max-pool
  std::vector<int> stage_channels{256, 512};  ///< output width of the 1/4 and the 1/8 stage
  std::vector<int> stage_blocks{3, 4};        ///< residual units per stage (ResNet-50: 3, 4)
  int feature_channels = 256;               ///< the branches' plain output convolution
  int feature_stride = 8;                   ///< input / feature size; this layout gives 8

  // --- matching and context on the left features
  int max_displacement = 24;                ///< correlation shifts 0..max_displacement at 1/feature_stride
  int transform_channels = 256;             ///< transform layer output
  std::vector<int> psp_bins{1, 2, 3, 6};    ///< pyramid pooling grid sizes
  int context_channels = 256;               ///< pyramid pooling output

  // --- fusion, decoder, output
  int fusion_channels = 256;                ///< width of the residual blocks after concatenation
  int residual_blocks = 6;                  ///< each three convolutions deep
  int upsampling_blocks = 4;                ///< bilinear x2 (or refine) + conv + BN + LeakyReLU
  std::vector<int> decoder_channels{256, 128, 64, 32};  ///< one per upsampling block
  int disparity_bins = 193;                 ///< output channels: disparities 0..max_disparity() evenly spaced
  int output_stride = 1;                    ///< 1: distribution at full resolution; 2 or 4: upsampled disparity
  /// 0: none (the paper). > 0: width of a residual refinement of the soft argmax at its own scale
  /// that also sees the image and the LiDAR there (net/refinement.h; not in the paper).
  int refinement_channels = 0;
  /// 0: bilinear upsampling of the disparity from 1/output_stride (the paper has no upsampling). > 0: width of
  /// a learned convex upsampling from the 3x3 cells around each pixel (net/convex_upsampling.h; not in the paper).
  int upsampling_channels = 0;
  /// false: the decoder's skips come from the left image branch (the paper). true: the LiDAR branch's 1/4
  /// features join them at 1/4 (lidar_conv regular only; not in the paper; docs/network.md).
  bool lidar_skip = false;
  /// 0: the network's disparity is the output (the paper). > 0: width of a full-resolution fill fusion that
  /// weighs, per pixel, the network's disparity against two classical fills of the LiDAR (net/fill_fusion.h;
  /// not in the paper; docs/network.md).
  int fill_fusion_channels = 0;
  int fill_levels = 6;                      ///< the fill fusion tells distances to a return apart up to 2^fill_levels px
  /// 0: no validity head (the paper; the confidence is the depth spread). > 0: width of a small head at the
  /// distribution's scale that predicts, per pixel, the probability that the published depth is right,
  /// |error| < max(1 m, 5 %) (net/validity_head.h; not in the paper; docs/network.md, "Confidence").
  int validity_channels = 0;

  // --- variants and constants
  bool stereo = true;                       ///< false: LiMono (no right branch, no correlation)
  LidarConv lidar_conv = LidarConv::regular;
  float d_max = 100.f;                      ///< [m] depth inversion d_in = D_max - d; also the depth ceiling
  float leaky_relu_slope = 0.2f;            ///< negative slope (TensorFlow's default; the paper used TF)

  /// Largest representable disparity [px] at full resolution: max_displacement * feature_stride.
  float maxDisparity() const { return static_cast<float>(max_displacement * feature_stride); }
  /// Spacing of the disparity bins [px].
  float binSpacing() const { return maxDisparity() / static_cast<float>(disparity_bins - 1); }

  /// @throws std::invalid_argument naming the first field that is out of range or inconsistent.
  void validate() const;

  /// Fields that differ from `other`, comma-separated; empty when equal.
  std::string differences(const ModelConfig& other) const;

  /// YAML text of every field (what checkpoints store).
  std::string toYaml() const;
  /// Parses YAML text; fields not given keep their defaults; unknown keys are errors.
  /// @param source names the origin in error messages (a file name, "checkpoint X").
  /// @throws std::invalid_argument on bad syntax, unknown keys, wrong types or invalid values.
  static ModelConfig fromYaml(const std::string& text, const std::string& source = "model config");
  static ModelConfig fromNode(const YAML::Node& node, const std::string& source);
};

/// Loads a model YAML file (config/model_paper.yaml, config/model_lite.yaml).
/// @throws std::invalid_argument when the file is missing or invalid (the message names it).
ModelConfig loadModelConfig(const std::string& path);
/// Writes `config.toYaml()` to `path`. @throws std::runtime_error when it cannot be written.
void saveModelConfig(const ModelConfig& config, const std::string& path);

const char* toString(LidarConv v);
const char* toString(Backbone v);

}  // namespace listereo::net
