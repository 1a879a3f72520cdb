#include "listereo/pipeline/saturation_mask.h"

#include <limits>
#include <stdexcept>

namespace listereo::pipeline {

double blankSaturatedDepth(cv::Mat& depth, cv::Mat& disparity, cv::Mat& confidence, double d_max) {
  if (depth.type() != CV_32FC1 || disparity.type() != CV_32FC1 || confidence.type() != CV_32FC1 ||
      disparity.size() != depth.size() || confidence.size() != depth.size())
    throw std::invalid_argument("blankSaturatedDepth: depth, disparity and confidence must be CV_32FC1 of one size");
  const cv::Mat saturated = saturatedDepthMask(depth, d_max);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  depth.setTo(nan, saturated);
  disparity.setTo(nan, saturated);
  confidence.setTo(0.f, saturated);
  return depth.empty() ? 0.0 : cv::countNonZero(saturated) / static_cast<double>(depth.total());
}

cv::Mat saturatedDepthMask(const cv::Mat& depth, double d_max) {
  // The ceiling went through float: compare a few float ulps below it. NaN compares false (kept NaN).
  return depth >= static_cast<float>(d_max) * (1.f - 1e-6f);
}

}  // namespace listereo::pipeline
