#include "listereo/core/confidence_threshold.h"

#include <limits>
#include <stdexcept>

namespace listereo {

cv::Mat belowConfidence(const cv::Mat& confidence, double min_confidence) {
  if (confidence.type() != CV_32FC1) throw std::invalid_argument("belowConfidence: the confidence must be CV_32FC1");
  if (!(min_confidence > 0)) return cv::Mat::zeros(confidence.size(), CV_8UC1);
  // !(c >= t): a NaN confidence is no evidence either.
  cv::Mat at_least = confidence >= min_confidence;
  return ~at_least;
}

std::size_t blankBelowConfidence(const cv::Mat& confidence, double min_confidence, cv::Mat& depth, cv::Mat* disparity) {
  const auto check = [&](const cv::Mat& m, const char* what) {
    if (m.type() != CV_32FC1 || m.size() != confidence.size())
      throw std::invalid_argument(std::string("blankBelowConfidence: the ") + what +
                                  " must be CV_32FC1 of the confidence's size");
  };
  check(depth, "depth");
  if (disparity) check(*disparity, "disparity");
  if (!(min_confidence > 0)) return 0;
  const cv::Mat below = belowConfidence(confidence, min_confidence);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  depth.setTo(nan, below);
  if (disparity) disparity->setTo(nan, below);
  return static_cast<std::size_t>(cv::countNonZero(below));
}

}  // namespace listereo
