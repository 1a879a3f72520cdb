#pragma once
/// @file The node's input watchdog, ROS-free: names the input that never arrived or stopped,
/// and says when every input arrives but no synchronized set forms.
///
/// It judges the time since each input's last message, not message counts against the
/// synchronizer's queue: with a huge queue_size an input that never arrives would otherwise never
/// be reported (issue 31, item 4). It is armed only while the node subscribes (lazy subscription:
/// no subscriber, no input expected, nothing to report).

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

namespace listereo::pipeline {

/// What check() found: level as diagnostic_msgs (0 OK: nothing to report, 1 WARN, 2 ERROR).
struct InputReport {
  std::uint8_t level = 0;
  std::string message;  ///< empty at level 0
};

class InputWatchdog {
 public:
  /// @param names one per input, for the messages (e.g. "right camera_info (/stereo/right/camera_info)")
  /// @param window [s] an input silent this long while the node listens is reported
  InputWatchdog(std::vector<std::string> names, double window);

  /// The node subscribes to its inputs (true) or not (any clock, the same for every call). Called
  /// periodically: armed from the first `true`, or from the first message before it (the subscription
  /// began then, up to a period earlier), so that a missing input is reported a window after it.
  void listening(bool on, double now);
  /// A message of input `i` arrived at `now` [s].
  void received(std::size_t i, double now);
  /// A synchronized set was formed at `now` [s].
  void synchronized(double now);
  /// ERROR: an input never arrived or stopped while others arrive (no set can form), or every input
  /// has arrived for a window since the last set and none formed (stamps apart); WARN: every input is silent
  /// (none arrived yet, or all stopped: drivers down, a bag at its end). Level 0 within the window.
  InputReport check(double now) const;

 private:
  std::vector<std::string> names_;
  double window_;
  mutable std::mutex mutex_;
  std::vector<double> last_;            // [s] per input, -1 = none while armed
  std::vector<std::size_t> since_set_;  // messages per input since the last set
  std::vector<double> first_since_set_;  // [s] per input, its first message since the last set, -1 = none
  double armed_ = -1;                   // [s] since when the node listens, -1 = not listening
  double unarmed_first_ = -1;           // [s] first message while not armed (the subscription's start), -1 = none
  double last_set_ = -1;                // [s], -1 = none since armed
};

}  // namespace listereo::pipeline
