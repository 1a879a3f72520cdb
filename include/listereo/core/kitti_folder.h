#pragma once
/// @file KITTI folders, read and written: raw "sync" drives (with the depth-completion
/// benchmark's proj_depth annotations) and object-format frames. The KITTI importer reads them;
/// the synthetic generator writes the same raw-drive layout, so both share one format.
///
/// Raw drive layout (KITTI raw data, "synced+rectified"):
///   <date>/calib_cam_to_cam.txt, calib_velo_to_cam.txt
///   <date>/<date>_drive_<nnnn>_sync/image_02/data/<10 digits>.png, image_02/timestamps.txt
///                                  /image_03/data/..., image_03/timestamps.txt
///                                  /velodyne_points/data/<10 digits>.bin (optional)
///                                  /proj_depth/velodyne_raw/image_02/<10 digits>.png (optional)
///                                  /proj_depth/groundtruth/image_02/<10 digits>.png (optional)
/// Object layout: <dir>/image_2/<6 digits>.png, image_3/, velodyne/<id>.bin, calib/<id>.txt, or
/// one frame as <dir>/calib.txt, left.png, right.png, lidar.bin.

#include <cstdint>
#include <string>
#include <vector>

#include "listereo/core/frame.h"
#include "listereo/core/kitti_calib.h"

namespace listereo {

// ---- timestamps ----------------------------------------------------------------------------

/// "2011-09-26 13:02:25.594360375" -> [ns since the epoch], full precision. KITTI gives no time
/// zone: the clock reading is taken as UTC, so stamps do not depend on the reader's locale.
/// @throws std::invalid_argument naming the text when it is not such a date and time.
std::int64_t parseKittiTimestamp(const std::string& text);
/// The inverse, always with 9 fractional digits.
std::string formatKittiTimestamp(std::int64_t stamp_ns);

/// One stamp per line (timestamps.txt). @throws std::runtime_error naming file:line.
std::vector<std::int64_t> readKittiTimestamps(const std::string& path);
void writeKittiTimestamps(const std::string& path, const std::vector<std::int64_t>& stamps_ns);

// ---- raw drives ----------------------------------------------------------------------------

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
  std::vector<int> frames;          ///< frame indices present in image_02 and image_03, ascending
  std::vector<std::int64_t> stamps;  ///< image_02/timestamps.txt [ns], indexed by frame index
  bool has_scans = false;           ///< velodyne_points/data holds one .bin per frame
  std::string velodyne_raw_dir;     ///< proj_depth/velodyne_raw/image_02, empty when absent
  std::string groundtruth_dir;      ///< proj_depth/groundtruth/image_02, empty when absent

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

/// Writes `sequence` as frames 0..N-1 of the raw drive <date_dir>/<drive_name> with its two
/// calibration files (R_rect_00 = I, P_rect_02 = K [I | left_offset], P_rect_03 with -fx*B),
/// both image folders with timestamps, velodyne_points when the frames have scans, and
/// proj_depth/velodyne_raw and groundtruth for the frames that hold them.
/// Scans are stored without rings (.bin has none). @throws std::runtime_error on I/O errors,
/// std::invalid_argument for frames without images or with scans on only some frames.
void writeKittiRawDrive(const std::string& date_dir, const std::string& drive_name,
                        const StereoLidarSequence& sequence);

// ---- object format -------------------------------------------------------------------------

struct KittiObjectFiles {
  std::string id;  ///< e.g. 000123, or the folder name for a single frame
  std::string calib, left, right, velodyne;
};

/// The frames of an object-format folder (image_2/ layout, sorted by id; `ids` selects some),
/// or the single frame of a calib.txt + left.png + right.png + lidar.bin folder.
/// @throws std::runtime_error naming the first missing file.
std::vector<KittiObjectFiles> listKittiObjectFrames(const std::string& dir, const std::vector<std::string>& ids = {});

struct KittiObjectFrame {
  StereoLidarFrame frame;
  StereoLidarRig rig;
};

/// Loads one object frame (object files have no time: the caller gives the stamp [ns]).
KittiObjectFrame loadKittiObjectFrame(const KittiObjectFiles& files, std::int64_t stamp_ns);

}  // namespace listereo
