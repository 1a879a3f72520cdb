#pragma once
/// @file A spinning multi-beam LiDAR (Velodyne-like): beam layout presets and the ray-cast scan.
/// One revolution is cast from one pose at one instant: no rolling shutter, no ego motion
/// within the sweep.

#include <cstdint>
#include <string>

#include <Eigen/Geometry>

#include "listereo/core/frame.h"
#include "listereo/sim/scene_snapshot.h"

namespace listereo::sim {

struct LidarModel {
  std::string name = "hdl64";
  int beams = 64;                    ///< rings, equally spaced in elevation; ring 0 is the lowest
  double elevation_max_deg = 2.0;    ///< highest beam [deg]
  double elevation_min_deg = -24.9;  ///< lowest beam [deg]
  int azimuth_steps = 4000;          ///< firings per revolution (0.09 deg at 10 Hz)
  double min_range = 1.0;            ///< [m]
  double max_range = 120.0;          ///< [m]
  double range_sigma = 0.02;         ///< Gaussian range noise [m]
  double dropout = 0.02;             ///< probability of a lost return on a good target

  /// Velodyne HDL-64E as on the KITTI car: 64 beams +2 deg .. -24.9 deg, 4000 steps, 120 m, 2 cm.
  static LidarModel hdl64();
  /// Velodyne HDL-32E: 32 beams +10.67 deg .. -30.67 deg, 2170 steps (0.166 deg), 100 m, 2 cm.
  static LidarModel hdl32();
  /// Velodyne VLP-16: 16 beams +15 deg .. -15 deg, 1800 steps (0.2 deg), 100 m, 3 cm.
  static LidarModel vlp16();
  /// By name: "hdl64", "hdl32" or "vlp16". @throws std::invalid_argument naming the choices.
  static LidarModel preset(const std::string& name);

  /// Elevation of a ring [rad].
  double elevation(int ring) const;
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// Casts one revolution from `T_world_lidar` (p_world = T * p_lidar). Points are in the LiDAR
/// frame in firing order (azimuth by azimuth, rings bottom-up), starting behind the sensor and
/// turning clockwise seen from above, as a Velodyne does. Returns beyond [min_range, max_range],
/// into the sky, and dropouts give no point. Intensity in [0, 1] follows the surface's
/// reflectivity and incidence angle.
/// @param noise_key seeds range noise and dropouts (the same key gives the same scan)
LidarScan scanLidar(const SceneSnapshot& snapshot, const LidarModel& model, const Eigen::Isometry3d& T_world_lidar,
                    std::uint64_t noise_key, int threads = 0);

}  // namespace listereo::sim
