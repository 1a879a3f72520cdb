#pragma once
/// @file The bag layout of the kitti2bag converter, which every listereo tool writes and reads:
/// topic and frame names, and a writer for StereoLidarFrames.

#include <memory>
#include <string>

#include "listereo/core/frame.h"

namespace listereo::rosio {

/// kitti2bag's names (what replay.launch expects by default), plus the depth-completion topics of this package.
namespace kitti_names {
inline constexpr const char* kLeftImage = "/kitti/camera_color_left/image_raw";
inline constexpr const char* kLeftInfo = "/kitti/camera_color_left/camera_info";
inline constexpr const char* kRightImage = "/kitti/camera_color_right/image_raw";
inline constexpr const char* kRightInfo = "/kitti/camera_color_right/camera_info";
inline constexpr const char* kCloud = "/kitti/velo/pointcloud";
inline constexpr const char* kDepthSparse = "/kitti/camera_color_left/depth_sparse";  ///< 32FC1 [m]
inline constexpr const char* kDepthGt = "/kitti/camera_color_left/depth_gt";          ///< 32FC1 [m]
inline constexpr const char* kTfStatic = "/tf_static";
inline constexpr const char* kLeftFrame = "camera_color_left";    ///< left optical frame
inline constexpr const char* kRightFrame = "camera_color_right";  ///< right optical frame
inline constexpr const char* kVeloFrame = "velo_link";
inline constexpr const char* kBaseFrame = "base_link";  ///< REP 105 vehicle frame (= velo_link's pose)
}  // namespace kitti_names

/// Chunk compression of a written bag (rosbag's; readers decompress transparently).
enum class BagCompression { kNone, kLz4, kBz2 };

/// Writes frames of one rig into a bag with the kitti2bag layout: bgr8 images, CameraInfo
/// (P from rig.camera in the ROS convention: left P(0,3) = 0, right P(0,3) = -fx*B; K, R = I,
/// D = plumb_bob zeros), PointCloud2 x,y,z,intensity[,ring] float32 (ring uint16) in velo_link,
/// 32FC1 depth images [m] with NaN = none (REP 118), and /tf_static once, latched, at the first
/// stamp (velo_link and camera_color_right relative to camera_color_left, camera_color_left
/// relative to base_link, which sits at velo_link: the tree's root, REP 105).
/// Both cameras' images and camera_infos name the left optical frame (stereo_image_proc's
/// convention: image_geometry's StereoCameraModel requires one frame for the pair).
/// Every message of a frame carries the frame's stamp in its header and as its bag time.
/// Topics appear only for what a frame holds: no cloud for an empty scan, no depth message for
/// an empty depth_sparse / depth_gt.
/// The bag is written to a temporary name (path + ".partial") and renamed by close(); if the
/// writer is destroyed without close() (an error, Ctrl-C turned into an exception) the partial
/// file is removed, and an existing file at `path` is left untouched.
class KittiBagWriter {
 public:
  /// @throws std::runtime_error when the bag cannot be created (path named in the message).
  KittiBagWriter(const std::string& path, const StereoLidarRig& rig,
                 BagCompression compression = BagCompression::kNone);
  ~KittiBagWriter();
  KittiBagWriter(const KittiBagWriter&) = delete;
  KittiBagWriter& operator=(const KittiBagWriter&) = delete;

  /// @throws std::invalid_argument when the images are not CV_8UC3 of rig.camera.size, a depth
  ///         image is not CV_32FC1 of that size, the scan is malformed, or the stamp is not
  ///         positive and later than the previous frame's; std::logic_error after close().
  void write(const StereoLidarFrame& frame);
  /// Finishes the bag and moves it to `path`. Idempotent. @throws std::runtime_error on I/O errors.
  void close();
  std::size_t framesWritten() const;
  const std::string& path() const;
  const StereoLidarRig& rig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace listereo::rosio
