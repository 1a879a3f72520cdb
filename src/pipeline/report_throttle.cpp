#include "listereo/pipeline/report_throttle.h"

namespace listereo::pipeline {

std::string problemKey(const std::string& message) {
  std::string key;
  for (const char c : message)
    if (c < '0' || c > '9') key += c;
  return key;
}

bool ReportThrottle::admit(const std::string& stage, const std::string& key, double now, double period) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto last = last_.find(key);
  if (last != last_.end() && now - last->second < period) return false;
  Window& w = stages_[stage];  // stages are the node's own names: a handful
  if (!w.open || now - w.start >= period) w = Window{now, 0, true};
  if (w.count >= per_stage_) return false;
  ++w.count;
  if (last_.size() >= 256) last_.clear();  // keys come from messages: keep the map bounded
  last_[key] = now;
  return true;
}

}  // namespace listereo::pipeline
