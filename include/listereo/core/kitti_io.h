#pragma once
/// @file KITTI data files: Velodyne .bin scans and 16-bit depth / disparity PNGs.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/lidar_scan.h"

namespace listereo {

/// A KITTI .bin scan: float32 x, y, z [m] and reflectance [0,1] per point, no rings.
/// @throws std::runtime_error when the file cannot be read or its size is not a multiple of 16 bytes.
LidarScan readVelodyneBin(const std::string& path);
/// Writes scan.xyzi; the ring, which the format cannot hold, is dropped.
void writeVelodyneBin(const std::string& path, const LidarScan& scan);

/// KITTI depth PNG: uint16, depth [m] = value / 256, 0 = invalid. Returns CV_32FC1 [m], 0 = invalid.
/// @throws std::runtime_error when the file cannot be read or is not a single-channel 16-bit PNG.
cv::Mat readDepthPng(const std::string& path);
/// Writes CV_32FC1 [m]; 0, NaN and negative values become 0 (invalid), values are clamped to 255.99 m.
void writeDepthPng(const std::string& path, const cv::Mat& depth);

/// KITTI stereo disparity PNG: uint16, disparity [px] = value / 256, 0 = invalid. Same encoding as depth.
cv::Mat readDisparityPng(const std::string& path);
void writeDisparityPng(const std::string& path, const cv::Mat& disparity);

}  // namespace listereo
