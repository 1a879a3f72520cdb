#pragma once
/// @file Which error reports reach the log (the node's, ROS-free): bad input never stops the node, and
/// a problem repeated every frame must not flood the log while a second, different one stays visible.

#include <map>
#include <mutex>
#include <string>

namespace listereo::pipeline {

/// The kind of problem an error message reports, for throttling: the message without its digits,
/// so that the same problem with other sizes or stamps is one kind, and two problems are two.
std::string problemKey(const std::string& message);

/// Decides which error reports reach the log. A key (problemKey) is reported at most once per
/// period, and a stage at most `per_stage` times per period whatever its keys: keys are made from
/// messages, so a new bad frame_id (or encoding) in every frame must not log every frame, while two
/// different problems of one stage are both seen. Thread-safe (the node's worker and timers report).
class ReportThrottle {
 public:
  explicit ReportThrottle(int per_stage = 3) : per_stage_(per_stage) {}
  /// True when a report of `key` in `stage` may be logged at `now` [s] (any monotonic clock).
  bool admit(const std::string& stage, const std::string& key, double now, double period);

 private:
  struct Window {
    double start = 0;
    int count = 0;
    bool open = false;
  };
  int per_stage_;
  std::mutex mutex_;
  std::map<std::string, double> last_;     // key -> when it was last admitted [s]
  std::map<std::string, Window> stages_;   // stage -> its current period
};

}  // namespace listereo::pipeline
