#include "listereo/train/trainer.h"

#include <chrono>
#include <cmath>
#include <future>
#include <ostream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "listereo/data/epoch_order.h"
#include "listereo/eval/depth_method.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/engine.h"
#include "listereo/net/memory_tuning.h"
#include "listereo/train/progress.h"
#include "listereo/train/validation.h"
#include "listereo/util/atomic_file.h"

namespace listereo::train {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The trainer's part of a checkpoint, kept in CheckpointMetadata::data as YAML.
std::string trainingState(const TrainConfig& config, const std::string& description, std::size_t samples,
                          std::size_t real_pairs, std::int64_t steps_per_epoch, double elapsed_s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "data" << YAML::Value << description;
  e << YAML::Key << "samples" << YAML::Value << static_cast<unsigned long long>(samples);
  e << YAML::Key << "real_pairs" << YAML::Value << static_cast<unsigned long long>(real_pairs);
  e << YAML::Key << "steps_per_epoch" << YAML::Value << static_cast<long long>(steps_per_epoch);
  e << YAML::Key << "elapsed_s" << YAML::Value << elapsed_s;
  e << YAML::Key << "train_config" << YAML::Value << YAML::Literal << config.toYaml();
  e << YAML::EndMap;
  return e.c_str();
}

}  // namespace

TrainingCheckpoint readTrainingCheckpoint(const std::string& path) {
  const net::CheckpointInfo info = net::readCheckpointInfo(path);
  TrainingCheckpoint c;
  c.model = info.config;
  c.steps = info.metadata.steps;
  YAML::Node state;
  try {
    state = YAML::Load(info.metadata.data);
  } catch (const YAML::Exception&) {
  }
  if (!info.has_optimizer || !state.IsMap() || !state["train_config"])
    throw net::CheckpointError("checkpoint " + path +
                               " holds no training state (not written by listereo_train, or a final model.pt): "
                               "resume from <output_dir>/checkpoint.pt");
  try {
    c.config = TrainConfig::fromYaml(state["train_config"].as<std::string>(), "checkpoint " + path);
    c.samples = state["samples"].as<std::size_t>();
    c.real_pairs = state["real_pairs"] ? state["real_pairs"].as<std::size_t>() : 0;
    c.elapsed_s = state["elapsed_s"].as<double>();
  } catch (const std::exception& e) {
    throw net::CheckpointError("checkpoint " + path + ": bad training state (" + e.what() + ")");
  }
  return c;
}

Trainer::Trainer(TrainConfig config, net::ModelConfig model_config, TrainingData data, std::ostream& out)
    : config_(std::move(config)), data_(std::move(data)), out_(out) {
  config_.validate();
  model_config.validate();
  const int threads = config_.threads > 0 ? config_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  torch::set_num_threads(threads);
  net::keepFreedMemoryForReuse();  // activations and gradients: the same buffers every step
  device_ = net::resolveDevice(config_.device);
  for (const auto& b : config_.val_baselines) eval::makeBaseline(b);  // an unknown name fails now, not after an epoch

  if (data_.real_pairs.size() > 0 && config_.real_pairs.empty())
    throw std::invalid_argument("Trainer: real stereo pairs given, but real_pairs is empty in the configuration");
  // Fails early, with the numbers, when there is not one full batch per rank.
  steps_per_epoch_ = static_cast<std::int64_t>(epochPlan(0).steps());
  total_steps_ = steps_per_epoch_ * config_.epochs;

  torch::manual_seed(config_.seed);
  net::LiStereoNet model(model_config);
  if (!config_.init_weights.empty()) net::loadCheckpoint(config_.init_weights, model);  // checks the config
  model->to(device_);
  model->train();

  DataParallelOptions dp;
  dp.world_size = config_.world_size;
  dp.rank = config_.rank;
  dp.master_addr = config_.master_addr;
  dp.master_port = config_.master_port;
  dp.backend = config_.backend;
  dp.device = device_;
  dp.timeout = std::chrono::milliseconds(static_cast<std::int64_t>(config_.dist_timeout * 1000));
  parallel_ = std::make_unique<DataParallel>(dp);
  parallel_->broadcastParameters(*model);
  step_ = std::make_unique<TrainingStep>(model, config_, *parallel_);

  if (leader()) {
    out_ << "listereo_train: model " << model_config.name << " (" << model->parameterCount() << " parameters, "
         << (model_config.stereo ? "stereo" : "LiMono") << "), "
         << (config_.mixedSupervision() ? "supervised on " + config_.gt_topic + " mixed with " +
                                            (config_.self_supervised_bags.empty() ? "real stereo pairs" : "self-supervised bags")
             : config_.supervised()     ? "supervised on " + config_.gt_topic
                                        : std::string("self-supervised"))
         << ", "
         << data_.train.size() << " training samples, " << data_.val.size() << " validation frames\n"
         << "  batch " << config_.batch_size << " x " << config_.world_size << " rank(s)"
         << (parallel_->distributed() ? " (" + parallel_->backend() + ")" : "") << ", " << steps_per_epoch_
         << " steps/epoch, " << config_.epochs << " epochs, crop " << config_.crop_width << "x" << config_.crop_height
         << ", LoS " << config_.los << (config_.depth_target == "scan" ? " (L_depth on the whole scan)" : "")
         << ", " << 100 * config_.held_out_fraction << " % of the returns held out (seed " << config_.held_out_seed
         << "), " << threads << " threads on " << device_ << "\n"
         << (config_.init_weights.empty() ? "" : "  weights from " + config_.init_weights + " (fine-tuning)\n")
         << (config_.augmentation.enabled() ? "  augmentation on (aug_* keys, train_config.yaml)\n" : "")
         << (data_.real_pairs.size() > 0 ? "  " + std::to_string(data_.real_pairs.size()) + " real stereo pairs, " +
                                               std::to_string(std::lround(100 * config_.real_pair_share)) +
                                               " % of the batch slots (photometric and smoothness only)\n"
                                         : "")
         << "  loss weights alpha " << config_.alpha << " beta " << config_.beta << " gamma "
         << config_.smoothnessWeight() << "; output " << config_.output_dir << "\n";
  }
}

