#pragma once
/// @file Colour views of depth images for people (demo, reports, README pictures).

#include <string>

#include <opencv2/core.hpp>

namespace listereo {

struct OrganizedCloud;  // depth_conversions.h

/// Colourizes depth by inverse depth (near = warm, far = cool) with OpenCV's TURBO map;
/// pixels without depth (0, NaN) are black. @param depth CV_32FC1 [m] @return CV_8UC3 BGR
/// @param min_depth, max_depth colour range [m]
cv::Mat colorizeDepth(const cv::Mat& depth, float min_depth = 2.f, float max_depth = 80.f);

/// `colourized` (a colorizeDepth picture of the same range) with a vertical colour bar on its right:
/// the map from min_depth (top) to max_depth (bottom), spaced as colorizeDepth spaces it (by inverse
/// depth), with tick labels in metres, so that a depth panel reads without the map's definition.
/// @return CV_8UC3, colourized.rows high, wider by the bar and its labels (the same for any image height)
cv::Mat withDepthColourBar(const cv::Mat& colourized, float min_depth = 2.f, float max_depth = 80.f);

/// The depth [m] shown at `row` of a withDepthColourBar bar `height` px high (inverse of its layout).
float depthAtColourBarRow(int row, int height, float min_depth = 2.f, float max_depth = 80.f);

/// Draws sparse depth over a BGR image: each valid pixel becomes a filled dot of `radius` [px]
/// in the colour of colorizeDepth, so that a LiDAR scan is visible at full-frame scale.
cv::Mat overlaySparseDepth(const cv::Mat& bgr, const cv::Mat& sparse_depth, int radius = 1, float min_depth = 2.f,
                           float max_depth = 80.f);

/// A picture of a coloured cloud from a virtual camera behind and above the left camera, so that
/// the 3D structure of a dense depth map shows in a flat image (README, reports; no display needed).
/// Points are splatted as `point_size` px squares with a z-buffer.
/// @param back, up how far behind and above the left camera the viewer sits [m]
/// @param pitch_deg how far the viewer looks down [deg]
cv::Mat renderCloudView(const OrganizedCloud& cloud, const cv::Size& size, double fx, double back = 12.0,
                        double up = 6.0, double pitch_deg = 18.0, int point_size = 2);

/// A copy of `img` with `text` in its top-left corner, white on a black outline so that it reads
/// on any background (panels of the demo and of listereo_eval's report). @param scale font scale
cv::Mat labelled(const cv::Mat& img, const std::string& text, double scale = 0.8);

}  // namespace listereo
