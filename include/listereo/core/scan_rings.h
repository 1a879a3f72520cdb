#pragma once
/// @file The laser ring (beam) of every return of a scan: what the ring hold-out withholds.

#include <string>
#include <vector>

#include "listereo/core/frame.h"

namespace listereo {

/// Where the ring indices came from.
enum class RingSource {
  kField,      ///< the scan's own ring per point (velodyne_pointcloud's `ring` field, listereo_sim)
  kScanOrder,  ///< a new ring where the azimuth wraps (KITTI .bin scans are stored ring after ring)
  kElevation,  ///< clusters of the elevation angle, separated by gaps (no order, no field)
};
const char* ringSourceName(RingSource s);

struct ScanRings {
  std::vector<int> ring;  ///< per point, 0 = lowest ring, count - 1 = highest
  int count = 0;          ///< rings found
  RingSource source = RingSource::kField;
};

/// Rings of `scan`: from its ring field when it has one; else from the scan order, when that gives
/// a plausible number of rings (4 to 256, each with at least 1 % of the points of an average
/// ring); else by elevation clustering (a gap of more than 0.15 deg between sorted elevations
/// starts a ring; close returns of a multi-laser head can blur it, so it is the last resort).
/// Rings found from the order or the elevation are numbered by their median elevation, lowest
/// first, as velodyne_pointcloud numbers them. Non-finite points get ring -1.
ScanRings assignRings(const LidarScan& scan);

}  // namespace listereo