Trainer::~Trainer() = default;

bool Trainer::leader() const { return config_.rank == 0; }

void Trainer::resume(const std::string& checkpoint) {
  const TrainingCheckpoint stored = readTrainingCheckpoint(checkpoint);
  const std::string changed = config_.differences(stored.config, /*only_fixed_on_resume=*/true);
  if (!changed.empty())
    throw net::CheckpointError("checkpoint " + checkpoint + " was trained with other settings (checkpoint -> now: " +
                               changed + "); resuming would not continue the same run");
  if (stored.samples != data_.train.size())
    throw net::CheckpointError("checkpoint " + checkpoint + " was trained on " + std::to_string(stored.samples) +
                               " samples, the training bags now give " + std::to_string(data_.train.size()));
  if (stored.real_pairs != data_.real_pairs.size())
    throw net::CheckpointError("checkpoint " + checkpoint + " was trained with " + std::to_string(stored.real_pairs) +
                               " real stereo pairs, real_pairs now give " + std::to_string(data_.real_pairs.size()));
  net::loadCheckpoint(checkpoint, step_->model(), &step_->optimizer());  // checks the model config
  steps_ = stored.steps;
  elapsed_s_ = stored.elapsed_s;
  resumed_ = true;
  if (leader())
    out_ << "resumed from " << checkpoint << " at step " << steps_ << " (epoch " << steps_ / steps_per_epoch_ + 1
         << ", " << formatDuration(elapsed_s_) << " trained)\n";
}

data::MixedEpochPlan Trainer::epochPlan(int epoch) const {
  const double share = data_.real_pairs.size() > 0 ? config_.real_pair_share : 0;
  return data::MixedEpochPlan(data_.train.size(), data_.real_pairs.size(), share,
                              static_cast<std::size_t>(config_.batch_size), config_.rank, config_.world_size,
                              config_.seed, epoch);
}

Batch Trainer::loadBatch(int epoch, std::int64_t step_in_epoch) const {
  std::vector<data::TrainingSample> samples;
  for (const data::MixedSlot& slot : epochPlan(epoch).batch(static_cast<std::size_t>(step_in_epoch))) {
    const data::SampleSet& source = slot.secondary ? data_.real_pairs : data_.train;
    samples.push_back(prepareSample(source.read(slot.index), config_, epoch, slot.draw));
  }
  return makeBatch(samples, step_->model()->config().d_max, supervisionOf(config_)).to(device_);
}

void Trainer::save(const std::string& path, bool with_optimizer) {
  if (!leader()) return;
  net::CheckpointMetadata meta;
  meta.data = trainingState(config_, data_.description, data_.train.size(), data_.real_pairs.size(), steps_per_epoch_,
                            elapsed_s_);
  meta.steps = steps_;
  meta.epoch = steps_ / steps_per_epoch_;
  meta.revision = "listereo_train";
  net::saveCheckpoint(path, step_->model(), meta, with_optimizer ? &step_->optimizer() : nullptr);
}

void Trainer::validateEpoch(int epoch) {
  if (!leader() || data_.val.size() == 0) return;
  const auto t0 = Clock::now();
  ValidationOptions options;
  options.max_frames = static_cast<std::size_t>(config_.val_max_frames);
  options.device = config_.device;
  options.threads = config_.threads;
  if (baseline_records_.empty()) options.baselines = config_.val_baselines;
  std::vector<ValidationRecord> records = validate(step_->model(), data_.val, options);
  for (auto& r : records)
    if (r.method != "listereo") baseline_records_.push_back(r);
  if (options.baselines.empty()) records.insert(records.end(), baseline_records_.begin(), baseline_records_.end());
  for (auto& r : records) {
    r.step = steps_;
    r.epoch = epoch + 1;
    log_->add(r);
  }
  const ValidationRecord& mine = records.front();
  out_ << "validation after epoch " << epoch + 1 << " (" << mine.frames << " frames, " << mine.protocol
       << "): RMSE " << std::lround(mine.metrics.rmse_mm) << " mm, MAE " << std::lround(mine.metrics.mae_mm)
       << " mm, iRMSE " << mine.metrics.irmse_km << " 1/km";
  if (!std::isnan(mine.no_surface_below_30m))
    out_ << ", sky given a depth < 30 m " << 100 * mine.no_surface_below_30m << " %";
  for (std::size_t i = 1; i < records.size(); ++i)
    out_ << "; " << records[i].method << " RMSE " << std::lround(records[i].metrics.rmse_mm) << " mm";
  out_ << "  [" << formatDuration(secondsSince(t0)) << "]\n" << std::flush;
}

