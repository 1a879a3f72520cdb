#include "listereo/train/adaptation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>

#include <filesystem>

#include "listereo/data/epoch_order.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/engine.h"
#include "listereo/net/losses.h"
#include "listereo/train/batch.h"
#include "listereo/train/data_parallel.h"
#include "listereo/train/training_step.h"

namespace listereo::train {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Train mode with every BatchNorm in eval mode: the running statistics stay those of training.
void trainKeepingBatchNormStatistics(net::LiStereoNet& model) {
  model->train();
  for (const auto& m : model->modules(/*include_self=*/false))
    if (dynamic_cast<torch::nn::BatchNorm2dImpl*>(m.get())) m->eval();
}

// Every parameter and buffer, copied: the weights to go back to.
std::vector<torch::Tensor> snapshot(net::LiStereoNet& model) {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> s;
  for (const auto& p : model->parameters()) s.push_back(p.detach().clone());
  for (const auto& b : model->buffers()) s.push_back(b.detach().clone());
  return s;
}

void restore(net::LiStereoNet& model, const std::vector<torch::Tensor>& s) {
  torch::NoGradGuard no_grad;
  std::size_t i = 0;
  for (auto& p : model->parameters()) p.copy_(s[i++]);
  for (auto& b : model->buffers()) b.copy_(s[i++]);
}

std::string metres(double v) {
  std::ostringstream os;
  os.precision(3);
  os << v << " m";
  return os.str();
}

}  // namespace

std::optional<std::string> divergence(std::int64_t step, double l1_m, double start_l1_m, double ratio) {
  if (std::isfinite(l1_m) && !(l1_m > ratio * start_l1_m)) return std::nullopt;  // an unknown start cannot judge
  std::ostringstream why;
  why << "diverged at step " << step << ": L1 on the frames' own LiDAR returns " << metres(l1_m) << " > " << ratio
      << " x the starting weights' " << metres(start_l1_m);
  return why.str();
}

AdaptationData AdaptationData::inMemory(std::vector<data::TrainingSample> samples, std::string description) {
  AdaptationData d;
  d.size = samples.size();
  d.description = std::move(description);
  d.read = [s = std::make_shared<std::vector<data::TrainingSample>>(std::move(samples))](std::size_t i) {
    return s->at(i);
  };
  return d;
}

data::TrainingSample adaptationSample(const eval::MethodInput& input) {
  data::TrainingSample s;
  s.left = input.left.clone();
  s.right = input.right.clone();
  s.sparse = input.sparse.clone();
  s.camera = input.camera;
  return s;
}

TrainConfig adaptationConfig(TrainConfig base) {
  base.learning_rate = 5e-5;
  base.lr_milestones.clear();
  base.batch_size = 2;
  base.crop_width = 1024;
  base.crop_height = 256;
  base.los = 1.0;
  base.depth_target = "input";
  base.held_out_fraction = 0;
  base.gt_topic.clear();
  base.self_supervised_bags.clear();
  base.augmentation = data::Augmentation{};
  // A validity head stays as fitted: its label needs dense ground truth, and at the returns alone it would learn "right".
  base.validity_weight = 0;
  base.world_size = 1;
  base.rank = 0;
  return base;
}

TrainConfig fillFusionAdaptation(TrainConfig config) {
  config.augmentation.lidar.ring_keep_every = {1, 2};
  config.depth_target = "scan";
  config.fusion_depth_loss = "rmse";
  config.freeze_fill_fusion = true;
  return config;
}

