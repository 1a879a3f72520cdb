#include "listereo/sim/generator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "listereo/core/projection.h"
#include "listereo/sim/camera_renderer.h"
#include "listereo/sim/ground_truth.h"
#include "listereo/sim/materials.h"
#include "listereo/sim/random.h"
#include "listereo/sim/scene_snapshot.h"

namespace listereo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kStreetBehind = 60;   // street behind the start [m]: the LiDAR looks back too
constexpr double kStreetAhead = 150;   // street beyond the last pose [m]: beyond the LiDAR's range

// Independent streams per purpose, so that adding one never shifts another.
enum Stream : std::uint64_t { kTrajectory = 1, kLeftNoise, kRightNoise, kLidarNoise };

}  // namespace

void SimConfig::validate() const {
  if (frames < 1) throw std::invalid_argument("frames must be at least 1, got " + std::to_string(frames));
  if (!(rate_hz > 0) || !std::isfinite(rate_hz)) throw std::invalid_argument("rate_hz must be positive");
  if (threads < 0) throw std::invalid_argument("threads must be 0 (all cores) or positive");
  camera.validate();
  lidar.validate();
}

Generator::Generator(const SimConfig& config) : config_(config) {
  config_.validate();
  rig_ = kittiLikeRig(config_.camera);
  Rng rng(hashMix(config_.seed, kTrajectory));
  trajectory_.speed = rng.uniform(6, 12);
  trajectory_.sway_amplitude = rng.uniform(0.05, 0.25);
  trajectory_.sway_period = rng.uniform(6, 12);
  trajectory_.sway_phase = rng.uniform(0, 2 * kPi);
  trajectory_.camera_height = config_.camera.height;
  StreetOptions street;
  street.duration = config_.frames / config_.rate_hz;
  street.ego_speed = trajectory_.speed;
  street.x_begin = -kStreetBehind;
  street.x_end = trajectory_.speed * street.duration + kStreetAhead;
  scene_ = generateStreet(config_.seed, street);
  trajectory_.lane_y = scene_.ego_lane_y;
}

std::int64_t Generator::stamp(int index) const {
  return config_.start_stamp_ns + static_cast<std::int64_t>(std::llround(index * 1e9 / config_.rate_hz));
}

SimFrame Generator::frame(int index) const {
  if (index < 0 || index >= config_.frames)
    throw std::out_of_range("Generator::frame: index " + std::to_string(index) + " outside [0, " +
                            std::to_string(config_.frames) + ")");
  const double t = index / config_.rate_hz;
  const SceneSnapshot snapshot(scene_, t);
  const StereoCamera& cam = rig_.camera;
  SimFrame out;
  out.T_world_cam = trajectory_.cameraPose(t);

  PinholeView left{cam.fx, cam.fy, cam.cx, cam.cy, cam.size, out.T_world_cam};
  PinholeView right = left;
  right.cx = cam.cx - cam.doffs;
  right.T_world_cam = out.T_world_cam * Eigen::Translation3d(cam.baseline, 0, 0);
  RenderOptions render;
  render.noise_sigma = config_.camera.noise_sigma;
  render.threads = config_.threads;
  render.noise_key = hashMix(config_.seed, static_cast<std::uint64_t>(index), kLeftNoise);
  renderView(snapshot, left, render, out.frame.left, &out.depth_dense, &out.surface_class);
  render.noise_key = hashMix(config_.seed, static_cast<std::uint64_t>(index), kRightNoise);
  renderView(snapshot, right, render, out.frame.right);

  const Eigen::Isometry3d T_world_lidar = out.T_world_cam * rig_.T_cam_lidar;  // p_world = T_wc * T_cl * p_lidar
  out.frame.scan = scanLidar(snapshot, config_.lidar, T_world_lidar,
                             hashMix(config_.seed, static_cast<std::uint64_t>(index), kLidarNoise), config_.threads);
  ProjectionOptions projection;
  projection.min_range = config_.lidar.min_range;
  projection.max_range = config_.lidar.max_range;
  out.frame.depth_sparse =
      projectToSparseDepth(PointBuffer::fromFloats(out.frame.scan.xyzi.data(), out.frame.scan.size()), rig_.T_cam_lidar,
                           cam, projection)
          .depth;
  out.depth_semi_dense = semiDenseGroundTruth(out.depth_dense, cam, rig_.T_cam_lidar, config_.lidar, config_.threads);
  out.frame.depth_gt = config_.ground_truth == GroundTruth::Dense ? out.depth_dense : out.depth_semi_dense;
  out.frame.no_surface = out.surface_class == static_cast<std::uint8_t>(SurfaceClass::Sky);  // the renderer's rays that met nothing
  out.frame.stamp_ns = stamp(index);
  return out;
}

}  // namespace listereo::sim
