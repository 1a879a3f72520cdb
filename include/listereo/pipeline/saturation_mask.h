#pragma once
/// @file The pixels where the network's depth saturates (README, "Depth range"), and their blanking
/// (the node's mask_saturated).

#include <opencv2/core.hpp>

namespace listereo::pipeline {

/// The network's depth saturates at d_max [m] (its disparity is clamped at f*B / d_max): such a
/// pixel says "d_max or farther", not a measurement. Sets depth and disparity to NaN (REP 118's "no
/// depth") and confidence to 0 where depth >= d_max (to float rounding); returns the share of the
/// pixels blanked, in [0,1]. All three are CV_32FC1 of one size.
double blankSaturatedDepth(cv::Mat& depth, cv::Mat& disparity, cv::Mat& confidence, double d_max);

/// The pixels blankSaturatedDepth blanks: CV_8UC1, 255 where depth >= d_max (to float rounding).
cv::Mat saturatedDepthMask(const cv::Mat& depth, double d_max);

}  // namespace listereo::pipeline
