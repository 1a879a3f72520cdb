#pragma once
/// @file Checks of one synchronized input set that the nodelet makes before its work, ROS-free:
/// frame ids before any tf lookup, sparse depth without a return, a set seen before.

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

namespace listereo::nodelets {

/// Empty, or why `frame_id` of `what` ("cloud", "left image") cannot be looked up in tf2 (empty,
/// or with a leading '/', which tf2 refuses): checked first, so that a bad id is one throttled
/// report instead of tf2's error on every poll of the lookup.
std::string frameIdProblem(const std::string& what, const std::string& frame_id);

/// Empty, or a warning when the sparse depth (CV_32FC1 [m], 0 = none, after depthImageFromMsg
/// turned NaN/Inf/<= 0 into 0) holds no return at all.
std::string sparseDepthProblem(const cv::Mat& sparse);

/// Empty, or the error for a sparse depth image whose size differs from the camera's, both stated.
std::string sparseSizeProblem(const cv::Size& sparse, const cv::Size& camera);

/// The kind of problem an error message reports, for throttling: the message without its digits,
/// so that the same problem with other sizes or stamps is one kind, and two problems are two.
std::string problemKey(const std::string& message);

/// Decides which error reports reach the log. A key (problemKey) is reported at most once per
/// period, and a stage at most `per_stage` times per period whatever its keys: keys are made from
/// messages, so a new bad frame_id (or encoding) in every frame must not log every frame, while two
/// different problems of one stage are both seen.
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
  std::map<std::string, double> last_;     // key -> when it was last admitted [s]
  std::map<std::string, Window> stages_;   // stage -> its current period
};

/// Remembers the stamps of the last processed set: a set republished with the same stamps (a
/// driver's retransmission, a bag played twice in a row) is processed once.
class RepeatFilter {
 public:
  /// True when (image stamp, LiDAR stamp) [ns] equals the last one given; remembers it otherwise.
  bool repeated(std::int64_t image_stamp_ns, std::int64_t lidar_stamp_ns);

 private:
  std::optional<std::pair<std::int64_t, std::int64_t>> last_;
};

}  // namespace listereo::nodelets
