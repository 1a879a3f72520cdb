#include "input_watchdog.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace listereo::nodelets {

InputWatchdog::InputWatchdog(std::vector<std::string> names, std::size_t queue_size, double window)
    : names_(std::move(names)),
      queue_size_(queue_size),
      window_(window),
      since_set_(names_.size(), 0),
      ever_(names_.size(), false) {}

void InputWatchdog::received(std::size_t i, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (i >= names_.size()) throw std::out_of_range("InputWatchdog: no input " + std::to_string(i));
  ++since_set_[i];
  ever_[i] = true;
  if (first_ < 0) first_ = now;
}

void InputWatchdog::synchronized(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::fill(since_set_.begin(), since_set_.end(), 0);
  last_set_ = now;
  first_ = -1;
}

std::string InputWatchdog::check(double now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t most = names_.empty() ? 0 : *std::max_element(since_set_.begin(), since_set_.end());
  // Nothing is overdue until an input overflowed the synchronizer's queue, for longer than the window.
  if (most <= queue_size_ || first_ < 0 || now - std::max(first_, last_set_) < window_) return "";
  std::ostringstream s;
  s << "inputs arrive but no synchronized set for " << static_cast<int>(now - std::max(first_, last_set_))
    << " s; messages since the last set: ";
  std::string missing;
  for (std::size_t i = 0; i < names_.size(); ++i) {
    s << (i ? ", " : "") << names_[i] << " " << since_set_[i];
    if (since_set_[i] == 0)
      missing += (missing.empty() ? "" : ", ") + names_[i] + (ever_[i] ? "" : " (never received)");
  }
  s << "; missing: " << (missing.empty() ? "none: stamps too far apart?" : missing)
    << " (check the remappings, approximate_sync and max_interval)";
  return s.str();
}

}  // namespace listereo::nodelets
