#pragma once
/// @file The training logs: train_log.csv (one row per step, every loss term), val_log.csv (one
/// row per validation and method) and, at the end, curves.png (loss terms over steps, validation
/// RMSE over epochs). Rows are flushed as they are written, so a killed run leaves valid files.

#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "listereo/core/metrics.h"

namespace listereo::train {

struct StepRecord {
  std::int64_t step = 0;  ///< global step, 1-based (the count of optimiser steps taken)
  int epoch = 0;          ///< 1-based
  double learning_rate = 0;
  double total = 0, depth = 0, photometric = 0, smooth = 0;  ///< mean over the ranks' batches
  double samples_per_s = 0;  ///< all ranks together
  double elapsed_s = 0;      ///< training time since the run began (over resumes)
  double validity = 0;       ///< the validity head's loss (0 without a head)
};

struct ValidationRecord {
  std::int64_t step = 0;
  int epoch = 0;
  std::string method;    ///< "listereo" (the model being trained) or a baseline's name
  std::string protocol;  ///< ground_truth | held_out_lidar (| both, for mixed bags)
  std::size_t frames = 0;
  DepthMetrics metrics;  ///< per image, averaged over images
  /// #34: of the no-surface (sky) pixels of the frames that mark them, the share given a finite depth below
  /// 30 m (invented geometry a planner would brake for); NaN when no frame marks any.
  double no_surface_below_30m = std::numeric_limits<double>::quiet_NaN();
};

class TrainingLog {
 public:
  /// Opens the logs in `dir`. keep_until_step < 0: new files. Otherwise the rows of steps up to
  /// keep_until_step are kept (a resumed run: later rows belong to steps the checkpoint has not
  /// seen and will be run again) and new rows are appended.
  /// @throws std::runtime_error when a file cannot be written or an existing one cannot be parsed.
  TrainingLog(const std::string& dir, std::int64_t keep_until_step);
  ~TrainingLog();
  TrainingLog(const TrainingLog&) = delete;
  TrainingLog& operator=(const TrainingLog&) = delete;

  void add(const StepRecord& r);
  void add(const ValidationRecord& r);
  const std::vector<StepRecord>& steps() const { return steps_; }
  const std::vector<ValidationRecord>& validations() const { return validations_; }

  /// curves.png: one panel per loss term (every step, and a moving average) and the validation
  /// RMSE per method. @throws std::runtime_error when it cannot be written.
  void writePlot(const std::string& path) const;

  std::string trainLogPath() const { return dir_ + "/train_log.csv"; }
  std::string valLogPath() const { return dir_ + "/val_log.csv"; }

  /// Parses a train_log.csv (for tests and tools). @throws std::runtime_error on a bad file.
  static std::vector<StepRecord> readSteps(const std::string& path);
  static std::vector<ValidationRecord> readValidations(const std::string& path);

 private:
  std::string dir_;
  std::FILE* train_ = nullptr;
  std::FILE* val_ = nullptr;
  std::vector<StepRecord> steps_;
  std::vector<ValidationRecord> validations_;
};

}  // namespace listereo::train
