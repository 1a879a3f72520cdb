#include "listereo/rosio/ground_truth_msg.h"

#include <limits>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include "listereo/rosio/conversions.h"

namespace listereo::rosio {

sensor_msgs::Image groundTruthToMsg(const cv::Mat& depth_gt, const cv::Mat& no_surface, const std_msgs::Header& header) {
  sensor_msgs::Image msg = depthImageToMsg(depth_gt, header);
  if (no_surface.empty()) return msg;
  if (no_surface.type() != CV_8UC1 || no_surface.size() != depth_gt.size())
    throw std::invalid_argument("groundTruthToMsg: the no-surface mask must be CV_8UC1 of the depth's size");
  cv::Mat out(depth_gt.rows, depth_gt.cols, CV_32FC1, msg.data.data(), msg.step);  // the message's own bytes
  out.setTo(std::numeric_limits<float>::infinity(), no_surface);
  return msg;
}

cv::Mat noSurfaceFromMsg(const sensor_msgs::Image& msg) {
  if (msg.encoding != sensor_msgs::image_encodings::TYPE_32FC1) return {};
  const cv::Mat view = cv_bridge::toCvShare(msg, nullptr)->image;
  const cv::Mat too_far = view == std::numeric_limits<float>::infinity();
  return cv::countNonZero(too_far) > 0 ? too_far : cv::Mat();
}

}  // namespace listereo::rosio
