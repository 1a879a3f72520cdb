#pragma once
/// @file Ray-cast rendering of one rectified pinhole view: a shaded BGR image and the depth of
/// every pixel. The left and right images are two calls on the same snapshot.

#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/sim/scene_snapshot.h"

namespace listereo::sim {

struct PinholeView {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px]
  cv::Size size;
  /// Pose of the optical frame (x right, y down, z forward) in the world: p_world = T * p_cam.
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();
};

struct RenderOptions {
  double noise_sigma = 1.0;     ///< sensor noise per channel [8-bit levels]; differs between views
  std::uint64_t noise_key = 0;  ///< seeds that noise (per frame and camera)
  double max_depth = 1000;      ///< rays stop here [m]
  int threads = 0;              ///< 0 = all cores
};

/// Renders `view` into `image` (CV_8UC3 BGR); when given, `depth` gets CV_32FC1 [m] along the
/// optical axis (0 where the ray sees the sky) and `surface_class` CV_8UC1 SurfaceClass values.
/// Pixel (c, r) is the ray through its centre.
void renderView(const SceneSnapshot& snapshot, const PinholeView& view, const RenderOptions& options, cv::Mat& image,
                cv::Mat* depth = nullptr, cv::Mat* surface_class = nullptr);

}  // namespace listereo::sim
