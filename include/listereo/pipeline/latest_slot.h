#pragma once
/// @file A one-slot "latest value" queue between a producer (a ROS callback) and a worker thread.
/// A value put while another waits replaces it and counts as dropped, so a slow consumer sees
/// bounded latency (at most one frame waits) instead of an ever-growing backlog.

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>

namespace listereo::pipeline {

template <class T>
class LatestSlot {
 public:
  /// Stores `value`; a value still waiting is discarded and counted. Never blocks for long.
  void put(T value) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (value_) ++dropped_;
      value_ = std::move(value);
    }
    cv_.notify_one();
  }

  /// Waits for a value (or close()); returns nothing once closed.
  std::optional<T> take() {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait(lock, [&] { return value_.has_value() || closed_; });
    if (closed_) return std::nullopt;
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }

  /// The waiting value, if any, without waiting (e.g. the latest settings, taken between frames).
  std::optional<T> tryTake() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }

  /// Wakes the consumer for good (shutdown); a waiting value is discarded (and counted).
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
      if (value_) ++dropped_;
      value_.reset();
    }
    cv_.notify_all();
  }

  std::uint64_t dropped() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::optional<T> value_;
  std::uint64_t dropped_ = 0;
  bool closed_ = false;
};

}  // namespace listereo::pipeline
