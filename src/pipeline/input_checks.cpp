#include "listereo/pipeline/input_checks.h"

namespace listereo::pipeline {

std::string frameIdProblem(const std::string& what, const std::string& frame_id) {
  if (frame_id.empty()) return what + " has an empty frame_id: it cannot be looked up in tf";
  if (frame_id.front() == '/') {
    const std::size_t first = frame_id.find_first_not_of('/');
    return what + " frame_id \"" + frame_id + "\" starts with '/', which tf2 does not accept (use \"" +
           (first == std::string::npos ? std::string() : frame_id.substr(first)) + "\")";
  }
  return "";
}

std::string cloudProblem(const ProjectionCounts& c) {
  if (c.total == 0) return "empty cloud (0 points): this frame's depth comes from stereo alone";
  if (c.in_image > 0) return "";
  return "cloud of " + std::to_string(c.total) + " points (" + std::to_string(c.non_finite) + " NaN/Inf, " +
         std::to_string(c.out_of_range) + " out of range, " + std::to_string(c.behind) + " behind the camera, " +
         std::to_string(c.outside_image) +
         " outside the image) put no LiDAR depth into the image: this frame's depth comes from stereo alone";
}

std::string sparseDepthProblem(const cv::Mat& sparse) {
  if (cv::countNonZero(sparse > 0) > 0) return "";
  return "sparse depth image of " + std::to_string(sparse.cols) + "x" + std::to_string(sparse.rows) +
         " holds no return (every pixel NaN, Inf or <= 0): this frame's depth comes from stereo alone";
}

std::string sparseSizeProblem(const cv::Size& sparse, const cv::Size& camera) {
  if (sparse == camera) return "";
  return "sparse depth image is " + std::to_string(sparse.width) + "x" + std::to_string(sparse.height) +
         ", camera_info says " + std::to_string(camera.width) + "x" + std::to_string(camera.height) +
         " (it must be the projection into the left rectified image)";
}

std::string imageSizeProblem(const cv::Size& left, const cv::Size& right, const cv::Size& camera) {
  if (left == camera && right == camera) return "";
  return "left " + std::to_string(left.width) + "x" + std::to_string(left.height) + " and right " +
         std::to_string(right.width) + "x" + std::to_string(right.height) + " images do not both match camera_info's " +
         std::to_string(camera.width) + "x" + std::to_string(camera.height);
}

bool RepeatFilter::repeated(std::int64_t image_stamp_ns, std::int64_t lidar_stamp_ns) {
  const auto stamps = std::make_pair(image_stamp_ns, lidar_stamp_ns);
  if (last_ && *last_ == stamps) return true;
  last_ = stamps;
  return false;
}

}  // namespace listereo::pipeline
