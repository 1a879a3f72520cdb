#include "listereo/train/training_step.h"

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

TrainingStep::TrainingStep(net::LiStereoNet model, const TrainConfig& config, DataParallel& parallel)
    : model_(std::move(model)),
      weights_(lossWeights(config)),
      parallel_(parallel),
      optimizer_(model_->parameters(), torch::optim::AdamOptions(config.learning_rate)
                                           .betas({config.adam_beta1, config.adam_beta2})
                                           .eps(config.adam_eps)
                                           .weight_decay(config.weight_decay)) {}

StepLosses TrainingStep::computeGradients(const Batch& batch, bool stop_requested) {
  optimizer_.zero_grad();
  const net::NetOutput out = model_->forward(batch.left, batch.right, batch.sparse_inverted, batch.focal_baseline);
  const net::LossTerms terms =
      net::totalLoss(out.disparity, out.depth, batch.left, batch.right, batch.depth_target, weights_);
  terms.total.backward();
  // The terms (for the log) and the stop flag travel in the gradients' all-reduce: no extra round trip.
  torch::Tensor extra = torch::tensor({terms.total.item<double>(), terms.depth.item<double>(),
                                       terms.photometric.item<double>(), terms.smooth.item<double>(),
                                       stop_requested ? 1.0 : 0.0},
                                      torch::kFloat64);
  parallel_.averageGradients(*model_, &extra);
  const double inv = 1.0 / parallel_.worldSize();
  const auto e = extra.accessor<double, 1>();
  return {e[0] * inv, e[1] * inv, e[2] * inv, e[3] * inv, e[4] > 0};
}

void TrainingStep::apply(double lr) {
  for (auto& group : optimizer_.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  optimizer_.step();
}

}  // namespace listereo::train
