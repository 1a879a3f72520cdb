#pragma once
/// @file Two copies of the inference network for a node that adapts while it infers (online
/// adaptation): frames run on the front copy; new weights go into the back copy, which no frame
/// uses, and the two swap between frames. Inference never waits for the writer and never runs on
/// half-written weights.

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>

#include "listereo/net/inference_copy.h"
#include "listereo/net/listereo_net.h"

namespace listereo::net {

class DoubleBufferedModel {
 public:
  /// Both copies from `model`, laid out as the Engine runs them (inferenceCopy with `layout`).
  DoubleBufferedModel(const LiStereoNet& model, const InferenceLayout& layout);

  /// The front copy for one frame: it stays whole and unchanged while the lease lives.
  class Lease {
   public:
    Lease(Lease&& other) noexcept : owner_(other.owner_), slot_(other.slot_) { other.owner_ = nullptr; }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Lease& operator=(Lease&&) = delete;
    ~Lease();
    LiStereoNet& model() const;
    /// publish() calls before this copy was written (0 = the initial weights).
    std::uint64_t version() const;

   private:
    friend class DoubleBufferedModel;
    Lease(DoubleBufferedModel* owner, int slot) : owner_(owner), slot_(slot) {}
    DoubleBufferedModel* owner_;
    int slot_;
  };

  /// Lock-free; never waits for publish().
  Lease acquire();

  /// Writes `weights` (a network of the same config, e.g. the adapter's) into the back copy, once
  /// the frames still running on it (begun before the previous swap) have ended, then makes it the
  /// front. Publishers are serialised; only they ever wait.
  void publish(const LiStereoNet& weights);

  /// publish() calls so far.
  std::uint64_t version() const { return version_.load(); }

 private:
  InferenceLayout layout_;
  std::array<LiStereoNet, 2> copies_{LiStereoNet{nullptr}, LiStereoNet{nullptr}};
  std::array<std::uint64_t, 2> versions_{0, 0};
  std::array<std::atomic<int>, 2> users_{};  // leases held on each copy
  std::atomic<int> front_{0};
  std::atomic<std::uint64_t> version_{0};
  std::mutex publish_;
};

}  // namespace listereo::net
