#pragma once
/// @file Depth <-> disparity, back-projection to coloured points, IP-Basic depth inversion.

#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo {

/// Disparity [px] = f*B / depth [m] on pixels with a finite depth > min_depth; `invalid` elsewhere.
/// @param depth CV_32FC1 [m]
cv::Mat depthToDisparity(const cv::Mat& depth, double focal_baseline, double min_depth = 1e-3, float invalid = 0.f);

/// Depth [m] = f*B / disparity [px] on pixels with a finite disparity > min_disparity; `invalid`
/// elsewhere (0 for KITTI files, NaN for ROS images as REP 118 asks).
/// @param disparity CV_32FC1 [px]
cv::Mat disparityToDepth(const cv::Mat& disparity, double focal_baseline, double min_disparity = 1e-3,
                         float invalid = 0.f);

/// IP-Basic depth inversion (Ku et al. 2018): D_max - d on pixels with 0 < d, 0 elsewhere, so that
/// empty pixels sit far from the valid ones. Depths beyond D_max are clamped to it first.
/// @param depth CV_32FC1 [m], 0 = empty;  @param d_max [m]
cv::Mat invertDepth(const cv::Mat& depth, float d_max = 100.f);

/// Inverse of invertDepth: D_max - v on pixels with v > 0 (a depth of exactly D_max is lost).
cv::Mat uninvertDepth(const cv::Mat& inverted, float d_max = 100.f);

/// A coloured 3D point in the left optical frame [m]; NaN coordinates mark "no depth".
struct PointXYZRGB {
  float x, y, z;
  std::uint8_t r, g, b;
};

/// An organized cloud: width*height points in row-major order.
struct OrganizedCloud {
  int width = 0, height = 0;
  std::vector<PointXYZRGB> points;
};

/// Back-projects every `decimation`-th pixel of a depth image with the left intrinsics.
/// Pixels with no depth (0, NaN) or deeper than max_depth become NaN points, so the cloud
/// stays organized: width = ceil(cols / decimation), height = ceil(rows / decimation).
/// @param depth CV_32FC1 [m];  @param bgr CV_8UC3 of the same size, or empty (white points)
/// @throws std::invalid_argument on a wrong type or size, or decimation < 1
OrganizedCloud backProject(const cv::Mat& depth, const cv::Mat& bgr, const StereoCamera& camera,
                           int decimation = 1, float max_depth = std::numeric_limits<float>::infinity());

}  // namespace listereo
