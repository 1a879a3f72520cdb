#pragma once
/// @file The bag layout of the kitti2bag converter, which every listereo tool writes and reads:
/// topic and frame names, and a writer for StereoLidarFrames.

#include <memory>
#include <string>

#include "listereo/core/frame.h"

namespace listereo::ros {

/// kitti2bag's names (ARCHITECTURE.md), plus the depth-completion topics of this package.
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
}  // namespace kitti_names

/// Writes frames of one rig into a bag with the kitti2bag layout: bgr8 images, CameraInfo
/// (P from calib.camera, right P(0,3) = -fx*B), PointCloud2 x,y,z,intensity[,ring] float32
/// (ring uint16) in velo_link, 32FC1 depth images, and /tf_static once (velo_link and
/// camera_color_right relative to camera_color_left).
/// The bag is written to a temporary name and renamed by close(); if the writer is destroyed
/// without close() (an error, Ctrl-C) the partial file is removed.
class KittiBagWriter {
 public:
  KittiBagWriter(const std::string& path, const KittiStereoCalib& calib);
  ~KittiBagWriter();
  KittiBagWriter(const KittiBagWriter&) = delete;
  KittiBagWriter& operator=(const KittiBagWriter&) = delete;

  /// @throws std::invalid_argument when the images do not match calib.camera.size.
  void write(const StereoLidarFrame& frame);
  void close();
  std::size_t framesWritten() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace listereo::ros
