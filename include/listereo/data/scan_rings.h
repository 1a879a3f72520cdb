#pragma once
/// @file Which laser ring (beam) each LiDAR return belongs to, for the training-time LiDAR pattern
/// augmentation (data/lidar_augmentation.h): keeping every 2nd or 4th ring of a 64-beam scan
/// emulates a 32- or 16-beam sensor. A scan's rings are the ones the evaluation withholds.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "listereo/core/stereo_camera.h"

namespace listereo::data {

/// Elevation spacing assumed when rings come from elevation [deg]: about an HDL-64E's mean
/// (26.9 deg over 64 beams).
constexpr double kDefaultRingSpacingDeg = 0.42;

/// The ring of each point, 0 = lowest, as evaluation's ring hold-out assigns it (core's
/// assignRings: the ring field, else the scan order, else elevation clusters); 0 for a point
/// without coordinates (it projects nowhere).
std::vector<std::uint16_t> scanRings(const LidarScan& scan);

/// Ring estimate for a projected sparse depth without a scan: the elevation of each return's ray
/// in the left camera frame in bins of `spacing_deg`. Approximate: it ignores the LiDAR-camera
/// offset (a few cm: half a degree of parallax at 5 m), so near the car a bin may cut a real ring.
/// @param sparse CV_32FC1 [m], 0 = none  @return CV_16UC1, ring + 1 at each return, 0 elsewhere
cv::Mat ringsFromElevation(const cv::Mat& sparse, const StereoCamera& camera,
                           double spacing_deg = kDefaultRingSpacingDeg);

}  // namespace listereo::data
