#pragma once
/// @file The training loop: epochs of steps over the rank's shard of the training samples, the
/// learning-rate schedule, progress on the terminal, train_log.csv / val_log.csv / curves.png,
/// validation after every epoch, checkpoints every N steps, at the end and when asked to stop,
/// and an exact resume from a checkpoint (same data order, weights, Adam state and schedule).
///
/// Files in config.output_dir: checkpoint.pt (latest, with optimizer state: what --resume reads),
/// model.pt (the final weights, for listereo_eval and the nodelet), the logs and curves.png.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>

#include "listereo/data/mixed_epoch_order.h"
#include "listereo/data/sample_set.h"
#include "listereo/net/model_config.h"
#include "listereo/train/train_config.h"
#include "listereo/train/training_log.h"
#include "listereo/train/training_step.h"

namespace listereo::train {

/// What to train on and validate with.
struct TrainingData {
  data::SampleSet train;
  data::SampleSet val;      ///< may be empty: no validation
  std::string description;  ///< stored in checkpoints ("2 bags: a.bag (120 frames), ...")
  /// Real stereo pairs without LiDAR or ground truth (train/real_pair_samples.h): real_pair_share of
  /// each batch, photometric and smoothness terms only; never validated. May be empty.
  data::SampleSet real_pairs;
};

/// The settings and position stored in a checkpoint written by the trainer.
struct TrainingCheckpoint {
  TrainConfig config;
  net::ModelConfig model;
  std::int64_t steps = 0;      ///< optimiser steps taken
  std::size_t samples = 0;     ///< training samples the run was planned over
  std::size_t real_pairs = 0;  ///< real stereo pairs mixed in (0 in checkpoints from before them)
  double elapsed_s = 0;        ///< training time so far
};

/// @throws net::CheckpointError when the file is missing or corrupt, or was not written by the
///         trainer (no training state or optimizer state: e.g. a model.pt)
TrainingCheckpoint readTrainingCheckpoint(const std::string& path);

struct TrainOutcome {
  enum class Status { kFinished, kStopped, kStepLimit } status = Status::kFinished;
  std::int64_t steps = 0;  ///< optimiser steps taken in total
  std::string checkpoint;  ///< the last checkpoint written
};

class Trainer {
 public:
  /// Builds the model (weights from config.seed), the optimiser and, for world_size > 1, joins the
  /// process group (rank 0's weights are broadcast to all).
  /// @param out progress and messages (rank 0 writes, the others stay quiet)
  /// @throws std::invalid_argument for a bad configuration or too few samples for one batch per rank
  Trainer(TrainConfig config, net::ModelConfig model_config, TrainingData data, std::ostream& out);
  ~Trainer();

  /// Continues from a checkpoint written by a trainer with the same data, model and optimisation
  /// settings. @throws net::CheckpointError naming the file and what does not match
  void resume(const std::string& checkpoint);

  /// Trains until the last epoch (or max_steps) or until `stop_requested` returns true on any rank;
  /// then writes checkpoint.pt (and, at the end, model.pt and curves.png).
  /// @throws std::runtime_error for a non-finite loss, net::CheckpointError when a save fails
  ///         (the previous checkpoint stays intact)
  TrainOutcome run(const std::function<bool()>& stop_requested);

  std::int64_t steps() const { return steps_; }
  std::int64_t stepsPerEpoch() const { return steps_per_epoch_; }
  std::int64_t totalSteps() const { return total_steps_; }
  std::string checkpointPath() const { return config_.output_dir + "/checkpoint.pt"; }
  std::string modelPath() const { return config_.output_dir + "/model.pt"; }
  std::string plotPath() const { return config_.output_dir + "/curves.png"; }
  const TrainConfig& config() const { return config_; }
  TrainingStep& trainingStep() { return *step_; }

  /// The prepared samples (crop, LoS) of one step of one epoch on this rank, as a batch on the
  /// model's device: a function of (seed, epoch, step, rank) only. With real pairs, the batch's
  /// last slots are theirs (data/mixed_epoch_order.h).
  Batch loadBatch(int epoch, std::int64_t step_in_epoch) const;

 private:
  data::MixedEpochPlan epochPlan(int epoch) const;
  void save(const std::string& path, bool with_optimizer);
  void validateEpoch(int epoch);
  bool leader() const;

  TrainConfig config_;
  TrainingData data_;
  std::ostream& out_;
  torch::Device device_ = torch::kCPU;
  std::unique_ptr<DataParallel> parallel_;
  std::unique_ptr<TrainingStep> step_;
  std::unique_ptr<TrainingLog> log_;
  std::int64_t steps_ = 0, steps_per_epoch_ = 0, total_steps_ = 0;
  double elapsed_s_ = 0;
  bool resumed_ = false;
  std::vector<ValidationRecord> baseline_records_;  ///< baselines do not change: scored once
};

}  // namespace listereo::train
