#include "listereo/core/interpolate_background.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace listereo {
namespace {
inline bool valid(float v) { return std::isfinite(v) && v > 0; }
}  // namespace

cv::Mat interpolateBackground(const cv::Mat& depth) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("interpolateBackground: depth must be CV_32FC1");
  cv::Mat out(depth.size(), CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    const float* in = depth.ptr<float>(r);
    float* o = out.ptr<float>(r);
    int first = -1, last = -1;  // valid columns of this row
    for (int c = 0; c < depth.cols; ++c) {
      o[c] = valid(in[c]) ? in[c] : 0.f;
      if (o[c] == 0.f) continue;
      if (last >= 0 && c - last > 1) std::fill(o + last + 1, o + c, std::min(o[last], o[c]));  // interior gap
      if (first < 0) first = c;
      last = c;
    }
    if (first < 0) continue;
    std::fill(o, o + first, o[first]);
    std::fill(o + last + 1, o + depth.cols, o[last]);
  }
  // Rows are now all valid or all empty, but the devkit extrapolates per column: the same result
  // here, written as it does so that it holds for any row pattern.
  for (int c = 0; c < out.cols; ++c) {
    int first = -1, last = -1;
    for (int r = 0; r < out.rows; ++r)
      if (out.at<float>(r, c) > 0) {
        if (first < 0) first = r;
        last = r;
      }
    if (first < 0) continue;
    for (int r = 0; r < first; ++r) out.at<float>(r, c) = out.at<float>(first, c);
    for (int r = last + 1; r < out.rows; ++r) out.at<float>(r, c) = out.at<float>(last, c);
  }
  return out;
}

}  // namespace listereo
