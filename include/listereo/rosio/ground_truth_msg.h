#pragma once
/// @file The depth_gt message with "no surface" in it: +Inf (REP 118's "too far") where the ground truth knows
/// the ray meets nothing (sky), beside depthImageToMsg's NaN for "no ground truth". depthImageFromMsg still
/// reads such a message as before (0 at both); noSurfaceFromMsg gives the difference back.

#include <opencv2/core.hpp>
#include <sensor_msgs/Image.h>
#include <std_msgs/Header.h>

namespace listereo::rosio {

/// depthImageToMsg(depth_gt) with +Inf where `no_surface` (CV_8UC1 of its size) is non-zero; empty mask:
/// depthImageToMsg's message. @throws std::invalid_argument on a wrong type or size
sensor_msgs::Image groundTruthToMsg(const cv::Mat& depth_gt, const cv::Mat& no_surface, const std_msgs::Header& header);

/// CV_8UC1, 255 where a depth_gt message holds +Inf; empty when it holds none (a bag written before, real
/// data, 16UC1, which has no Inf). Call it on a message depthImageFromMsg has accepted.
cv::Mat noSurfaceFromMsg(const sensor_msgs::Image& msg);

}  // namespace listereo::rosio