class Adapter::Impl {
 public:
  Impl(net::LiStereoNet model, AdaptationData data, const AdaptationOptions& options)
      : data_(std::move(data)), parallel_(DataParallelOptions{}), config_(options.train) {
    if (data_.size == 0 || !data_.read) throw std::invalid_argument("adaptation: no frames to adapt on");
    if (options.steps <= 0 && options.max_seconds <= 0)
      throw std::invalid_argument("adaptation: give a number of steps or a time budget");
    if (options.check_every < 1 || !(options.divergence_ratio > 1) || options.probe_samples < 1)
      throw std::invalid_argument("adaptation: check_every and probe_samples must be >= 1, divergence_ratio > 1");
    // The paper's crop where the images are larger, the whole image side where they are not.
    const cv::Size size = data_.read(0).size();
    config_.crop_width = config_.crop_width > 0 ? std::min(config_.crop_width, size.width) : 0;
    config_.crop_height = config_.crop_height > 0 ? std::min(config_.crop_height, size.height) : 0;
    config_.batch_size = std::min<int>(config_.batch_size, static_cast<int>(data_.size));
    if (model->fill_fusion) config_ = fillFusionAdaptation(config_);
    for (const auto& [key, value] : options.overrides) config_.set(key, value);
    config_.validate();
    if (config_.threads > 0) torch::set_num_threads(config_.threads);
    const torch::Device device = model->parameters().front().device();
    trainKeepingBatchNormStatistics(model);
    step_ = std::make_unique<TrainingStep>(model, config_, parallel_);

    device_ = device;
    d_max_ = model->config().d_max;
    std::vector<data::TrainingSample> samples;
    const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(options.probe_samples), data_.size);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = k * data_.size / n;
      samples.push_back(probeSample(data_.read(i), i));
    }
    probe_ = makeBatch(samples, d_max_, Supervision::kSelf).to(device_);
  }

  net::LiStereoNet& model() { return step_->model(); }

  double probeError() { return error(model(), probe_); }

  // A frame as the probe sees it: the same crop every check, no augmentation, every return of the input.
  data::TrainingSample probeSample(const data::TrainingSample& stored, std::size_t index) const {
    TrainConfig probe = config_;
    probe.augmentation = data::Augmentation{};
    probe.los = 1.0;
    return prepareSample(stored, probe, 0, index);
  }

  double frameError(const data::TrainingSample& frame, net::LiStereoNet& m) {
    return error(m, makeBatch({probeSample(frame, 0)}, d_max_, Supervision::kSelf).to(device_));
  }

  // L1 [m] of `m`'s depth (eval mode, no anchoring) on the batch's own returns; `m` is left in its mode.
  static double error(net::LiStereoNet& m, const Batch& b) {
    const bool training = m->is_training();
    double e = 0;
    {
      torch::NoGradGuard no_grad;
      m->eval();
      const net::NetOutput out = m->forward(b.left, b.right, b.sparse_inverted, b.focal_baseline);
      e = net::sparseDepthLoss(out.depth, b.depth_target).item<double>();
    }
    if (training) trainKeepingBatchNormStatistics(m);
    return e;
  }

  // One optimiser step on the epoch plan's next batch (the trainer's order: a function of seed, epoch, step).
  StepLosses step(std::int64_t step) {
    const data::EpochPlan first(data_.size, config_.batch_size, 0, 1, config_.seed, 0);
    const auto per_epoch = static_cast<std::int64_t>(first.steps());
    const int epoch = static_cast<int>(step / per_epoch);
    const data::EpochPlan plan(data_.size, config_.batch_size, 0, 1, config_.seed, epoch);
    std::vector<data::TrainingSample> samples;
    for (std::size_t i : plan.batch(static_cast<std::size_t>(step % per_epoch)))
      samples.push_back(prepareSample(data_.read(i), config_, epoch, i));
    return stepOn(samples);
  }

  // One optimiser step on these prepared samples.
  StepLosses stepOn(const std::vector<data::TrainingSample>& samples) {
    const Batch batch = makeBatch(samples, d_max_, Supervision::kSelf).to(device_);
    const StepLosses losses = step_->computeGradients(batch);
    if (std::isfinite(losses.total)) step_->apply(config_.learning_rate);  // constant: a few hundred steps
    return losses;
  }

  const TrainConfig& config() const { return config_; }

 private:
  AdaptationData data_;
  DataParallel parallel_;  // one process: every call is local
  TrainConfig config_;
  std::unique_ptr<TrainingStep> step_;
  Batch probe_;
  torch::Device device_ = torch::kCPU;
  double d_max_ = 0;  // [m]
};

Adapter::Adapter(net::LiStereoNet model, AdaptationData data, AdaptationOptions options, std::ostream& log)
    : impl_(std::make_unique<Impl>(std::move(model), std::move(data), options)), options_(std::move(options)), log_(log) {
  options_.train = impl_->config();
}

Adapter::~Adapter() = default;

net::LiStereoNet& Adapter::model() { return impl_->model(); }

double Adapter::probeError() { return impl_->probeError(); }

StepLosses Adapter::step(const data::TrainingSample& frame, std::int64_t index) {
  return impl_->stepOn({prepareSample(frame, impl_->config(), 0, static_cast<std::size_t>(index))});
}

double Adapter::errorOn(const data::TrainingSample& frame) { return impl_->frameError(frame, model()); }

double Adapter::errorOn(const data::TrainingSample& frame, net::LiStereoNet& other) {
  return impl_->frameError(frame, other);
}

