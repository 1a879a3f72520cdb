#pragma once
/// @file Per-stage wall time and multiply-accumulate counts of one forward pass.
///
/// The network's layers report the MACs of what they just computed, from the actual tensor
/// shapes (ConvLayer: output elements x in/groups x kh x kw; the correlation; the soft argmax),
/// and LiStereoNet wraps its stages in StageScope. Both are no-ops unless a ForwardProfiler is
/// alive on the calling thread, so inference pays one thread-local pointer test per layer.

#include <chrono>
#include <string>
#include <vector>

#include <c10/core/Device.h>

namespace listereo::net {

/// One stage of the forward pass (e.g. "image_branch", "correlation", "decoder").
struct StageStats {
  std::string name;
  double ms = 0;     ///< wall time [ms], summed over calls (on CUDA, the device synchronised at both ends)
  double macs = 0;   ///< multiply-accumulates, summed over calls
  int calls = 0;
};

/// Collects StageStats while alive (RAII); not copyable; one per thread at a time.
class ForwardProfiler {
 public:
  /// @param device the forward pass's: on CUDA each StageScope synchronises it at its start and its end
  ///        (stage_clock.h), so that a stage's time is its kernels' and not their launches'
  explicit ForwardProfiler(const c10::Device& device = c10::kCPU);
  ~ForwardProfiler();
  ForwardProfiler(const ForwardProfiler&) = delete;
  ForwardProfiler& operator=(const ForwardProfiler&) = delete;

  /// Stages in order of first appearance; MACs outside any stage are under "other".
  const std::vector<StageStats>& stages() const { return stages_; }
  double totalMacs() const;
  double totalMs() const;
  /// 2 x MACs / 1e9: the usual GFLOPs of a forward pass.
  double gflops() const { return 2.0 * totalMacs() / 1e9; }
  void clear() { stages_.clear(); }

  /// The profiler active on this thread, or nullptr.
  static ForwardProfiler* active();

 private:
  friend class StageScope;
  friend void addMacs(double macs);
  StageStats& stage(const std::string& name);

  std::vector<StageStats> stages_;
  std::vector<std::size_t> open_;  ///< indices of the open (nested) stages
  ForwardProfiler* previous_ = nullptr;
  c10::Device device_;
};

/// Adds `macs` to the innermost open stage of the active profiler (if any).
void addMacs(double macs);

/// Times the enclosed code as stage `name` (nested scopes: time counts in each, MACs in the innermost).
class StageScope {
 public:
  explicit StageScope(const char* name);
  ~StageScope();
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  ForwardProfiler* profiler_;
  std::size_t index_ = 0;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace listereo::net
