#include "listereo/pipeline/input_watchdog.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace listereo::pipeline {

InputWatchdog::InputWatchdog(std::vector<std::string> names, double window)
    : names_(std::move(names)),
      window_(window),
      last_(names_.size(), -1.0),
      since_set_(names_.size(), 0),
      first_since_set_(names_.size(), -1.0) {}

void InputWatchdog::listening(bool on, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!on) {
    armed_ = -1;
    unarmed_first_ = -1;
    return;
  }
  if (armed_ >= 0) return;
  armed_ = unarmed_first_ >= 0 && unarmed_first_ > now - window_ ? std::min(unarmed_first_, now) : now;
  unarmed_first_ = -1;
  last_set_ = -1;
  std::fill(since_set_.begin(), since_set_.end(), 0);
  std::fill(first_since_set_.begin(), first_since_set_.end(), -1.0);
  // Messages from just before arming count (the subscription precedes the first check); stragglers
  // of an earlier subscription do not make an input look stopped.
  for (double& t : last_)
    if (t < armed_ - window_) t = -1;
}

void InputWatchdog::received(std::size_t i, double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (i >= names_.size()) throw std::out_of_range("InputWatchdog: no input " + std::to_string(i));
  last_[i] = now;
  if (armed_ < 0 && unarmed_first_ < 0) unarmed_first_ = now;
  if (since_set_[i]++ == 0) first_since_set_[i] = now;
}

void InputWatchdog::synchronized(double now) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::fill(since_set_.begin(), since_set_.end(), 0);
  std::fill(first_since_set_.begin(), first_since_set_.end(), -1.0);
  last_set_ = now;
}

InputReport InputWatchdog::check(double now) const {
  std::lock_guard<std::mutex> lock(mutex_);
  InputReport r;
  if (armed_ < 0 || names_.empty()) return r;
  const int listened = static_cast<int>(now - armed_);
  auto silent = [&](std::size_t i) { return last_[i] < 0 || now - last_[i] >= window_; };
  auto state = [&](std::size_t i) {
    return last_[i] < 0 ? names_[i] + " never arrived (" + std::to_string(listened) + " s since subscribing)"
                        : names_[i] + " stopped " + std::to_string(static_cast<int>(now - last_[i])) + " s ago";
  };
  std::vector<std::size_t> quiet;
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (silent(i)) quiet.push_back(i);
  // Every input had a window's time to arrive.
  if (now - armed_ < window_) return r;

  std::ostringstream s;
  if (quiet.size() == names_.size()) {
    r.level = 1;
    s << "no input: ";
    for (std::size_t k = 0; k < quiet.size(); ++k) s << (k ? ", " : "") << state(quiet[k]);
    s << " (check the remappings and that the drivers or the bag run)";
  } else if (!quiet.empty()) {
    // Without that input no set can form: no output at all.
    r.level = 2;
    s << "missing input: ";
    for (std::size_t k = 0; k < quiet.size(); ++k) s << (k ? ", " : "") << state(quiet[k]);
    s << "; the other inputs arrive (check the remapping and the driver of the missing one)";
  } else if (std::all_of(since_set_.begin(), since_set_.end(), [](std::size_t n) { return n > 0; }) &&
             now - *std::max_element(first_since_set_.begin(), first_since_set_.end()) >= window_) {
    // Every input has arrived for a whole window since the last set, and still none formed.
    r.level = 2;
    s << "every input arrives but no synchronized set for " << static_cast<int>(now - std::max(armed_, last_set_))
      << " s: stamps too far apart? (check approximate_sync and max_interval); messages since the last set: ";
    for (std::size_t i = 0; i < names_.size(); ++i) s << (i ? ", " : "") << names_[i] << " " << since_set_[i];
  }
  r.message = s.str();
  return r;
}

}  // namespace listereo::pipeline
