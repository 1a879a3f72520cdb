#include "listereo/eval/invented_geometry.h"

#include <cmath>
#include <stdexcept>

#include "listereo/core/depth_conversions.h"

namespace listereo::eval {

NoSurfaceCounts& NoSurfaceCounts::operator+=(const NoSurfaceCounts& o) {
  pixels += o.pixels;
  finite += o.finite;
  below_15m += o.below_15m;
  below_30m += o.below_30m;
  return *this;
}

NoSurfaceCounts noSurfaceCounts(const cv::Mat& depth, const cv::Mat& no_surface) {
  NoSurfaceCounts n;
  if (no_surface.empty()) return n;
  if (depth.type() != CV_32FC1 || no_surface.type() != CV_8UC1 || no_surface.size() != depth.size())
    throw std::invalid_argument("noSurfaceCounts: expected a CV_32FC1 depth and a CV_8UC1 mask of its size");
  for (int r = 0; r < depth.rows; ++r) {
    const float* d = depth.ptr<float>(r);
    const uchar* sky = no_surface.ptr<uchar>(r);
    for (int c = 0; c < depth.cols; ++c) {
      if (!sky[c]) continue;
      ++n.pixels;
      if (!(std::isfinite(d[c]) && d[c] > 0)) continue;
      ++n.finite;
      n.below_15m += d[c] < 15.f;
      n.below_30m += d[c] < 30.f;
    }
  }
  return n;
}

namespace {

// Whether a return of `sparse` within o.support_radius [px] of (r, c) has a depth within o.support_depth of `z`.
bool supported(const cv::Mat& sparse, int r, int c, float z, const UnsupportedPointsOptions& o) {
  const int k = static_cast<int>(std::floor(o.support_radius));
  for (int dr = -k; dr <= k; ++dr)
    for (int dc = -k; dc <= k; ++dc) {
      const int rr = r + dr, cc = c + dc;
      if (rr < 0 || cc < 0 || rr >= sparse.rows || cc >= sparse.cols) continue;
      if (static_cast<float>(dr * dr + dc * dc) > o.support_radius * o.support_radius) continue;
      const float s = sparse.at<float>(rr, cc);
      if (s > 0 && std::abs(s - z) <= o.support_depth * z) return true;
    }
  return false;
}

}  // namespace

std::size_t unsupportedPointsAhead(const cv::Mat& depth, const cv::Mat& sparse, const StereoCamera& camera,
                                   const UnsupportedPointsOptions& o) {
  if (sparse.type() != CV_32FC1 || sparse.size() != depth.size())
    throw std::invalid_argument("unsupportedPointsAhead: the sparse input must be CV_32FC1 of the depth's size");
  // The node's points: the same back-projection, decimation and range (nodelets/output_messages.cpp).
  const OrganizedCloud cloud = backProject(depth, cv::Mat(), camera, o.decimation, o.max_range);
  std::size_t n = 0;
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const PointXYZRGB& p = cloud.points[i];
    if (!(-p.y > o.min_height && p.z > 0 && p.z < o.ahead)) continue;  // NaN points fail too
    const int r = static_cast<int>(i / cloud.width) * o.decimation, c = static_cast<int>(i % cloud.width) * o.decimation;
    n += !supported(sparse, r, c, p.z, o);
  }
  return n;
}

}  // namespace listereo::eval
