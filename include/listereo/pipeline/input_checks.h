#pragma once
/// @file Checks of one synchronized input set before the frame's work (the node's, ROS-free):
/// frame ids before any tf lookup, image and sparse depth sizes, sparse depth without a return, a
/// set seen before.

#include <cstdint>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "listereo/core/projection.h"

namespace listereo::pipeline {

/// Empty, or why `frame_id` of `what` ("cloud", "left image") cannot be looked up in tf2 (empty,
/// or with a leading '/', which tf2 refuses): checked first, so that a bad id is one throttled
/// report instead of tf2's error on every poll of the lookup.
std::string frameIdProblem(const std::string& what, const std::string& frame_id);

/// Empty, or a warning when a cloud put no LiDAR depth into the image: it was empty, or each of its points was
/// dropped (the counts say why); the frame's depth then comes from stereo alone.
std::string cloudProblem(const ProjectionCounts& counts);

/// Empty, or a warning when the sparse depth (CV_32FC1 [m], 0 = none, after depthImageFromMsg
/// turned NaN/Inf/<= 0 into 0) holds no return at all.
std::string sparseDepthProblem(const cv::Mat& sparse);

/// Empty, or the error for a sparse depth image whose size differs from the camera's, both stated.
std::string sparseSizeProblem(const cv::Size& sparse, const cv::Size& camera);

/// Empty, or the error for a stereo pair whose images are not both of camera_info's size, all three stated.
std::string imageSizeProblem(const cv::Size& left, const cv::Size& right, const cv::Size& camera);

/// Remembers the stamps of the last processed set: a set republished with the same stamps (a
/// driver's retransmission, a bag played twice in a row) is processed once.
class RepeatFilter {
 public:
  /// True when (image stamp, LiDAR stamp) [ns] equals the last one given; remembers it otherwise.
  bool repeated(std::int64_t image_stamp_ns, std::int64_t lidar_stamp_ns);

 private:
  std::optional<std::pair<std::int64_t, std::int64_t>> last_;
};

}  // namespace listereo::pipeline
