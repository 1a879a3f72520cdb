#pragma once
/// @file The laser ring (beam) of every LiDAR return: what the evaluation's ring hold-out withholds
/// (eval/holdout.h) and what the training-time LiDAR pattern augmentation keeps (data/lidar_augmentation.h):
/// keeping every 2nd or 4th ring of a 64-beam scan emulates a 32- or 16-beam sensor.

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "listereo/core/stereo_camera.h"

namespace listereo::data {

/// The one ring representation of the package: a laser ring (beam index) is a std::uint16_t, 0 = the
/// lowest beam, and kNoRing where a point or a pixel has none (a point without coordinates, a pixel
/// without a return). Per point in LidarScan::ring (the driver's field) and ScanRings, per pixel in
/// TrainingSample::rings (CV_16UC1).
constexpr std::uint16_t kNoRing = 0xFFFF;

/// Where the ring indices came from.
enum class RingSource {
  kField,      ///< the scan's own ring per point (velodyne_pointcloud's `ring` field, listereo_sim)
  kScanOrder,  ///< a new ring where the azimuth wraps (KITTI .bin scans are stored ring after ring)
  kElevation,  ///< clusters of the elevation angle, separated by gaps (no order, no field)
};
const char* ringSourceName(RingSource s);

struct ScanRings {
  std::vector<std::uint16_t> ring;  ///< per point, 0 = lowest ring, count - 1 = highest; kNoRing: none
  int count = 0;                    ///< rings found
  RingSource source = RingSource::kField;
};

/// Rings of `scan`: from its ring field when it has one; else from the scan order, when that gives
/// a plausible number of rings (4 to 256, each with at least 1 % of the points of an average
/// ring); else by elevation clustering (a gap of more than 0.15 deg between sorted elevations
/// starts a ring; close returns of a multi-laser head can blur it, so it is the last resort).
/// Rings found from the order or the elevation are numbered by their median elevation, lowest
/// first, as velodyne_pointcloud numbers them. Non-finite points get kNoRing (they project nowhere).
ScanRings assignRings(const LidarScan& scan);

/// Elevation spacing assumed when rings come from elevation [deg]: about an HDL-64E's mean
/// (26.9 deg over 64 beams).
constexpr double kDefaultRingSpacingDeg = 0.42;

/// Ring estimate for a projected sparse depth without a scan: the elevation of each return's ray
/// in the left camera frame in bins of `spacing_deg`. Approximate: it ignores the LiDAR-camera
/// offset (a few cm: half a degree of parallax at 5 m), so near the car a bin may cut a real ring.
/// @param sparse CV_32FC1 [m], 0 = none  @return CV_16UC1, the ring at each return, kNoRing elsewhere
cv::Mat ringsFromElevation(const cv::Mat& sparse, const StereoCamera& camera,
                           double spacing_deg = kDefaultRingSpacingDeg);

}  // namespace listereo::data
