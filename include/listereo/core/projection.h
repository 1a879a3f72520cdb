#pragma once
/// @file Point cloud -> sparse depth image (the LiDAR input of the LiStereo network).

#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo {

/// A view of N points stored with a fixed stride, e.g. the data block of a PointCloud2
/// (point_step bytes per point, x/y/z as float32 at their field offsets) or a KITTI .bin
/// (16 bytes: x, y, z, reflectance). Nothing is copied; the buffer must outlive the view.
struct PointBuffer {
  const std::uint8_t* data = nullptr;
  std::size_t count = 0;         ///< number of points
  std::size_t stride = 16;       ///< bytes from one point to the next
  std::size_t x_offset = 0;      ///< byte offsets of the float32 fields inside a point
  std::size_t y_offset = 4;
  std::size_t z_offset = 8;
  int intensity_offset = -1;     ///< byte offset of a float32 intensity, -1 = none

  /// A packed float32 array of N points with `floats_per_point` values each (x, y, z, [i]).
  static PointBuffer fromFloats(const float* xyzi, std::size_t n_points, std::size_t floats_per_point = 4,
                                bool has_intensity = true);
};

struct ProjectionOptions {
  double min_range = 0.0;    ///< points closer to the LiDAR than this are dropped [m]
  double max_range = 120.0;  ///< points farther from the LiDAR than this are dropped [m]
  double min_depth = 0.1;    ///< points with camera depth z below this are "behind" [m]
  bool with_intensity = false;  ///< also fill SparseDepth::intensity
};

/// Why each input point did or did not end up in the image.
struct ProjectionCounts {
  std::size_t total = 0;
  std::size_t in_image = 0;       ///< pixels written (after the z-buffer)
  std::size_t occluded = 0;       ///< lost the z-buffer to a nearer point on the same pixel
  std::size_t non_finite = 0;     ///< NaN or Inf coordinate
  std::size_t out_of_range = 0;   ///< outside [min_range, max_range] from the LiDAR
  std::size_t behind = 0;         ///< camera depth below min_depth
  std::size_t outside_image = 0;  ///< projects outside the image
};

struct SparseDepth {
  cv::Mat depth;      ///< CV_32FC1 [m], 0 = no measurement
  cv::Mat intensity;  ///< CV_32FC1, same pixels as depth; empty unless requested
  ProjectionCounts counts;
};

/// Projects LiDAR points into the left camera with a z-buffer (nearest point wins).
///
/// @param T_cam_lidar  pose of the LiDAR in the left optical frame: p_cam = T_cam_lidar * p_lidar
/// @param camera       left intrinsics and image size (only fx, fy, cx, cy, size are used)
/// Pixel (c, r) covers u in [c - 0.5, c + 0.5): the centre is at integer coordinates, as in OpenCV.
/// @throws std::invalid_argument for a null buffer with points, a stride smaller than the
///         fields it must hold, or an empty image size.
SparseDepth projectToSparseDepth(const PointBuffer& points, const Eigen::Isometry3d& T_cam_lidar,
                                 const StereoCamera& camera, const ProjectionOptions& options = {});

/// Same as above, writing into `out` so that a caller running per frame reuses its buffers.
void projectToSparseDepth(const PointBuffer& points, const Eigen::Isometry3d& T_cam_lidar,
                          const StereoCamera& camera, const ProjectionOptions& options, SparseDepth& out);

}  // namespace listereo
