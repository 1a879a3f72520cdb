#pragma once
/// @file The synthetic sequence generator: a seeded street, a drive along it at 10 Hz, and per
/// frame a rectified stereo pair, a LiDAR scan and ground-truth depth (ROS-free).

#include <cstdint>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "listereo/core/frame.h"
#include "listereo/sim/lidar_model.h"
#include "listereo/sim/sim_rig.h"
#include "listereo/sim/street_scene.h"

namespace listereo::sim {

/// Which ground truth goes into StereoLidarFrame::depth_gt (and so onto the bag's depth_gt topic).
enum class GroundTruth {
  SemiDense,  ///< KITTI-like: limited to the LiDAR's vertical field of view (the default)
  Dense,      ///< every pixel that is not sky
};

struct SimConfig {
  std::uint64_t seed = 0;
  int frames = 100;
  double rate_hz = 10;                         ///< frame rate (LiDAR revolutions per second)
  std::int64_t start_stamp_ns = 1317000000000000000;  ///< stamp of frame 0 [ns since the epoch] (2011-09-26)
  CameraOptions camera;
  LidarModel lidar = LidarModel::hdl64();
  GroundTruth ground_truth = GroundTruth::SemiDense;
  int threads = 0;                             ///< 0 = all cores
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

struct SimFrame {
  /// Images, scan (with rings), projected scan (depth_sparse), and depth_gt: the same buffer as
  /// depth_semi_dense or depth_dense, per SimConfig::ground_truth.
  StereoLidarFrame frame;
  cv::Mat depth_dense;         ///< CV_32FC1 [m] for every left pixel, 0 = sky
  cv::Mat depth_semi_dense;    ///< CV_32FC1 [m], see semiDenseGroundTruth
  cv::Mat surface_class;       ///< CV_8UC1 SurfaceClass per left pixel: sky, textured, texture-less, glossy
  Eigen::Isometry3d T_world_cam = Eigen::Isometry3d::Identity();  ///< left camera pose
};

class Generator {
 public:
  /// Builds the street and the trajectory from the seed. @throws std::invalid_argument for a bad config.
  explicit Generator(const SimConfig& config);

  const SimConfig& config() const { return config_; }
  const StereoLidarRig& rig() const { return rig_; }
  const StreetScene& scene() const { return scene_; }
  const Trajectory& trajectory() const { return trajectory_; }
  int frameCount() const { return config_.frames; }
  std::int64_t stamp(int index) const;

  /// Renders frame `index` in [0, frameCount()): frames are independent, any order gives the
  /// same bytes. @throws std::out_of_range for a bad index.
  SimFrame frame(int index) const;

 private:
  SimConfig config_;
  StereoLidarRig rig_;
  Trajectory trajectory_;
  StreetScene scene_;
};

}  // namespace listereo::sim
