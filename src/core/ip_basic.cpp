#include "listereo/core/ip_basic.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "listereo/core/depth_conversions.h"

namespace listereo {
namespace {

// Below this an inverted value counts as empty (IP-Basic's 0.1 m threshold).
constexpr float kEmpty = 0.1f;

cv::Mat fullKernel(int size) { return cv::Mat::ones(size, size, CV_8UC1); }

cv::Mat diamondKernel5() {
  return (cv::Mat_<uchar>(5, 5) << 0, 0, 1, 0, 0,  //
          0, 1, 1, 1, 0,                           //
          1, 1, 1, 1, 1,                           //
          0, 1, 1, 1, 0,                           //
          0, 0, 1, 0, 0);
}

// depth[empty] = dilate(depth, kernel)[empty]: fill holes without moving valid pixels.
void fillEmpty(cv::Mat& depth, const cv::Mat& kernel) {
  cv::Mat dilated;
  cv::dilate(depth, dilated, kernel);
  dilated.copyTo(depth, depth < kEmpty);
}

// Each column above its topmost valid pixel takes that pixel's value (sky and tall objects
// that the LiDAR's field of view misses).
void extendToTop(cv::Mat& depth) {
  for (int c = 0; c < depth.cols; ++c) {
    int top = 0;
    while (top < depth.rows && depth.at<float>(top, c) < kEmpty) ++top;
    if (top == depth.rows) continue;
    const float v = depth.at<float>(top, c);
    for (int r = 0; r < top; ++r) depth.at<float>(r, c) = v;
  }
}

}  // namespace

cv::Mat ipBasicComplete(const cv::Mat& sparse_depth, const IpBasicOptions& options) {
  if (sparse_depth.type() != CV_32FC1) throw std::invalid_argument("ipBasicComplete: expected CV_32FC1 depth [m]");
  cv::Mat depth = invertDepth(sparse_depth, options.max_depth);

  cv::dilate(depth, depth, diamondKernel5());
  cv::morphologyEx(depth, depth, cv::MORPH_CLOSE, fullKernel(5));
  fillEmpty(depth, fullKernel(7));
  if (options.extrapolate) {
    extendToTop(depth);
    fillEmpty(depth, fullKernel(31));
  }

  const cv::Mat valid = depth > kEmpty;
  cv::Mat blurred;
  cv::medianBlur(depth, blurred, 5);
  blurred.copyTo(depth, valid);
  if (options.blur == IpBasicOptions::Blur::Bilateral) {
    cv::bilateralFilter(depth, blurred, 5, 1.5, 2.0);
  } else {
    cv::GaussianBlur(depth, blurred, cv::Size(5, 5), 0);
  }
  blurred.copyTo(depth, valid);

  // Back from inverted depth; pixels that stayed empty are 0 (no prediction).
  cv::Mat out = cv::Mat::zeros(depth.size(), CV_32FC1);
  cv::Mat back = options.max_depth - depth;
  back.copyTo(out, depth > kEmpty);
  return out;
}

}  // namespace listereo
