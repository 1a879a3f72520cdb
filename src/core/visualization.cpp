#include "listereo/core/visualization.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "listereo/core/depth_conversions.h"

namespace listereo {
namespace {

// Colour level 0..255 by inverse depth: spreads the colours over the near range where most of the scene is.
uchar depthLevel(float d, float min_depth, float max_depth) {
  const float t = (1.f / std::max(d, min_depth) - 1.f / max_depth) / (1.f / min_depth - 1.f / max_depth);
  return cv::saturate_cast<uchar>(255.f * std::min(std::max(t, 0.f), 1.f));
}

const cv::Mat& turboLut() {
  static const cv::Mat lut = [] {
    cv::Mat ramp(256, 1, CV_8UC1), colours;
    for (int i = 0; i < 256; ++i) ramp.at<uchar>(i) = static_cast<uchar>(i);
    cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
    return colours;
  }();
  return lut;
}

inline bool hasDepth(float d) { return std::isfinite(d) && d > 0; }

}  // namespace

cv::Mat colorizeDepth(const cv::Mat& depth, float min_depth, float max_depth) {
  if (depth.type() != CV_32FC1) throw std::invalid_argument("colorizeDepth: expected CV_32FC1 depth [m]");
  cv::Mat bgr(depth.size(), CV_8UC3);
  const cv::Mat& lut = turboLut();
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    cv::Vec3b* out = bgr.ptr<cv::Vec3b>(r);
    for (int c = 0; c < depth.cols; ++c)
      out[c] = hasDepth(d[c]) ? lut.at<cv::Vec3b>(depthLevel(d[c], min_depth, max_depth)) : cv::Vec3b(0, 0, 0);
  }
  return bgr;
}

float depthAtColourBarRow(int row, int height, float min_depth, float max_depth) {
  // Row 0 = level 255 (min_depth), last row = level 0 (max_depth); levels are linear in 1/depth.
  const float t = 1.f - static_cast<float>(row) / static_cast<float>(std::max(height - 1, 1));
  return 1.f / (1.f / max_depth + t * (1.f / min_depth - 1.f / max_depth));
}

cv::Mat withDepthColourBar(const cv::Mat& colourized, float min_depth, float max_depth) {
  if (colourized.type() != CV_8UC3 || colourized.empty())
    throw std::invalid_argument("withDepthColourBar: expected a CV_8UC3 picture");
  constexpr int kGap = 6, kBar = 16, kLabels = 58;  // [px]
  const int h = colourized.rows;
  cv::Mat out(h, colourized.cols + kGap + kBar + kLabels, CV_8UC3, cv::Scalar::all(0));
  colourized.copyTo(out(cv::Rect(0, 0, colourized.cols, h)));
  const int x0 = colourized.cols + kGap;
  const cv::Mat& lut = turboLut();
  for (int r = 0; r < h; ++r)
    out(cv::Rect(x0, r, kBar, 1)).setTo(lut.at<cv::Vec3b>(depthLevel(depthAtColourBarRow(r, h, min_depth, max_depth),
                                                                       min_depth, max_depth)));
  // Ticks at round depths, placed where the bar shows them; labels that would overlap are left out.
  const double scale = std::clamp(h / 600.0, 0.3, 0.6);
  int last_y = -1000;
  for (float d : {2.f, 3.f, 5.f, 7.f, 10.f, 15.f, 20.f, 30.f, 40.f, 60.f, 80.f, 100.f, 150.f}) {
    if (d < min_depth || d > max_depth) continue;
    const float t = (1.f / d - 1.f / max_depth) / (1.f / min_depth - 1.f / max_depth);
    const int y = static_cast<int>(std::lround((1.f - t) * (h - 1)));
    if (y - last_y < 22 * scale / 0.5) continue;
    last_y = y;
    cv::line(out, {x0 + kBar, y}, {x0 + kBar + 4, y}, cv::Scalar::all(255), 1);
    const int baseline_y = std::clamp(y + 5, static_cast<int>(24 * scale) + 1, h - 2);  // whole text inside
    cv::putText(out, std::to_string(static_cast<int>(d)) + " m", {x0 + kBar + 6, baseline_y}, cv::FONT_HERSHEY_SIMPLEX,
                scale, cv::Scalar::all(255), 1, cv::LINE_AA);
  }
  return out;
}

cv::Mat overlaySparseDepth(const cv::Mat& bgr, const cv::Mat& sparse_depth, int radius, float min_depth,
                           float max_depth) {
  if (bgr.type() != CV_8UC3 || sparse_depth.type() != CV_32FC1 || bgr.size() != sparse_depth.size())
    throw std::invalid_argument("overlaySparseDepth: expected CV_8UC3 image and CV_32FC1 depth of the same size");
  cv::Mat out = bgr.clone();
  for (int r = 0; r < sparse_depth.rows; ++r) {
    const float* d = sparse_depth.ptr<float>(r);
    for (int c = 0; c < sparse_depth.cols; ++c) {
      if (!hasDepth(d[c])) continue;
      const cv::Vec3b col = turboLut().at<cv::Vec3b>(depthLevel(d[c], min_depth, max_depth));
      cv::circle(out, {c, r}, radius, cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
    }
  }
  return out;
}

cv::Mat renderCloudView(const OrganizedCloud& cloud, const cv::Size& size, double fx, double back, double up,
                        double pitch_deg, int point_size) {
  cv::Mat image(size, CV_8UC3, cv::Scalar(30, 30, 30));
  cv::Mat zbuf(size, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  // Viewer at (0, -up, -back) in the optical frame (y points down), pitched down about x.
  const double a = pitch_deg * CV_PI / 180.0, ca = std::cos(a), sa = std::sin(a);
  const double cx = size.width / 2.0, cy = size.height / 2.0;
  for (const PointXYZRGB& p : cloud.points) {
    if (!std::isfinite(p.z)) continue;
    const double x = p.x, y = p.y + up, z = p.z + back;
    const double yv = ca * y - sa * z, zv = sa * y + ca * z;  // rotate the scene up = look down
    if (zv < 0.5) continue;
    const int u = static_cast<int>(fx * x / zv + cx), v = static_cast<int>(fx * yv / zv + cy);
    for (int dv = 0; dv < point_size; ++dv)
      for (int du = 0; du < point_size; ++du) {
        const int uu = u + du, vv = v + dv;
        if (uu < 0 || vv < 0 || uu >= size.width || vv >= size.height) continue;
        float& zb = zbuf.at<float>(vv, uu);
        if (zv >= zb) continue;
        zb = static_cast<float>(zv);
        image.at<cv::Vec3b>(vv, uu) = cv::Vec3b(p.b, p.g, p.r);
      }
  }
  return image;
}

cv::Mat labelled(const cv::Mat& img, const std::string& text, double scale) {
  cv::Mat out = img.clone();
  const cv::Point origin(static_cast<int>(12 * scale), static_cast<int>(34 * scale));
  cv::putText(out, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar::all(0), 4, cv::LINE_AA);
  cv::putText(out, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar::all(255), 1, cv::LINE_AA);
  return out;
}

}  // namespace listereo
