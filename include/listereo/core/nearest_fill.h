#pragma once
/// @file The simplest completion: every pixel takes the depth of the nearest LiDAR pixel.
/// The floor every other method must reach.

#include <opencv2/core.hpp>

namespace listereo {

/// @param sparse_depth CV_32FC1 [m], 0 = none. @return CV_32FC1 [m], dense unless the input is empty
/// (then all 0). "Nearest" by OpenCV's 5x5 chamfer distance (its Voronoi labels), close to Euclidean.
/// @param distance if given: CV_32FC1, each pixel's distance to that return [px] (0 at a return)
cv::Mat nearestFill(const cv::Mat& sparse_depth, cv::Mat* distance = nullptr);

}  // namespace listereo
