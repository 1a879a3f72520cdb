#include "listereo/net/profiler.h"

#include "listereo/net/stage_clock.h"

namespace listereo::net {
namespace {
thread_local ForwardProfiler* t_active = nullptr;
}

ForwardProfiler::ForwardProfiler(const c10::Device& device) : previous_(t_active), device_(device) { t_active = this; }
ForwardProfiler::~ForwardProfiler() { t_active = previous_; }

ForwardProfiler* ForwardProfiler::active() { return t_active; }

StageStats& ForwardProfiler::stage(const std::string& name) {
  for (auto& s : stages_)
    if (s.name == name) return s;
  stages_.push_back({name});
  return stages_.back();
}

double ForwardProfiler::totalMacs() const {
  double sum = 0;
  for (const auto& s : stages_) sum += s.macs;
  return sum;
}

double ForwardProfiler::totalMs() const {
  double sum = 0;  // LiStereoNet's stages do not nest, so their times add up
  for (const auto& s : stages_) sum += s.ms;
  return sum;
}

void addMacs(double macs) {
  ForwardProfiler* p = t_active;
  if (!p) return;
  if (p->open_.empty()) {
    p->stage("other").macs += macs;
  } else {
    p->stages_[p->open_.back()].macs += macs;
  }
}

StageScope::StageScope(const char* name) : profiler_(t_active) {
  if (!profiler_) return;
  StageStats& s = profiler_->stage(name);
  index_ = static_cast<std::size_t>(&s - profiler_->stages_.data());
  ++s.calls;
  profiler_->open_.push_back(index_);
  synchronizeDevice(profiler_->device_);  // the earlier stages' work is not this one's
  start_ = std::chrono::steady_clock::now();
}

StageScope::~StageScope() {
  if (!profiler_) return;
  synchronizeDevice(profiler_->device_);
  const auto end = std::chrono::steady_clock::now();
  profiler_->stages_[index_].ms += std::chrono::duration<double, std::milli>(end - start_).count();
  profiler_->open_.pop_back();
}

}  // namespace listereo::net
