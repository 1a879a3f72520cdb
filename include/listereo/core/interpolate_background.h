#pragma once
/// @file The KITTI depth devkit's fill of a prediction's invalid pixels before scoring.

#include <opencv2/core.hpp>

namespace listereo {

/// What the KITTI depth-completion devkit (io_depth.h, DepthImage::interpolateBackground) does to
/// a prediction before it scores it, so that a sparse method is scored as on the leaderboard:
/// per row, an interior gap takes the smaller depth of its two ends (the devkit keeps the stereo
/// devkit's background fill: the farther surface is occluded, the nearer one is not), a leading
/// gap the row's first valid depth and a trailing gap its last; then, per column, pixels above the
/// first and below the last valid pixel copy it. A row or column without any valid pixel stays
/// invalid (0). Valid = finite and > 0, as the metrics count it.
/// @param depth CV_32FC1 [m] @return a filled copy, CV_32FC1 [m], 0 where nothing could be filled
/// @throws std::invalid_argument for another type
cv::Mat interpolateBackground(const cv::Mat& depth);

}  // namespace listereo
