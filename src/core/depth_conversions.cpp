#include "listereo/core/depth_conversions.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace listereo {
namespace {

void requireFloatImage(const cv::Mat& m, const char* what) {
  if (m.type() != CV_32FC1)
    throw std::invalid_argument(std::string(what) + ": expected a CV_32FC1 image, got type " +
                                std::to_string(m.type()) + " with " + std::to_string(m.channels()) + " channels");
}

// f*B / v where v is finite and above `min`; the same mapping turns depth into disparity and back.
cv::Mat reciprocalScaled(const cv::Mat& in, double fb, double min, float invalid, const char* what) {
  requireFloatImage(in, what);
  if (!(fb > 0)) throw std::invalid_argument(std::string(what) + ": f*B must be positive");
  cv::Mat out(in.size(), CV_32FC1);
  const float f = static_cast<float>(fb), lo = static_cast<float>(min);
  for (int r = 0; r < in.rows; ++r) {
    const float* s = in.ptr<float>(r);
    float* d = out.ptr<float>(r);
    for (int c = 0; c < in.cols; ++c) d[c] = (std::isfinite(s[c]) && s[c] > lo) ? f / s[c] : invalid;
  }
  return out;
}

}  // namespace

cv::Mat depthToDisparity(const cv::Mat& depth, double focal_baseline, double min_depth, float invalid) {
  return reciprocalScaled(depth, focal_baseline, min_depth, invalid, "depthToDisparity");
}

cv::Mat disparityToDepth(const cv::Mat& disparity, double focal_baseline, double min_disparity, float invalid) {
  return reciprocalScaled(disparity, focal_baseline, min_disparity, invalid, "disparityToDepth");
}

cv::Mat invertDepth(const cv::Mat& depth, float d_max) {
  requireFloatImage(depth, "invertDepth");
  cv::Mat out(depth.size(), CV_32FC1);
  for (int r = 0; r < depth.rows; ++r) {
    const float* s = depth.ptr<float>(r);
    float* d = out.ptr<float>(r);
    for (int c = 0; c < depth.cols; ++c) d[c] = (std::isfinite(s[c]) && s[c] > 0) ? d_max - std::min(s[c], d_max) : 0.f;
  }
  return out;
}

cv::Mat uninvertDepth(const cv::Mat& inverted, float d_max) {
  requireFloatImage(inverted, "uninvertDepth");
  cv::Mat out(inverted.size(), CV_32FC1);
  for (int r = 0; r < inverted.rows; ++r) {
    const float* s = inverted.ptr<float>(r);
    float* d = out.ptr<float>(r);
    for (int c = 0; c < inverted.cols; ++c) d[c] = s[c] > 0 ? d_max - s[c] : 0.f;
  }
  return out;
}

OrganizedCloud backProject(const cv::Mat& depth, const cv::Mat& bgr, const StereoCamera& camera, int decimation,
                           float max_depth) {
  requireFloatImage(depth, "backProject");
  if (decimation < 1) throw std::invalid_argument("backProject: decimation must be >= 1");
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != depth.size()))
    throw std::invalid_argument("backProject: colour image must be CV_8UC3 and the size of the depth image");
  if (!(camera.fx > 0 && camera.fy > 0)) throw std::invalid_argument("backProject: focal length must be positive");

  OrganizedCloud cloud;
  cloud.width = (depth.cols + decimation - 1) / decimation;
  cloud.height = (depth.rows + decimation - 1) / decimation;
  cloud.points.resize(static_cast<std::size_t>(cloud.width) * cloud.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inv_fx = 1.f / camera.fx, inv_fy = 1.f / camera.fy;
  std::size_t i = 0;
  for (int r = 0; r < depth.rows; r += decimation) {
    const float* z = depth.ptr<float>(r);
    const cv::Vec3b* colour = bgr.empty() ? nullptr : bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < depth.cols; c += decimation, ++i) {
      PointXYZRGB& p = cloud.points[i];
      const float d = z[c];
      if (std::isfinite(d) && d > 0 && d <= max_depth) {
        p.x = (c - static_cast<float>(camera.cx)) * d * inv_fx;
        p.y = (r - static_cast<float>(camera.cy)) * d * inv_fy;
        p.z = d;
      } else {
        p.x = p.y = p.z = nan;
      }
      if (colour) {
        p.b = colour[c][0], p.g = colour[c][1], p.r = colour[c][2];
      } else {
        p.r = p.g = p.b = 255;
      }
    }
  }
  return cloud;
}

}  // namespace listereo