TrainOutcome Trainer::run(const std::function<bool()>& stop_requested) {
  if (leader()) {
    log_ = std::make_unique<TrainingLog>(config_.output_dir, resumed_ ? steps_ : -1);
    // What a killed run left (kill -9, a second SIGINT) goes now, not at the first save.
    for (const std::string& target : {checkpointPath(), modelPath()}) util::removeStaleTemporaries(target);
  }
  const std::int64_t last =
      config_.max_steps > 0 ? std::min<std::int64_t>(total_steps_, config_.max_steps) : total_steps_;
  Progress progress(total_steps_, config_.epochs, steps_per_epoch_,
                    static_cast<std::size_t>(config_.batch_size * config_.world_size));
  TrainOutcome outcome;

  const auto fetch = [this](std::int64_t step) {
    return std::async(std::launch::async, [this, step] {
      return loadBatch(static_cast<int>(step / steps_per_epoch_), step % steps_per_epoch_);
    });
  };
  std::future<Batch> next;
  if (steps_ < last) next = fetch(steps_);
  while (steps_ < last) {
    const auto t0 = Clock::now();
    const int epoch = static_cast<int>(steps_ / steps_per_epoch_);
    Batch batch = next.get();
    // Prepare the next batch while this one trains (reading and cropping overlap the compute).
    if (steps_ + 1 < last) next = fetch(steps_ + 1);
    const StepLosses losses = step_->computeGradients(batch, stop_requested());
    if (!std::isfinite(losses.total))
      throw std::runtime_error("training diverged: the loss is " + std::to_string(losses.total) + " at step " +
                               std::to_string(steps_ + 1) + " (lower learning_rate; the last checkpoint is " +
                               checkpointPath() + ")");
    const double lr = config_.learningRateAt(epoch);
    step_->apply(lr);
    ++steps_;
    const double dt = secondsSince(t0);
    elapsed_s_ += dt;
    progress.addStep(dt);

    if (leader()) {
      StepRecord r{steps_, epoch + 1, lr, losses.total, losses.depth, losses.photometric, losses.smooth,
                   static_cast<double>(config_.batch_size * config_.world_size) / dt, elapsed_s_, losses.validity};
      log_->add(r);
      if (steps_ % config_.log_every == 0 || steps_ == 1 || steps_ == last) out_ << progress.line(r) << "\n" << std::flush;
    }
    if (steps_ % steps_per_epoch_ == 0) validateEpoch(epoch);
    if (losses.stop) {
      if (next.valid()) next.wait();
      save(checkpointPath(), true);
      if (leader()) {
        log_->writePlot(plotPath());
        out_ << "stopped at step " << steps_ << ": checkpoint " << checkpointPath() << " (continue with --resume "
             << checkpointPath() << ")\n";
      }
      return {TrainOutcome::Status::kStopped, steps_, checkpointPath()};
    }
    if (config_.checkpoint_every > 0 && steps_ % config_.checkpoint_every == 0 && steps_ < last) {
      // A periodic save that fails (full disk) costs progress, not the run: say so and train on; the
      // next save tries again. Saves at a stop or at the end still throw (nothing would keep the state).
      try {
        save(checkpointPath(), true);
        if (leader()) out_ << "checkpoint " << checkpointPath() << " at step " << steps_ << "\n";
      } catch (const net::CheckpointError& e) {
        if (leader())
          out_ << "checkpoint at step " << steps_ << " FAILED: " << e.what() << "; training continues, the next "
               << "save is at step " << steps_ + config_.checkpoint_every << "\n" << std::flush;
      }
    }
  }
  save(checkpointPath(), true);
  outcome.steps = steps_;
  outcome.checkpoint = checkpointPath();
  outcome.status = steps_ >= total_steps_ ? TrainOutcome::Status::kFinished : TrainOutcome::Status::kStepLimit;
  if (outcome.status == TrainOutcome::Status::kFinished) save(modelPath(), false);
  if (leader()) {
    log_->writePlot(plotPath());
    out_ << (outcome.status == TrainOutcome::Status::kFinished ? "finished: " : "step limit reached: ") << steps_
         << " steps in " << formatDuration(elapsed_s_) << "; checkpoint " << checkpointPath()
         << (outcome.status == TrainOutcome::Status::kFinished ? ", model " + modelPath() : std::string()) << ", logs "
         << log_->trainLogPath() << ", " << log_->valLogPath() << ", plot " << plotPath() << "\n";
  }
  return outcome;
}

}  // namespace listereo::train
