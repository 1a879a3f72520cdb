#pragma once
/// @file KITTI raw "sync" drives read (with the depth-completion benchmark's proj_depth
/// annotations); KittiRawDriveWriter (raw_drive_writer.h) writes the same layout.
///
/// Raw drive layout (KITTI raw data, "synced+rectified"):
///   <date>/calib_cam_to_cam.txt, calib_velo_to_cam.txt
///   <date>/<date>_drive_<nnnn>_sync/image_02/data/<10 digits>.png, image_02/timestamps.txt
///                                  /image_03/data/..., image_03/timestamps.txt
///                                  /velodyne_points/data/<10 digits>.bin (optional)
///                                  /proj_depth/velodyne_raw/image_02/<10 digits>.png (optional)
///                                  /proj_depth/groundtruth/image_02/<10 digits>.png (optional)

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "listereo/core/frame.h"

namespace listereo {

/// The file name of frame `index` in a raw drive: <10 digits><ext>, e.g. 0000000042.png.
std::string kittiFrameName(int index, const std::string& ext);

struct KittiRawOptions {
  /// The folder with calib_cam_to_cam.txt and calib_velo_to_cam.txt; empty: the drive's parent.
  std::string calib_dir;
  /// Further roots searched for <drive>/proj_depth, <root>/train/<drive>/proj_depth and
  /// <root>/val/<drive>/proj_depth: the depth benchmark's data_depth_velodyne and
  /// data_depth_annotated folders, when not merged into the raw drives.
  std::vector<std::string> depth_roots;
};

/// An opened raw drive: its calibration and which frames and annotations exist.
struct KittiRawDrive {
  std::string dir;   ///< the drive folder
  std::string name;  ///< e.g. 2011_09_26_drive_0023_sync
  StereoLidarRig rig;
  Eigen::Vector3d left_offset = Eigen::Vector3d::Zero();  ///< camera 2 from camera 0 (kittiLeftOffset) [m]
  std::vector<int> frames;           ///< frame indices present in image_02 and image_03, ascending
  std::vector<std::int64_t> stamps;  ///< image_02/timestamps.txt [ns], indexed by frame index
  bool has_scans = false;            ///< velodyne_points/data holds one .bin per frame
  std::string velodyne_raw_dir;      ///< proj_depth/velodyne_raw/image_02, empty when absent
  std::string groundtruth_dir;       ///< proj_depth/groundtruth/image_02, empty when absent

  std::string framePath(const std::string& sub_dir, int index, const std::string& ext) const;
};

/// @throws std::runtime_error naming the file or folder: missing image folders or
///         timestamps, image_02 and image_03 holding different frames, fewer timestamps than
///         frames, a partial velodyne_points/data, annotations for frames without images, or a
///         malformed calibration.
KittiRawDrive openKittiRawDrive(const std::string& drive_dir, const KittiRawOptions& options = {});

/// Frame `index` (a file number, one of drive.frames): BGR images, the scan when the drive
/// has scans, the velodyne_raw / groundtruth depth [m] when annotated (KITTI annotates all but
/// the first and last 5 frames), and its image_02 stamp.
/// @throws std::runtime_error when a file is unreadable or its size differs from S_rect_02.
StereoLidarFrame loadKittiRawFrame(const KittiRawDrive& drive, int index);

}  // namespace listereo
