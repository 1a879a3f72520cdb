#pragma once
/// @file Online adaptation: a background thread fine-tunes a copy of the inference network on every
/// k-th frame a node receives (one self-supervised step of the Adapter per taken frame), checks it on
/// that frame's own LiDAR returns against the starting weights before each publish, hands guarded
/// weights to the inference side (Engine::publish) and saves them atomically now and then.
///
/// Threads: LibTorch's intra-op thread count is process-wide by default. The adapter thread sets its
/// own count (`threads`) and then puts the process-wide default back, so the Engine keeps its count.
/// With LibTorch's OpenMP backend (Debian's) the count is per calling thread, so `threads` bounds the
/// adapter's parallel work; with a native thread pool backend the pool is shared and the adapter
/// runs on the Engine's count. Either way the CPU cost is set by `period` (frames per step).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>

#include "listereo/data/training_sample.h"
#include "listereo/net/checkpoint.h"
#include "listereo/net/listereo_net.h"
#include "listereo/train/adaptation.h"

namespace listereo::train {

struct OnlineAdaptationOptions {
  /// Loss, Adam, crop (the paper's 1024x256, clamped to the images) and the guard's divergence_ratio;
  /// steps, max_seconds, check_every and probe_samples are not used (see publish_every). Its
  /// train.threads must be 0: the count is `threads` below.
  AdaptationOptions adaptation;
  int period = 10;              ///< every period-th offered frame is taken for a step
  int threads = 1;              ///< intra-op threads of the adapter thread (see the file comment)
  std::size_t queue_size = 2;   ///< taken frames waiting for a step; a full queue drops the new frame
  int publish_every = 5;        ///< steps between guard checks, each followed by a publish when it passes
  double save_period_s = 300;   ///< [s] between saves of the guarded weights; 0 = on stop() only
  std::string output;           ///< the adapted weights' file (net::saveWeights); empty = never saved
  std::string model_path;       ///< the starting weights' file: `output` may not be it
  net::CheckpointMetadata metadata;  ///< written with the adapted weights (their config is the model's)
};

/// What the adapter has done so far (for FusionStats and /diagnostics).
struct OnlineAdapterState {
  std::int64_t offered = 0;    ///< frames offered
  std::int64_t dropped = 0;    ///< taken frames dropped: the queue was full
  std::int64_t without_lidar = 0;  ///< period-th frames not taken: no LiDAR return to guard the step with
  std::int64_t steps = 0;      ///< optimiser steps since the start (reverted ones included)
  std::int64_t published = 0;  ///< weights handed to inference
  std::int64_t reverts = 0;    ///< times the guard put the starting weights back
  std::int64_t saves = 0;      ///< adapted files written
  double last_loss = 0;        ///< the last step's total loss
  double last_l1_m = 0;        ///< [m] at the last check: the adapted weights' L1 on the frame's returns
  double start_l1_m = 0;       ///< [m] ... and the starting weights' on the same frame
  double seconds_per_step = 0; ///< [s] wall clock of a step, the mean so far
  std::string last_revert;     ///< why the last revert happened (empty: none)
  std::string last_error;      ///< the last failure (a frame the adapter could not use, a save)
};

class OnlineAdapter {
 public:
  /// Receives guarded weights (the adapter's network, as trained) from the adapter thread.
  using Publish = std::function<void(const net::LiStereoNet&)>;

  /// Starts the thread. `start` (the weights the Engine runs, as trained, on the device to adapt on)
  /// is copied: the caller's network is left as it is. @throws std::invalid_argument for bad options,
  /// `output` being `model_path`, or `output` not writable (its folder missing or read-only: probed
  /// with a temporary, util/atomic_file.h)
  /// Lines for the user's log (from the adapter thread, or stop()'s caller).
  using Log = std::function<void(const std::string&)>;

  OnlineAdapter(const net::LiStereoNet& start, OnlineAdaptationOptions options, Publish publish, Log log);
  /// stop()
  ~OnlineAdapter();

  /// Counts the frame and, when it is a period-th one with LiDAR returns, copies it into the queue;
  /// never waits for the adapter (a full queue drops the frame). Returns whether it was queued.
  bool offer(const data::TrainingSample& frame);

  /// Ends the thread after its current step; checks the weights and saves them when `output` is set
  /// and a step was taken since the last save. Idempotent.
  void stop();

  OnlineAdapterState state() const;

 private:
  void run();
  void adapt(const data::TrainingSample& frame);
  // The guard on `frame`; reverts when it fails. Returns whether the weights passed.
  bool check(const data::TrainingSample& frame);
  void revert(const data::TrainingSample& frame, const std::string& why);
  void makeAdapter(const data::TrainingSample& frame);
  void save();
  void fail(const std::string& what);

  OnlineAdaptationOptions options_;
  Publish publish_;
  Log log_;
  std::ostringstream adapter_log_;       // Adapter::run's log, which the online adapter does not call
  net::LiStereoNet start_{nullptr};      // the starting weights, eval mode
  std::unique_ptr<Adapter> adapter_;     // made on the first frame (it needs the image size)
  data::TrainingSample last_frame_;      // the frame of the last step (stop()'s check)
  std::int64_t unsaved_steps_ = 0;
  double last_save_s_ = 0;               // [s] since the start, at the last save

  mutable std::mutex mutex_;  // guards queue_, state_, stopping_
  std::condition_variable wake_;
  std::deque<data::TrainingSample> queue_;
  OnlineAdapterState state_;
  bool stopping_ = false;
  bool threads_set_ = false;  // the thread has set its intra-op count
  std::thread thread_;
  std::mutex stop_mutex_;
  bool stopped_ = false;
};

}  // namespace listereo::train
