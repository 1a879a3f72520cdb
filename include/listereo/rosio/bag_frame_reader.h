#pragma once
/// @file The project's bag reader: time-synchronized StereoLidarFrames and the rig calibration
/// from bags with the kitti2bag layout (written by kitti_to_bag, listereo_sim or kitti2bag
/// itself), or any bag whose topic names are given. No ROS master is needed.

#include <array>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "listereo/core/frame.h"
#include "listereo/rosio/bag_layout.h"
#include "listereo/rosio/stereo_lidar_sync.h"

namespace listereo::rosio {

/// Topic names; the defaults are kitti2bag's (kKitti2BagNames, bag_layout.h).
struct BagTopics {
  std::string left_image = kKitti2BagNames.left_image;
  std::string left_info = kKitti2BagNames.left_info;
  std::string right_image = kKitti2BagNames.right_image;
  std::string right_info = kKitti2BagNames.right_info;
  std::string cloud = kKitti2BagNames.cloud;
  std::string depth_sparse = kKitti2BagNames.depth_sparse;  ///< 32FC1 [m]
  std::string depth_gt = kKitti2BagNames.depth_gt;          ///< 32FC1 [m]
  std::string tf_static = kKitti2BagNames.tf_static;
};

/// Which topic is the LiDAR input of the synchronizer.
enum class LidarInput {
  kAuto,         ///< the cloud topic when the bag has it, else the sparse depth topic
  kCloud,        ///< PointCloud2 on topics.cloud
  kSparseDepth,  ///< 32FC1 image on topics.depth_sparse (bags made from projected KITTI depth)
};

struct BagReaderOptions {
  BagTopics topics;
  LidarInput lidar = LidarInput::kAuto;
  SyncPolicy sync;
  /// depth_gt (and depth_sparse when the cloud is the LiDAR input) are optional per frame; each
  /// is attached to the synced frame whose left stamp is within this of its own [s].
  double attach_tolerance = 0.005;
  /// The LiDAR frame for T_cam_lidar when the input is a depth image (a cloud names its own).
  std::string lidar_frame = kKitti2BagNames.lidar_frame;
  std::size_t max_frames = 0;  ///< stop after this many frames per bag; 0 = all
};

/// What one bag gave: for progress output and for errors that explain an empty result.
struct BagReadSummary {
  std::string path;
  std::size_t frames = 0;
  LidarInput lidar = LidarInput::kAuto;  ///< the input actually used
  std::array<std::size_t, 5> messages{};  ///< fed per sync input: left, left info, right, right info, LiDAR
};

/// Reads bags one at a time. Each bag is one rig: its calibration comes from its own
/// camera_info (P and size, via StereoCamera::fromProjections) and /tf_static (T_cam_lidar =
/// lidar frame -> left camera_info frame, through any chain of static transforms, e.g.
/// kitti2bag's imu_link). /tf_static may be written once (latched) or with every frame.
///
/// Frames hold BGR images (bgr8, rgb8 and mono8 accepted), the scan (when the LiDAR input is a
/// cloud), depth_sparse / depth_gt in the core convention (0 = none) when present, and the left
/// image stamp.
class BagFrameReader {
 public:
  using FrameCallback = std::function<void(const StereoLidarFrame& frame, const StereoLidarRig& rig)>;

  explicit BagFrameReader(BagReaderOptions options = {});

  /// Streams the synced frames of one bag, in time order, into `callback`.
  /// @throws std::runtime_error naming the bag when it is missing or not a bag, a required
  ///         topic is absent or has another type, the calibration is missing or malformed, or no
  ///         frame could be synchronized (with the per-topic message counts).
  BagReadSummary read(const std::string& bag_path, const FrameCallback& callback) const;

  /// All bags in order; the callback sees each bag's own calibration.
  std::vector<BagReadSummary> read(const std::vector<std::string>& bag_paths, const FrameCallback& callback) const;

  /// The whole bag in memory (about 8 MB per KITTI frame: use read() for long drives).
  StereoLidarSequence readSequence(const std::string& bag_path) const;

  const BagReaderOptions& options() const { return options_; }

 private:
  BagReaderOptions options_;
};

}  // namespace listereo::rosio
