#pragma once
/// @file KITTI's PNG images: 16-bit depth and disparity maps, and the 8-bit colour images.

#include <string>

#include <opencv2/core.hpp>

namespace listereo {

/// KITTI depth PNG: uint16, depth [m] = value / 256, 0 = invalid. Returns CV_32FC1 [m], 0 = invalid.
/// @throws std::runtime_error when the file cannot be read or is not a single-channel 16-bit PNG.
cv::Mat readDepthPng(const std::string& path);
/// Writes CV_32FC1 [m]; 0, NaN and negative values become 0 (invalid), values are clamped to 255.99 m.
void writeDepthPng(const std::string& path, const cv::Mat& depth);

/// KITTI stereo disparity PNG: uint16, disparity [px] = value / 256, 0 = invalid. Same encoding as depth.
cv::Mat readDisparityPng(const std::string& path);
void writeDisparityPng(const std::string& path, const cv::Mat& disparity);

/// A colour image (image_02, image_2, ...) as CV_8UC3 BGR.
/// @param expected its size when known (else empty), named as `size_source` in the error
/// @throws std::runtime_error when the file cannot be read or its size differs from `expected`.
cv::Mat readColorPng(const std::string& path, const cv::Size& expected = {}, const std::string& size_source = "");
/// @throws std::runtime_error when the file cannot be written.
void writeColorPng(const std::string& path, const cv::Mat& image);

}  // namespace listereo
