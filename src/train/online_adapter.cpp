#include "listereo/train/online_adapter.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "listereo/net/inference_copy.h"
#include "listereo/util/atomic_file.h"

namespace listereo::train {
namespace {

data::TrainingSample copyOf(const data::TrainingSample& s) {
  data::TrainingSample c = s;  // the node reuses its buffers: the adapter keeps its own pixels
  c.left = s.left.clone();
  c.right = s.right.clone();
  c.sparse = s.sparse.clone();
  c.gt = cv::Mat();  // never ground truth: online frames have none, and the adapter must not see any
  c.sparse_target = s.sparse_target.clone();
  c.rings = s.rings.clone();
  return c;
}

// A plain copy of the network (float32, NCHW, eval mode) on its device.
net::LiStereoNet plainCopy(const net::LiStereoNet& m) {
  return net::inferenceCopy(m, net::InferenceLayout{false, net::Precision::float32});
}

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

OnlineAdapter::OnlineAdapter(const net::LiStereoNet& start, OnlineAdaptationOptions options, Publish publish, Log log)
    : options_(std::move(options)), publish_(std::move(publish)), log_(std::move(log)) {
  if (!start) throw std::invalid_argument("online adaptation: the model is null");
  if (options_.period < 1 || options_.threads < 1 || options_.queue_size < 1 || options_.publish_every < 1 ||
      options_.save_period_s < 0)
    throw std::invalid_argument(
        "online adaptation: period, threads, queue size and publish_every must be >= 1, the save period >= 0");
  if (options_.adaptation.train.threads != 0)
    throw std::invalid_argument("online adaptation: set its threads, not adaptation.train.threads");
  if (!(options_.adaptation.divergence_ratio > 1))
    throw std::invalid_argument("online adaptation: divergence_ratio must be > 1");
  if (!options_.output.empty() && !options_.model_path.empty())
    refuseOverwritingTheStartingWeights(options_.model_path, options_.output);
  // Found now, not at the first save (by default 300 s on): a missing or read-only folder.
  if (!options_.output.empty()) {
    try {
      util::requireWritable(options_.output, "online adaptation: the output");
    } catch (const util::FileWriteError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  if (!publish_) publish_ = [](const net::LiStereoNet&) {};
  if (!log_) log_ = [](const std::string&) {};
  start_ = plainCopy(start);
  last_save_s_ = nowSeconds();

  // The thread sets its own intra-op count; this thread then puts the process-wide default back
  // (with OpenMP each thread keeps the count it set: see the header).
  const int inference_threads = torch::get_num_threads();
  thread_ = std::thread([this] {
    torch::set_num_threads(options_.threads);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      threads_set_ = true;
    }
    wake_.notify_all();
    run();
  });
  {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [this] { return threads_set_; });
  }
  torch::set_num_threads(inference_threads);
}

OnlineAdapter::~OnlineAdapter() { stop(); }

bool OnlineAdapter::offer(const data::TrainingSample& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_ || ++state_.offered % options_.period != 0) return false;
  // Without returns the guard has nothing to judge the step by (its L1 is 0 for any weights).
  if (frame.sparse.empty() || cv::countNonZero(frame.sparse > 0) == 0) {
    ++state_.without_lidar;
    return false;
  }
  if (queue_.size() >= options_.queue_size) {
    ++state_.dropped;
    return false;
  }
  queue_.push_back(copyOf(frame));
  wake_.notify_all();
  return true;
}

OnlineAdapterState OnlineAdapter::state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return state_;
}

void OnlineAdapter::run() {
  for (;;) {
    data::TrainingSample frame;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    try {
      adapt(frame);
    } catch (const std::exception& e) {  // a frame it cannot use (size, no LiDAR): the node goes on
      fail(std::string("online adaptation: frame skipped: ") + e.what());
    }
  }
}

void OnlineAdapter::makeAdapter(const data::TrainingSample& frame) {
  adapter_ = std::make_unique<Adapter>(plainCopy(start_), AdaptationData::inMemory({frame}, "online"),
                                       options_.adaptation, adapter_log_);
}

void OnlineAdapter::adapt(const data::TrainingSample& frame) {
  if (!adapter_) makeAdapter(frame);
  const double t0 = nowSeconds();
  std::int64_t steps = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    steps = state_.steps;
  }
  const StepLosses losses = adapter_->step(frame, steps);
  const double dt = nowSeconds() - t0;
  ++steps;
  ++unsaved_steps_;
  last_frame_ = frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.steps = steps;
    state_.last_loss = losses.total;
    state_.seconds_per_step += (dt - state_.seconds_per_step) / static_cast<double>(steps);
  }
  if (!std::isfinite(losses.total)) {
    revert(frame, "diverged at step " + std::to_string(steps) + ": the loss is " + std::to_string(losses.total));
    return;
  }
  if (steps % options_.publish_every != 0 || !check(frame)) return;
  publish_(adapter_->model());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++state_.published;
  }
  if (options_.save_period_s > 0 && nowSeconds() - last_save_s_ >= options_.save_period_s) save();
}

bool OnlineAdapter::check(const data::TrainingSample& frame) {
  const double l1 = adapter_->errorOn(frame), start_l1 = adapter_->errorOn(frame, start_);
  std::int64_t steps = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.last_l1_m = l1;
    state_.start_l1_m = start_l1;
    steps = state_.steps;
  }
  const auto why = divergence(steps, l1, start_l1, options_.adaptation.divergence_ratio);
  if (!why) return true;
  revert(frame, *why);
  return false;
}

void OnlineAdapter::revert(const data::TrainingSample& frame, const std::string& why) {
  makeAdapter(frame);  // the starting weights and a fresh optimiser (its moments came from the diverged steps)
  publish_(start_);
  unsaved_steps_ = 0;  // the file keeps the last weights that passed the guard
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++state_.reverts;
    ++state_.published;
    state_.last_revert = why;
  }
  log_("online adaptation: " + why + "; reverted to the starting weights");
}

void OnlineAdapter::save() {
  if (options_.output.empty() || !adapter_ || unsaved_steps_ == 0) return;
  last_save_s_ = nowSeconds();
  OnlineAdapterState s = state();
  net::CheckpointMetadata meta = options_.metadata;
  std::ostringstream what;
  what.precision(3);
  what << "adapted online: " << s.steps << " steps, " << s.reverts << " reverts, L1 on the frame's own LiDAR "
       << s.start_l1_m << " -> " << s.last_l1_m << " m at the last check";
  meta.data = what.str() + (meta.data.empty() ? "" : "\n" + meta.data);
  meta.steps += s.steps;
  meta.date.clear();  // saveWeights stamps it
  meta.revision = "listereo online adaptation";
  try {
    net::saveWeights(options_.output, adapter_->model(), meta);  // atomic: a failed write keeps the old file
    unsaved_steps_ = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    ++state_.saves;
  } catch (const std::exception& e) {
    fail(std::string("online adaptation: not saved: ") + e.what());
  }
}

void OnlineAdapter::fail(const std::string& what) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_.last_error = what;
  }
  log_(what);
}

void OnlineAdapter::stop() {
  std::lock_guard<std::mutex> stop_lock(stop_mutex_);
  if (stopped_) return;
  stopped_ = true;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  try {
    if (adapter_ && unsaved_steps_ > 0 && !options_.output.empty() && check(last_frame_)) save();
  } catch (const std::exception& e) {
    fail(std::string("online adaptation: not saved at shutdown: ") + e.what());
  }
}

}  // namespace listereo::train
