#include "listereo/data/lidar_augmentation.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "listereo/data/epoch_order.h"
#include "listereo/data/sparsity.h"

namespace listereo::data {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Uniform in [lo, hi) from (seed, tag).
double uniform(std::uint64_t seed, std::uint64_t tag, double lo, double hi) {
  return lo + (hi - lo) * pixelHash(mixSeed(seed, tag), 0, 0);
}

cv::Mat dropRings(const cv::Mat& sparse, const cv::Mat& rings, int keep_every, int phase) {
  cv::Mat out = sparse.clone();
  for (int r = 0; r < out.rows; ++r) {
    float* d = out.ptr<float>(r);
    const std::uint16_t* g = rings.ptr<std::uint16_t>(r);
    for (int c = 0; c < out.cols; ++c)
      if (g[c] == kNoRing || (g[c] + phase) % keep_every != 0) d[c] = 0.f;
  }
  return out;
}

}  // namespace

bool LidarAugmentation::enabled() const {
  bool rings = false;
  for (int k : ring_keep_every) rings = rings || k != 1;
  return rings || los_min < 1 || extrinsic_deg > 0 || extrinsic_m > 0;
}

void LidarAugmentation::validate() const {
  if (ring_keep_every.empty()) throw std::invalid_argument("aug_ring_keep must list at least one factor (1 = all rings)");
  for (int k : ring_keep_every)
    if (k < 1 || k > 64) throw std::invalid_argument("aug_ring_keep factors must be in 1..64, got " + std::to_string(k));
  if (!(los_min > 0 && los_min <= 1)) throw std::invalid_argument("aug_los_min must be in (0, 1]");
  if (!(extrinsic_deg >= 0 && extrinsic_deg <= 5)) throw std::invalid_argument("aug_extrinsic_deg must be in [0, 5] [deg]");
  if (!(extrinsic_m >= 0 && extrinsic_m <= 0.5)) throw std::invalid_argument("aug_extrinsic_m must be in [0, 0.5] [m]");
  if (!(ring_spacing_deg > 0)) throw std::invalid_argument("aug_ring_spacing_deg must be > 0 [deg]");
}

void jitterExtrinsics(cv::Mat& sparse, cv::Mat& rings, const StereoCamera& camera, const cv::Vec3d& angles,
                      const cv::Vec3d& t) {
  // R = Rz(angles[2]) Ry(angles[1]) Rx(angles[0]), about the camera's x, y, z axes.
  const double cx = std::cos(angles[0]), sx = std::sin(angles[0]), cy = std::cos(angles[1]), sy = std::sin(angles[1]),
               cz = std::cos(angles[2]), sz = std::sin(angles[2]);
  const cv::Matx33d Rm(cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,  //
                       sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,  //
                       -sy, cy * sx, cy * cx);
  cv::Mat depth = cv::Mat::zeros(sparse.size(), CV_32FC1);
  cv::Mat moved_rings = rings.empty() ? cv::Mat() : cv::Mat(sparse.size(), CV_16UC1, cv::Scalar(kNoRing));
  for (int r = 0; r < sparse.rows; ++r)
    for (int c = 0; c < sparse.cols; ++c) {
      const float z = sparse.at<float>(r, c);
      if (!(z > 0) || !std::isfinite(z)) continue;
      const cv::Vec3d p(static_cast<double>(c - camera.cx) * z / camera.fx,
                        static_cast<double>(r - camera.cy) * z / camera.fy, z);
      const cv::Vec3d q = Rm * p + t;
      if (!(q[2] > 0.1)) continue;
      const int u = static_cast<int>(std::lround(camera.fx * q[0] / q[2] + camera.cx));
      const int v = static_cast<int>(std::lround(camera.fy * q[1] / q[2] + camera.cy));
      if (u < 0 || v < 0 || u >= sparse.cols || v >= sparse.rows) continue;
      float& slot = depth.at<float>(v, u);
      if (slot > 0 && slot <= q[2]) continue;  // z-buffer: the nearer return wins
      slot = static_cast<float>(q[2]);
      if (!rings.empty()) moved_rings.at<std::uint16_t>(v, u) = rings.at<std::uint16_t>(r, c);
    }
  sparse = depth;
  rings = moved_rings;
}

TrainingSample augmentLidar(const TrainingSample& sample, const LidarAugmentation& o, std::uint64_t seed,
                            bool target_full_scan) {
  o.validate();
  TrainingSample s = sample;  // shallow: only the LiDAR maps are replaced
  if (!o.enabled()) return s;
  // The target follows the input (as the trainer's LoS) unless it keeps the whole scan.
  if (target_full_scan && s.sparse_target.empty()) s.sparse_target = s.sparse;

  const std::size_t pick = uniformIndex(mixSeed(seed, 0xa1), o.ring_keep_every.size());
  const int keep_every = o.ring_keep_every[pick];
  if (keep_every > 1) {
    if (s.rings.empty()) s.rings = ringsFromElevation(s.sparse, s.camera, o.ring_spacing_deg);
    const int phase = static_cast<int>(uniformIndex(mixSeed(seed, 0xa2), static_cast<std::size_t>(keep_every)));
    s.sparse = dropRings(s.sparse, s.rings, keep_every, phase);
  }
  if (o.los_min < 1) s.sparse = subsampleSparse(s.sparse, uniform(seed, 0xa3, o.los_min, 1.0), mixSeed(seed, 0xa4));

  if (o.extrinsic_deg > 0 || o.extrinsic_m > 0) {
    if (s.sparse_target.empty()) s.sparse_target = s.sparse;  // the calibrated returns stay the target
    const double a = o.extrinsic_deg * kPi / 180.0, m = o.extrinsic_m;
    const cv::Vec3d angles(uniform(seed, 0xb1, -a, a), uniform(seed, 0xb2, -a, a), uniform(seed, 0xb3, -a, a));
    const cv::Vec3d t(uniform(seed, 0xb4, -m, m), uniform(seed, 0xb5, -m, m), uniform(seed, 0xb6, -m, m));
    cv::Mat sparse = s.sparse.clone(), rings = s.rings.empty() ? cv::Mat() : s.rings.clone();
    jitterExtrinsics(sparse, rings, s.camera, angles, t);
    s.sparse = sparse;
    s.rings = rings;
  }
  return s;
}

}  // namespace listereo::data
