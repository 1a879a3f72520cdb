#include "listereo/train/training_step.h"

#include <limits>
#include <optional>
#include <stdexcept>

#include <ATen/autocast_mode.h>

#include "listereo/net/inference_copy.h"
#include "listereo/net/validity_loss.h"

namespace listereo::train {

net::LossWeights lossWeights(const TrainConfig& config) {
  net::LossWeights w;
  w.alpha = config.alpha;
  w.beta = config.beta;
  w.gamma = config.smoothnessWeight();
  w.photometric.ssim = config.ssim_weight;
  w.photometric.l1 = config.l1_weight;
  return w;
}

// The fill fusion's output: the same terms, L_depth averaged as fusion_depth_loss says.
net::LossWeights fusedLossWeights(const TrainConfig& config) {
  net::LossWeights w = lossWeights(config);
  if (config.fusion_depth_loss == "rmse") w.depth_norm = net::DepthNorm::Rmse;
  return w;
}

TrainingStep::TrainingStep(net::LiStereoNet model, const TrainConfig& config, DataParallel& parallel)
    : model_(std::move(model)),
      weights_(lossWeights(config)),
      fused_weights_(fusedLossWeights(config)),
      parallel_(parallel),
      optimizer_(model_->parameters(), torch::optim::AdamOptions(config.learning_rate)
                                           .betas({config.adam_beta1, config.adam_beta2})
                                           .eps(config.adam_eps)
                                           .weight_decay(config.weight_decay)),
      channels_last_(config.channels_last),
      mixed_precision_(net::resolvePrecision(config.precision, model_->bins().device()) == net::Precision::bfloat16) {
  // Adam and the gradient exchange skip a parameter without a gradient.
  if (config.freeze_fill_fusion && model_->fill_fusion)
    for (auto& p : model_->fill_fusion->parameters()) p.requires_grad_(false);
  if (model_->validity_head) validity_weight_ = config.validity_weight;
  validity_sky_weight_ = config.validity_sky_weight;
  only_validity_ = config.train_only_validity;
  if (only_validity_) {
    if (!model_->validity_head)
      throw std::invalid_argument("train_only_validity: the model has no validity head (validity_channels: 0; "
                                  "graft one with listereo_init_model --from)");
    for (auto& p : model_->parameters()) p.requires_grad_(false);
    for (auto& p : model_->validity_head->parameters()) p.requires_grad_(true);
  }
}

namespace {

// Autocast on the CPU in bfloat16 for the forward pass: convolutions run in bf16 from the float32
// weights (master copy, Adam state); the network returns its distribution and disparity in float32.
class CpuAutocast {
 public:
  explicit CpuAutocast(bool enabled) : enabled_(enabled) {
    if (!enabled_) return;
    previous_dtype_ = at::autocast::get_autocast_cpu_dtype();
    at::autocast::set_autocast_cpu_dtype(at::kBFloat16);
    at::autocast::set_cpu_enabled(true);
  }
  ~CpuAutocast() {
    if (!enabled_) return;
    at::autocast::set_cpu_enabled(false);
    at::autocast::set_autocast_cpu_dtype(previous_dtype_);
    at::autocast::clear_cache();
  }

 private:
  bool enabled_;
  at::ScalarType previous_dtype_ = at::kBFloat16;
};

torch::Tensor layout(const torch::Tensor& t, bool channels_last) {
  return channels_last && t.defined() ? t.contiguous(torch::MemoryFormat::ChannelsLast) : t;
}

}  // namespace

StepLosses TrainingStep::computeGradients(const Batch& batch, bool stop_requested) {
  optimizer_.zero_grad();
  if (only_validity_) {  // the frozen network as it infers (BatchNorm's statistics stay as loaded)
    model_->eval();
    model_->validity_head->train();
  }
  net::NetOutput out;
  {
    CpuAutocast autocast(mixed_precision_);
    out = model_->forward(layout(batch.left, channels_last_), layout(batch.right, channels_last_),
                          layout(batch.sparse_inverted, channels_last_), batch.focal_baseline);
  }
  // Diverged weights (a non-finite disparity) get no backward pass: LibTorch's grid_sample backward
  // crashes on NaN coordinates. The step then reports NaN losses (every rank still joins the all-reduce).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  double total = nan, depth = nan, photometric = nan, smooth = nan, validity = 0;
  // (With the fill fusion the output is a softmax-weighted sum over the network's disparity: non-finite when it is.)
  if (torch::isfinite(out.disparity).all().item<bool>()) {
    // The losses in float32 on the NCHW images (grid_sample, SSIM): only the network runs NHWC. With
    // train_only_validity the depth terms are for the log only (the frozen network's: they must not move).
    std::optional<torch::NoGradGuard> log_only;
    if (only_validity_) log_only.emplace();
    const net::LossTerms terms =
        net::totalLoss(out.disparity, out.depth, batch.left, batch.right, batch.depth_target,
                       out.disparity_network.defined() ? fused_weights_ : weights_);
    torch::Tensor objective = terms.total;
    if (out.disparity_network.defined()) {
      // The network's own output keeps the paper's loss beside the fused one: once the fill fusion trusts the
      // fills, the network would otherwise get almost no gradient where they reach (a gate starving what it gates).
      objective = objective + net::totalLoss(out.disparity_network, out.depth_network, batch.left, batch.right,
                                             batch.depth_target, weights_)
                                  .total;
    }
    log_only.reset();
    if (validity_weight_ > 0) {
      const torch::Tensor v = net::validityLoss(
          out.validity_logit, net::validityTarget(out.depth, batch.depth_target, batch.no_surface, validity_sky_weight_));
      objective = only_validity_ ? validity_weight_ * v : objective + validity_weight_ * v;
      validity = v.item<double>();
    }
    objective.backward();
    // The output's terms and the head's (what train_only_validity optimises alone).
    total = (only_validity_ ? 0.0 : terms.total.item<double>()) + validity_weight_ * validity;
    depth = terms.depth.item<double>();
    photometric = terms.photometric.item<double>();
    smooth = terms.smooth.item<double>();
  }
  // The terms (for the log) and the stop flag travel in the gradients' all-reduce: no extra round trip.
  torch::Tensor extra =
      torch::tensor({total, depth, photometric, smooth, validity, stop_requested ? 1.0 : 0.0}, torch::kFloat64);
  parallel_.averageGradients(*model_, &extra);
  const double inv = 1.0 / parallel_.worldSize();
  const auto e = extra.accessor<double, 1>();
  return {e[0] * inv, e[1] * inv, e[2] * inv, e[3] * inv, e[4] * inv, e[5] > 0};
}

void TrainingStep::apply(double lr) {
  for (auto& group : optimizer_.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  optimizer_.step();
}

}  // namespace listereo::train
