#include "listereo/net/listereo_net.h"

#include <stdexcept>
#include <string>

#include "listereo/net/disparity_regression.h"
#include "listereo/net/profiler.h"

namespace listereo::net {
namespace F = torch::nn::functional;

namespace {

int64_t roundUp(int64_t v, int64_t m) { return (v + m - 1) / m * m; }

torch::Tensor padTo(const torch::Tensor& x, int64_t hp, int64_t wp, bool replicate) {
  const int64_t dh = hp - x.size(2), dw = wp - x.size(3);
  if (dh == 0 && dw == 0) return x;
  auto options = F::PadFuncOptions({0, dw, 0, dh});
  if (!replicate) return F::pad(x, options.mode(torch::kConstant));
  // LibTorch 1.13 has no bfloat16 (or half) replication pad on the CPU: pad in float32, then back.
  if (x.scalar_type() == torch::kBFloat16 || x.scalar_type() == torch::kHalf)
    return F::pad(x.to(torch::kFloat32), options.mode(torch::kReplicate)).to(x.scalar_type());
  return F::pad(x, options.mode(torch::kReplicate));
}

std::string shapeOf(const torch::Tensor& t) {
  if (!t.defined()) return "undefined";
  std::string s = "[";
  for (int64_t i = 0; i < t.dim(); ++i) s += (i ? "," : "") + std::to_string(t.size(i));
  return s + "]";
}

}  // namespace

LiStereoNetImpl::LiStereoNetImpl(const ModelConfig& c) : config_(c) {
  c.validate();
  const float s = c.leaky_relu_slope;
  image_branch = register_module("image_branch", FeatureBranch(c, 3, 7));
  if (c.stereo) correlation = register_module("correlation", CorrelationLayer(c.max_displacement));
  transform = register_module("transform",
                              ConvLayer(ConvSpec{c.feature_channels, c.transform_channels, 3, 1, true, true, s}));
  pyramid_pooling =
      register_module("pyramid_pooling", PyramidPooling(c.feature_channels, c.psp_bins, c.context_channels, s));
  if (c.lidar_conv == LidarConv::regular)
    lidar_branch = register_module("lidar_branch", FeatureBranch(c, 1, 5));
  else
    sparse_lidar_branch = register_module("sparse_lidar_branch", SparseFeatureBranch(c));

  int width = (c.stereo ? c.max_displacement + 1 : 0) + c.context_channels + c.transform_channels + c.feature_channels;
  for (int i = 0; i < c.residual_blocks; ++i) {
    fusion->push_back(ResidualUnit(width, threeDeepLayout(c.fusion_channels), 1, s));
    width = c.fusion_channels;
  }
  register_module("fusion", fusion);
  decoder = register_module("decoder", Decoder(c, width));
  head = register_module("head", ConvLayer(ConvSpec{c.decoder_channels.back(), c.disparity_bins, 3, 1, false, false, s}));
  if (c.refinement_channels > 0)
    refinement = register_module("refinement", DisparityRefinement(c.decoder_channels.back(), c.refinement_channels,
                                                                   c.maxDisparity(), c.binSpacing(), s));
  if (c.upsampling_channels > 0 && c.output_stride > 1)
    upsampling = register_module("upsampling", ConvexUpsampling(c.decoder_channels.back(), c.upsampling_channels,
                                                                c.output_stride, s));
  bins_ = register_buffer("bins", disparityBins(c));
  initialiseWeights(*this);
  if (refinement) {
    torch::NoGradGuard no_grad;
    refinement->correction->conv->weight.zero_();  // starts as the identity on the soft argmax
  }
  if (upsampling) upsampling->startAsBilinear();
  if (c.fill_fusion_channels > 0)
    fill_fusion = register_module("fill_fusion", FillFusion(c.fill_fusion_channels, c.fill_levels, c.maxDisparity(), c.d_max, s));
  // Last, after every other module drew its initialisation: a model without it is the same as before.
  if (c.validity_channels > 0)
    validity_head = register_module("validity_head", ValidityHead(c.decoder_channels.back(), c.validity_channels,
                                                                  c.fill_fusion_channels > 0, s));
}

NetOutput LiStereoNetImpl::forward(const torch::Tensor& left, const torch::Tensor& right,
                                   const torch::Tensor& sparse_inverted, double focal_baseline) {
  const int64_t batch = left.defined() && left.dim() == 4 ? left.size(0) : 1;
  return forward(left, right, sparse_inverted, torch::full({batch}, focal_baseline));
}

NetOutput LiStereoNetImpl::forward(const torch::Tensor& left, const torch::Tensor& right,
                                   const torch::Tensor& sparse_inverted, const torch::Tensor& focal_baseline) {
  if (!left.defined() || left.dim() != 4 || left.size(1) != 3 || left.size(2) < 1 || left.size(3) < 1)
    throw std::invalid_argument("LiStereoNet: left must be [B,3,H,W], got " + shapeOf(left));
  const int64_t B = left.size(0), H = left.size(2), W = left.size(3);
  if (config_.stereo && (!right.defined() || right.sizes() != left.sizes()))
    throw std::invalid_argument("LiStereoNet: right must match left " + shapeOf(left) + ", got " + shapeOf(right));
  if (!sparse_inverted.defined() || sparse_inverted.dim() != 4 || sparse_inverted.size(0) != B ||
      sparse_inverted.size(1) != 1 || sparse_inverted.size(2) != H || sparse_inverted.size(3) != W)
    throw std::invalid_argument("LiStereoNet: sparse depth must be [B,1,H,W] with B,H,W of left " + shapeOf(left) +
                                ", got " + shapeOf(sparse_inverted));
  if (!focal_baseline.defined() || focal_baseline.numel() != B)
    throw std::invalid_argument("LiStereoNet: focal_baseline must hold one f*B per sample (" + std::to_string(B) + ")");

  const int64_t Hp = roundUp(H, config_.feature_stride), Wp = roundUp(W, config_.feature_stride);
  // Activations keep the left image's memory format (channels-last from the Engine: oneDNN's fast
  // convolutions); padding returns NCHW, so the padded inputs are brought back to it.
  const auto format = left.suggest_memory_format();
  const torch::Tensor l = padTo(left, Hp, Wp, true).contiguous(format);
  // The layers' precision for the branch; the fill fusion below takes the sparse depth as given (the
  // Engine keeps it float32: in bfloat16 every return nearer than 36 m was rounded to 0.5 m).
  const torch::Tensor lidar = padTo(sparse_inverted.to(left.scalar_type()), Hp, Wp, false).contiguous(format);

  BranchFeatures lf;
  {
    StageScope scope("image_branch");
    lf = image_branch->forward(l);
  }
  std::vector<torch::Tensor> fused;
  if (config_.stereo) {
    torch::Tensor rf;
    {
      StageScope scope("image_branch");
      rf = image_branch->forward(padTo(right, Hp, Wp, true).contiguous(format)).features;
    }
    StageScope scope("correlation");
    fused.push_back(correlation->forward(lf.features, rf));
  }
  {
    StageScope scope("pyramid_pooling");
    fused.push_back(pyramid_pooling->forward(lf.features));
  }
  {
    StageScope scope("transform");
    fused.push_back(transform->forward(lf.features));
  }
  BranchFeatures lidar_features;
  {
    StageScope scope("lidar_branch");
    if (lidar_branch) lidar_features = lidar_branch->forward(lidar);
    fused.push_back(lidar_branch ? lidar_features.features : sparse_lidar_branch->forward(lidar));
  }
  torch::Tensor x;
  {
    StageScope scope("fusion");
    x = fusion->forward(torch::cat(fused, 1));
  }
  {
    StageScope scope("decoder");
    x = decoder->forward(x, DecoderSkips{lf.quarter, lf.half, l,
                                         config_.lidar_skip ? lidar_features.quarter : torch::Tensor()});
  }
  NetOutput out;
  {
    StageScope scope("head");
    // The distribution in float32 whatever the layers' precision: a bfloat16 softmax over 49 bins
    // would quantise the soft argmax to about 1 % of the disparity. And NCHW: the softmax and the sum over
    // the bins then run over whole planes, 1.5x faster here (vm2) than over 49 interleaved channels.
    out.logits = head->forward(x).to(torch::kFloat32).contiguous();
  }
  {
    StageScope scope("soft_argmax");
    out.probabilities = torch::softmax(out.logits, 1);
    out.disparity_lowres = softArgmax(out.probabilities, bins_);
  }
  torch::Tensor disparity_lowres = out.disparity_lowres;
  if (refinement) {
    StageScope scope("refinement");
    // At the distribution's scale: finer, it learnt to copy the returns row by row and left stripes
    // between the scan lines (docs/network.md).
    const int stride = config_.output_stride;
    const torch::Tensor image = stride == 1 ? l : F::avg_pool2d(l, F::AvgPool2dFuncOptions(stride).stride(stride));
    const LidarDisparity lidar_s =
        lidarDisparity(lidar, focal_baseline, config_.d_max, config_.maxDisparity(), stride);
    const torch::Tensor correction =
        refinement->forward(x, out.disparity_lowres.to(x.scalar_type()), image, lidar_s).to(torch::kFloat32);
    disparity_lowres = (out.disparity_lowres + correction).clamp(0.0, config_.maxDisparity());
  }
  {
    StageScope scope("upsample_depth");
    out.disparity = upsampling ? upsampling->forward(x, l, disparity_lowres).narrow(2, 0, H).narrow(3, 0, W)
                               : toInputSize(disparity_lowres, H, W);
  }
  if (fill_fusion) {
    StageScope scope("fill_fusion");
    FillFusionOutput fused = fill_fusion->forward(out.disparity, left, sparse_inverted, focal_baseline);
    out.disparity_network = out.disparity;
    out.depth_network = disparityToDepth(out.disparity_network, focal_baseline, config_.d_max);
    out.fill_weights = fused.weights;
    out.disparity = fused.disparity;
  }
  out.depth = disparityToDepth(out.disparity, focal_baseline, config_.d_max);
  if (validity_head) {
    StageScope scope("validity_head");
    const int stride = config_.output_stride;
    // Full-resolution maps at the distribution's scale: padded as the images, averaged over each cell.
    const auto cells = [&](const torch::Tensor& full) {
      const torch::Tensor padded = padTo(full.to(torch::kFloat32), Hp, Wp, true);
      return stride == 1 ? padded : F::avg_pool2d(padded, F::AvgPool2dFuncOptions(stride).stride(stride));
    };
    const double unit = 1.0 / config_.maxDisparity(), reach = static_cast<double>(int64_t{1} << config_.fill_levels);
    ValidityInputs in;
    in.features = x;
    in.spread_confidence = depthSpreadConfidence(out.probabilities, bins_, focal_baseline, config_.d_max);
    in.image = cells(left);
    in.disparity = cells(out.disparity) * unit;
    in.return_distance = returnDistance(lidar, stride, reach) / reach;
    if (fill_fusion) {
      in.fill_weights = cells(out.fill_weights);
      in.fill_shift = cells((out.disparity - out.disparity_network).abs()) * unit;
    }
    out.validity_logit = toInputSize(validity_head->forward(in).to(torch::kFloat32), H, W);
    out.validity = torch::sigmoid(out.validity_logit);
  }
  return out;
}

torch::Tensor LiStereoNetImpl::toInputSize(const torch::Tensor& lowres, int64_t H, int64_t W) const {
  const int64_t Hp = roundUp(H, config_.feature_stride), Wp = roundUp(W, config_.feature_stride);
  if (lowres.size(2) * config_.output_stride != Hp || lowres.size(3) * config_.output_stride != Wp)
    throw std::invalid_argument("LiStereoNet::toInputSize: " + shapeOf(lowres) + " is not 1/" +
                                std::to_string(config_.output_stride) + " of the padded " + std::to_string(H) + "x" +
                                std::to_string(W) + " input");
  torch::Tensor full = lowres;
  if (config_.output_stride != 1)
    full = F::interpolate(lowres, F::InterpolateFuncOptions()
                                      .size(std::vector<int64_t>{Hp, Wp})
                                      .mode(torch::kBilinear)
                                      .align_corners(false));
  return full.narrow(2, 0, H).narrow(3, 0, W);
}

int64_t LiStereoNetImpl::parameterCount() const {
  int64_t n = 0;
  for (const auto& p : parameters()) n += p.numel();
  return n;
}

}  // namespace listereo::net
