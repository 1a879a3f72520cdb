#pragma once
/// @file LiDAR pattern augmentation of a prepared training sample, so that one model serves an
/// HDL-64 and sparser sensors: ring dropout (keep every k-th ring: k = 2, 4 emulate 32 and 16
/// beams from a 64-beam scan), a random level of sparsity (LoS) per sample, and a small jitter of
/// the LiDAR-camera extrinsics. All randomness comes from the sample's seed (epoch_order.h).

#include <cstdint>
#include <vector>

#include "listereo/data/scan_rings.h"
#include "listereo/data/training_sample.h"

namespace listereo::data {

struct LidarAugmentation {
  /// Ring subsampling factors, one drawn per sample: k keeps the rings r with (r + phase) % k == 0
  /// (phase random). {1} = off; {1, 2, 4} mixes 64-, 32- and 16-beam patterns from a 64-beam scan.
  std::vector<int> ring_keep_every{1};
  double los_min = 1.0;  ///< a LoS drawn uniformly in [los_min, 1] per sample; 1 = off
  double extrinsic_deg = 0;  ///< jitter of the LiDAR's roll, pitch, yaw: uniform in +-this [deg]; 0 = off
  double extrinsic_m = 0;    ///< jitter of its position: uniform in +-this per axis [m]; 0 = off
  /// Elevation spacing used for samples without rings (projected-depth bags): ringsFromElevation.
  double ring_spacing_deg = kDefaultRingSpacingDeg;

  bool enabled() const;
  /// @throws std::invalid_argument naming the bad setting
  void validate() const;
};

/// Applies `options` to the sample's LiDAR input. Ring dropout and LoS decide which returns the
/// network sees; like the trainer's LoS, the L_depth target follows the input, unless
/// `target_full_scan` (depth_target: scan), when it keeps every return. The extrinsic jitter moves
/// the input returns only: the target stays where the calibrated scan put them (it emulates a
/// miscalibration of the input, not another scene). The images are not touched.
TrainingSample augmentLidar(const TrainingSample& sample, const LidarAugmentation& options, std::uint64_t seed,
                            bool target_full_scan);

/// Returns of `sparse` re-projected after a rigid motion of the LiDAR by small angles (roll,
/// pitch, yaw) [rad] about the camera axes and a translation t [m], with a z-buffer (nearest
/// wins). `rings` (optional, CV_16UC1) moves with the returns.
void jitterExtrinsics(cv::Mat& sparse, cv::Mat& rings, const StereoCamera& camera, const cv::Vec3d& angles,
                      const cv::Vec3d& translation);

}  // namespace listereo::data
