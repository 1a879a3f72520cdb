#include "listereo/core/projection.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace listereo {
namespace {

inline float loadFloat(const std::uint8_t* p) {
  float v;
  std::memcpy(&v, p, sizeof v);  // PointCloud2 data need not be aligned
  return v;
}

}  // namespace

PointBuffer PointBuffer::fromFloats(const float* xyzi, std::size_t n_points, std::size_t floats_per_point,
                                    bool has_intensity) {
  PointBuffer b;
  b.data = reinterpret_cast<const std::uint8_t*>(xyzi);
  b.count = n_points;
  b.stride = floats_per_point * sizeof(float);
  b.intensity_offset = has_intensity ? static_cast<int>(3 * sizeof(float)) : -1;
  return b;
}

SparseDepth projectToSparseDepth(const PointBuffer& points, const Eigen::Isometry3d& T_cam_lidar,
                                 const StereoCamera& camera, const ProjectionOptions& options) {
  SparseDepth out;
  projectToSparseDepth(points, T_cam_lidar, camera, options, out);
  return out;
}

void projectToSparseDepth(const PointBuffer& points, const Eigen::Isometry3d& T_cam_lidar,
                          const StereoCamera& camera, const ProjectionOptions& options, SparseDepth& out) {
  const int W = camera.size.width, H = camera.size.height;
  if (W <= 0 || H <= 0) throw std::invalid_argument("projectToSparseDepth: empty image size");
  if (points.count > 0 && points.data == nullptr)
    throw std::invalid_argument("projectToSparseDepth: null point buffer with " + std::to_string(points.count) +
                                " points");
  const std::size_t need = std::max({points.x_offset, points.y_offset, points.z_offset,
                                     points.intensity_offset < 0 ? std::size_t{0}
                                                                 : static_cast<std::size_t>(points.intensity_offset)}) +
                           sizeof(float);
  if (points.count > 0 && points.stride < need)
    throw std::invalid_argument("projectToSparseDepth: point stride " + std::to_string(points.stride) +
                                " bytes is smaller than its fields (" + std::to_string(need) + " bytes)");
  const bool with_intensity = options.with_intensity && points.intensity_offset >= 0;

  out.depth.create(H, W, CV_32FC1);
  out.depth.setTo(0);
  if (with_intensity) {
    out.intensity.create(H, W, CV_32FC1);
    out.intensity.setTo(0);
  } else {
    out.intensity.release();
  }
  ProjectionCounts c;
  c.total = points.count;

  // P = K [R | t] in float: one 3x4 product per point gives (u*z, v*z, z).
  const Eigen::Matrix<double, 3, 4> Pd = camera.K() * T_cam_lidar.matrix().topRows<3>();
  const Eigen::Matrix<float, 3, 4> P = Pd.cast<float>();
  const float min_r2 = static_cast<float>(options.min_range * options.min_range);
  const float max_r2 = static_cast<float>(options.max_range * options.max_range);
  const float min_depth = static_cast<float>(options.min_depth);
  float* depth = out.depth.ptr<float>();
  float* intensity = with_intensity ? out.intensity.ptr<float>() : nullptr;

  const std::uint8_t* p = points.data;
  for (std::size_t i = 0; i < points.count; ++i, p += points.stride) {
    const float x = loadFloat(p + points.x_offset);
    const float y = loadFloat(p + points.y_offset);
    const float z = loadFloat(p + points.z_offset);
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
      ++c.non_finite;
      continue;
    }
    const float r2 = x * x + y * y + z * z;
    if (r2 < min_r2 || r2 > max_r2) {
      ++c.out_of_range;
      continue;
    }
    const float w = P(2, 0) * x + P(2, 1) * y + P(2, 2) * z + P(2, 3);
    if (w < min_depth) {
      ++c.behind;
      continue;
    }
    const float inv_w = 1.0f / w;
    const float u = (P(0, 0) * x + P(0, 1) * y + P(0, 2) * z + P(0, 3)) * inv_w;
    const float v = (P(1, 0) * x + P(1, 1) * y + P(1, 2) * z + P(1, 3)) * inv_w;
    // floor(u + 0.5) without the libm call; the range test first keeps the cast defined.
    if (!(u > -0.5f && u < W - 0.5f && v > -0.5f && v < H - 0.5f)) {
      ++c.outside_image;
      continue;
    }
    const int col = static_cast<int>(u + 0.5f), row = static_cast<int>(v + 0.5f);
    float& d = depth[row * W + col];
    if (d == 0.0f) {
      ++c.in_image;
    } else if (w >= d) {
      ++c.occluded;
      continue;
    } else {
      ++c.occluded;  // the previous point on this pixel loses
    }
    d = w;
    if (intensity) intensity[row * W + col] = loadFloat(p + points.intensity_offset);
  }
  out.counts = c;
}

}  // namespace listereo
