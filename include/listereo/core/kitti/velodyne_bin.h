#pragma once
/// @file KITTI's Velodyne .bin scans (velodyne_points/data, object velodyne/), as a LidarScan.

#include <string>

#include "listereo/core/lidar_scan.h"

namespace listereo {

/// A KITTI .bin scan: float32 x, y, z [m] and reflectance [0,1] per point, no rings.
/// @throws std::runtime_error when the file cannot be read or its size is not a multiple of 16 bytes.
LidarScan readVelodyneBin(const std::string& path);
/// Writes scan.xyzi; the ring, which the format cannot hold, is dropped.
void writeVelodyneBin(const std::string& path, const LidarScan& scan);

}  // namespace listereo