AdaptationOutcome Adapter::run(const std::function<bool()>& stop_requested) {
  const auto t0 = Clock::now();
  AdaptationOutcome o;
  o.start_l1_m = probeError();
  double best = o.start_l1_m, last = o.start_l1_m;
  std::vector<torch::Tensor> best_weights = snapshot(model());
  log_ << "adaptation: " << (options_.steps > 0 ? std::to_string(options_.steps) + " steps" : std::string("until the budget"))
       << (options_.max_seconds > 0 ? " within " + std::to_string(static_cast<long>(options_.max_seconds)) + " s" : "")
       << ", batch " << options_.train.batch_size << " of " << options_.train.crop_width << "x"
       << options_.train.crop_height << " crops, Adam lr " << options_.train.learning_rate
       << "; L1 on the frames' own LiDAR returns (network alone) " << metres(o.start_l1_m) << " before\n"
       << std::flush;

  const auto revert = [&](const std::string& why) {
    restore(model(), best_weights);
    o.reverted = true;
    o.reason = why;
    o.final_l1_m = best;
    log_ << "adaptation: " << why << "; reverted to the weights of step " << o.kept_step << " (L1 " << metres(best)
         << ") and stopped\n" << std::flush;
  };
  // The guard, after step `s`: false when it reverted.
  const auto check = [&](std::int64_t s) {
    last = probeError();
    if (const auto why = divergence(s, last, o.start_l1_m, options_.divergence_ratio)) {
      revert(*why);
      return false;
    }
    if (last < best) {
      best = last;
      best_weights = snapshot(model());
      o.kept_step = s;
    }
    return true;
  };

  std::int64_t s = 0;
  bool checked = true;
  while ((options_.steps <= 0 || s < options_.steps) &&
         (options_.max_seconds <= 0 || secondsSince(t0) < options_.max_seconds)) {
    if (stop_requested && stop_requested()) break;
    const StepLosses losses = impl_->step(s);
    if (!std::isfinite(losses.total)) {
      revert("diverged at step " + std::to_string(s + 1) + ": the loss is " + std::to_string(losses.total));
      break;
    }
    ++s;
    checked = s % options_.check_every == 0;
    if (checked) {
      if (!check(s)) break;
      log_ << "adaptation: step " << s << ", loss " << losses.total << " (L_depth " << metres(losses.depth)
           << "), L1 " << metres(last) << ", " << secondsSince(t0) / static_cast<double>(s) << " s/step\n"
           << std::flush;
    }
  }
  if (!o.reverted && !checked) check(s);
  if (!o.reverted) {
    o.kept_step = s;
    o.final_l1_m = last;
  }
  o.steps = s;
  o.seconds = secondsSince(t0);
  log_ << "adaptation: " << s << " steps in " << o.seconds << " s (" << o.secondsPerStep() << " s/step); L1 "
       << metres(o.start_l1_m) << " -> " << metres(o.final_l1_m) << (o.reverted ? " (reverted)" : "") << "\n"
       << std::flush;
  return o;
}

void refuseOverwritingTheStartingWeights(const std::string& init, const std::string& out) {
  namespace fs = std::filesystem;
  std::error_code ec_init, ec_out, ec_same;
  const fs::path a = fs::weakly_canonical(init, ec_init), b = fs::weakly_canonical(out, ec_out);
  if ((!ec_init && !ec_out && a == b) || fs::equivalent(init, out, ec_same))  // also through a link
    throw std::invalid_argument("the adapted weights would overwrite the starting weights " + init +
                                ": give another output file");
}

AdaptationOutcome adaptCheckpoint(const std::string& init, const std::string& out, AdaptationData data,
                                  const AdaptationOptions& options, const std::string& device, std::ostream& log,
                                  const std::function<bool()>& stop_requested) {
  namespace fs = std::filesystem;
  refuseOverwritingTheStartingWeights(init, out);
  net::CheckpointInfo info;
  net::LiStereoNet model = net::loadModel(init, &info);
  model->to(net::resolveDevice(device));
  const std::string description = data.description;
  Adapter adapter(model, std::move(data), options, log);
  const AdaptationOutcome o = adapter.run(stop_requested);
  std::ostringstream what;
  what.precision(3);
  what << "adapted from " << fs::path(init).filename().string() << " on " << description << ": " << o.steps
       << " steps, " << o.secondsPerStep() << " s/step, L1 on own LiDAR " << o.start_l1_m << " -> " << o.final_l1_m
       << " m" << (o.reverted ? " (reverted to step " + std::to_string(o.kept_step) + ": " + o.reason + ")" : "");
  net::CheckpointMetadata meta = info.metadata;
  meta.data = what.str() + "\n" + info.metadata.data;
  meta.steps = info.metadata.steps + o.kept_step;
  meta.date.clear();  // saveWeights stamps it
  meta.revision = "listereo adaptation";
  net::saveWeights(out, adapter.model(), meta);
  return o;
}

}  // namespace listereo::train
