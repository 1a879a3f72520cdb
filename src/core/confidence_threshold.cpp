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

std::size_t blankBelowConfidence(const cv::Mat& confidence, double min_confidence, cv::Mat& depth, cv::Mat* disparity,
                                 const RegionThreshold& stricter) {
  const auto check = [&](const cv::Mat& m, const char* what, int type) {
    if (m.type() != type || m.size() != confidence.size())
      throw std::invalid_argument(std::string("blankBelowConfidence: the ") + what + " must be " +
                                  (type == CV_8UC1 ? "CV_8UC1" : "CV_32FC1") + " of the confidence's size");
  };
  check(depth, "depth", CV_32FC1);
  if (disparity) check(*disparity, "disparity", CV_32FC1);
  if (!stricter.region.empty()) check(stricter.region, "region", CV_8UC1);
  const bool inside_stricter = !stricter.region.empty() && stricter.min_confidence > min_confidence;
  if (!(min_confidence > 0) && !inside_stricter) return 0;  // off: nothing to build per frame
  cv::Mat below = belowConfidence(confidence, min_confidence);
  if (inside_stricter) {
    cv::Mat inside = belowConfidence(confidence, stricter.min_confidence);
    inside.setTo(0, stricter.region == 0);
    below |= inside;
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  depth.setTo(nan, below);
  if (disparity) disparity->setTo(nan, below);
  return static_cast<std::size_t>(cv::countNonZero(below));
}

}  // namespace listereo
