#pragma once
/// @file The nodelet's output messages from core images (no ROS node needed: unit-tested).

#include <opencv2/core.hpp>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <stereo_msgs/DisparityImage.h>

#include "listereo/core/stereo_camera.h"

namespace listereo::nodelets {

/// CV_32FC1 -> 32FC1 as is (confidence in [0,1]).
sensor_msgs::Image floatImageMsg(const cv::Mat& image, const std_msgs::Header& header);

/// stereo_msgs/DisparityImage filled as stereo_image_proc does: f = fx [px], T = baseline [m],
/// min_disparity = 0, max_disparity [px] = the network's largest bin, delta_d [px] = the smallest
/// step the soft argmax resolves (reported as 1/16 px, like SGBM), valid_window = the whole image
/// (the network predicts every pixel). Pixels whose disparity is not finite are set to -1
/// (< min_disparity, the message's "invalid").
stereo_msgs::DisparityImage disparityMsg(const cv::Mat& disparity, const StereoCamera& camera, double max_disparity,
                                         const std_msgs::Header& header);

/// Organized PointCloud2 with x, y, z (float32 [m]) and rgb (float32-packed, as PCL and rviz
/// read it) in the left optical frame: every `decimation`-th pixel, NaN where there is no depth
/// or the depth exceeds max_depth [m]. width*height = ceil(cols/decimation)*ceil(rows/decimation).
sensor_msgs::PointCloud2 pointsMsg(const cv::Mat& depth, const cv::Mat& bgr, const StereoCamera& camera,
                                   int decimation, double max_depth, const std_msgs::Header& header);

}  // namespace listereo::nodelets
