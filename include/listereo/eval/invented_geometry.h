#pragma once
/// @file Geometry a method invents where nothing supports it (#34): depth in the sky, and published points
/// above the lens close ahead that no input return confirms (a planner brakes for those).

#include <cstddef>

#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo::eval {

/// Depths given where the ground truth knows there is no surface (StereoLidarFrame::no_surface: sky).
struct NoSurfaceCounts {
  std::size_t pixels = 0;     ///< no-surface pixels
  std::size_t finite = 0;     ///< of them, given a finite depth > 0
  std::size_t below_15m = 0;  ///< of them, given a depth in (0, 15) m
  std::size_t below_30m = 0;  ///< of them, given a depth in (0, 30) m
  NoSurfaceCounts& operator+=(const NoSurfaceCounts& o);
};

/// @param depth CV_32FC1 [m] a method's output as it gives it (no devkit fill; NaN, +Inf or 0 = no depth)
/// @param no_surface CV_8UC1 of its size, non-zero where there is no surface; empty: counts of 0
NoSurfaceCounts noSurfaceCounts(const cv::Mat& depth, const cv::Mat& no_surface);

/// The published points counted and what "supported" means (docs/evaluation.md, "Invented geometry").
struct UnsupportedPointsOptions {
  int decimation = 2;          ///< the node's points_decimation (its default): every n-th row and column
  float max_range = 80.f;      ///< [m] the node's points_max_range: deeper pixels are NaN points
  float min_height = 1.f;      ///< [m] above the lens: -y > this (camera optical frame, y down)
  float ahead = 15.f;          ///< [m] within this ahead: 0 < z < ahead
  float support_radius = 2.f;  ///< [px] an input return within this image distance of the point's pixel
  float support_depth = 0.1f;  ///< ... whose depth is within this fraction of the point's depth supports it
};

/// The points that `depth` becomes in the node's `points` (core backProject at the options' decimation and
/// range, as nodelets' pointsMsg) lying more than min_height above the lens within `ahead` ahead that no
/// return of `sparse` (the method's input) supports.
/// @param depth, sparse CV_32FC1 [m] of camera.size; sparse 0 = no return
std::size_t unsupportedPointsAhead(const cv::Mat& depth, const cv::Mat& sparse, const StereoCamera& camera,
                                   const UnsupportedPointsOptions& options = {});

}  // namespace listereo::eval
