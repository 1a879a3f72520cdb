#pragma once
/// @file The package's bag layout, which every listereo tool writes and reads: its topic and frame
/// names (kitti2bag's are its one preset) and a writer for StereoLidarFrames.

#include <memory>
#include <string>

#include "listereo/core/frame.h"

namespace listereo::rosio {

/// The topic and frame names of a bag in the package's layout.
struct BagNames {
  const char* left_image;
  const char* left_info;
  const char* right_image;
  const char* right_info;
  const char* cloud;
  const char* depth_sparse;  ///< 32FC1 [m]
  const char* depth_gt;      ///< 32FC1 [m]
  const char* tf_static;
  const char* left_frame;   ///< left optical frame
  const char* right_frame;  ///< right optical frame
  const char* lidar_frame;
  const char* base_frame;  ///< REP 105 vehicle frame (= lidar_frame's pose)
};

/// kitti2bag's names (what replay.launch expects by default), plus the depth-completion topics of this package:
/// the names BagWriter writes and BagTopics reads by default.
inline constexpr BagNames kKitti2BagNames{
    "/kitti/camera_color_left/image_raw",    "/kitti/camera_color_left/camera_info",
    "/kitti/camera_color_right/image_raw",   "/kitti/camera_color_right/camera_info",
    "/kitti/velo/pointcloud",                "/kitti/camera_color_left/depth_sparse",
    "/kitti/camera_color_left/depth_gt",     "/tf_static",
    "camera_color_left",                     "camera_color_right",
    "velo_link",                             "base_link"};

/// Chunk compression of a written bag (rosbag's; readers decompress transparently).
enum class BagCompression { kNone, kLz4, kBz2 };

/// Writes frames of one rig into a bag with the package's layout, kKitti2BagNames: bgr8 images, CameraInfo
/// (P from rig.camera in the ROS convention: left P(0,3) = 0, right P(0,3) = -fx*B; K, R = I,
/// D = plumb_bob zeros), PointCloud2 x,y,z,intensity[,ring] float32 (ring uint16) in the lidar frame,
/// 32FC1 depth images [m] with NaN = none (REP 118), and /tf_static once, latched, at the first
/// stamp (the lidar and right frames relative to the left one, the left frame relative to the base
/// frame, which sits at the lidar frame: the tree's root, REP 105).
/// Both cameras' images and camera_infos name the left optical frame (stereo_image_proc's
/// convention: image_geometry's StereoCameraModel requires one frame for the pair).
/// Every message of a frame carries the frame's stamp in its header and as its bag time.
/// Topics appear only for what a frame holds: no cloud for an empty scan, no depth message for
/// an empty depth_sparse / depth_gt.
/// The bag is written to a temporary name (path + ".partial") and renamed by close(); if the
/// writer is destroyed without close() (an error, Ctrl-C turned into an exception) the partial
/// file is removed, and an existing file at `path` is left untouched.
class BagWriter {
 public:
  /// @throws std::runtime_error when the bag cannot be created (path named in the message).
  BagWriter(const std::string& path, const StereoLidarRig& rig, BagCompression compression = BagCompression::kNone);
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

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
