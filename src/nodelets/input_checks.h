#pragma once
/// @file Checks of one synchronized input set that the nodelet makes before its work, ROS-free:
/// frame ids before any tf lookup, sparse depth without a return, a set seen before.

#include <cstdint>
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
