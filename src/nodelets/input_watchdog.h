#pragma once
/// @file The nodelet's input watchdog, ROS-free: says which input is missing when inputs arrive
/// but never form a synchronized set.
///
/// It measures messages, not the time since each input's last one: a set is overdue only when an
/// input has delivered more messages since the last set than the synchronizer keeps (queue_size,
/// so it has started dropping them) and no set has formed for `window` seconds. A pause of every
/// input, or one large message still in transfer while the others wait in the queue, is not a
/// failure to synchronize, and is not reported.

#include <cstddef>
#include <mutex>
#include <string>
#include <vector>

namespace listereo::nodelets {

class InputWatchdog {
 public:
  /// @param names one per input, for the message; @param window [s]
  InputWatchdog(std::vector<std::string> names, std::size_t queue_size, double window);

  /// A message of input `i` arrived at `now` [s] (any clock, the same for every call).
  void received(std::size_t i, double now);
  /// A synchronized set was formed at `now` [s].
  void synchronized(double now);
  /// Empty, or what to tell the user: the inputs with their message counts since the last set.
  std::string check(double now) const;

 private:
  std::vector<std::string> names_;
  std::size_t queue_size_;
  double window_;
  mutable std::mutex mutex_;
  std::vector<std::size_t> since_set_;  // messages per input since the last set
  std::vector<bool> ever_;
  double last_set_ = -1;  // [s], -1 = none yet
  double first_ = -1;     // [s] first message since the last set
};

}  // namespace listereo::nodelets
