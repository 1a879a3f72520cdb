#include "listereo/core/nearest_fill.h"

#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace listereo {

cv::Mat nearestFill(const cv::Mat& sparse_depth, cv::Mat* distance) {
  if (sparse_depth.type() != CV_32FC1) throw std::invalid_argument("nearestFill: expected CV_32FC1 depth [m]");
  const cv::Mat empty = (sparse_depth <= 0) | (sparse_depth != sparse_depth);  // NaN != NaN
  if (static_cast<std::size_t>(cv::countNonZero(empty)) == empty.total()) {
    if (distance) *distance = cv::Mat(sparse_depth.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
    return cv::Mat::zeros(sparse_depth.size(), CV_32FC1);
  }

  // With DIST_LABEL_PIXEL every valid (zero) pixel gets its own label; each pixel reports the
  // label of its nearest valid pixel.
  cv::Mat dist, labels;
  cv::distanceTransform(empty, dist, labels, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
  std::vector<float> depth_of_label(sparse_depth.total() + 1, 0.f);
  for (int r = 0; r < sparse_depth.rows; ++r)
    for (int c = 0; c < sparse_depth.cols; ++c)
      if (!empty.at<uchar>(r, c)) depth_of_label[labels.at<int>(r, c)] = sparse_depth.at<float>(r, c);
  cv::Mat out(sparse_depth.size(), CV_32FC1);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) out.at<float>(r, c) = depth_of_label[labels.at<int>(r, c)];
  if (distance) *distance = dist;
  return out;
}

}  // namespace listereo
