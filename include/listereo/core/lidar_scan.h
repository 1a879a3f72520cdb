#pragma once
/// @file A LiDAR scan: the one point-cloud type of the core.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace listereo {

/// A LiDAR scan in the scanner's own frame ("lidar" of StereoLidarRig::T_cam_lidar): x, y, z [m]
/// and intensity per point, and optionally the laser ring (0 = lowest, as data/scan_rings.h has it)
/// as the velodyne driver publishes it. KITTI's .bin files (core/kitti/velodyne_bin.h) hold no rings.
struct LidarScan {
  std::vector<float> xyzi;          ///< 4 floats per point
  std::vector<std::uint16_t> ring;  ///< empty, or one per point
  std::size_t size() const { return xyzi.size() / 4; }
};

}  // namespace listereo
