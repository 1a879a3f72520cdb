#include "input_checks.h"

namespace listereo::nodelets {

std::string frameIdProblem(const std::string& what, const std::string& frame_id) {
  if (frame_id.empty()) return what + " has an empty frame_id: it cannot be looked up in tf";
  if (frame_id.front() == '/') {
    const std::size_t first = frame_id.find_first_not_of('/');
    return what + " frame_id \"" + frame_id + "\" starts with '/', which tf2 does not accept (use \"" +
           (first == std::string::npos ? std::string() : frame_id.substr(first)) + "\")";
  }
  return "";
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

std::string problemKey(const std::string& message) {
  std::string key;
  for (const char c : message)
    if (c < '0' || c > '9') key += c;
  return key;
}

bool ReportThrottle::admit(const std::string& stage, const std::string& key, double now, double period) {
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

bool RepeatFilter::repeated(std::int64_t image_stamp_ns, std::int64_t lidar_stamp_ns) {
  const auto stamps = std::make_pair(image_stamp_ns, lidar_stamp_ns);
  if (last_ && *last_ == stamps) return true;
  last_ = stamps;
  return false;
}

}  // namespace listereo::nodelets
