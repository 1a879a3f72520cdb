#pragma once
/// @file The KITTI importer behind `kitti_to_bag`: raw drives (with depth-completion
/// annotations), object-format frames and split lists to bags with the kitti2bag layout.
/// KITTI folders are read by core/kitti/ (raw_drive.h, object.h), bags written by BagWriter, so a failure
/// at any frame leaves no partial bag behind.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "listereo/core/kitti/object.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/core/kitti/split.h"
#include "listereo/rosio/bag_layout.h"

namespace listereo::rosio {

/// Object frames carry no time: frame k of a bag is stamped kObjectStamp0 + k * kObjectPeriod [ns].
inline constexpr std::int64_t kObjectStamp0 = 1000000000;  ///< 1 s after the epoch (0 means "latest" to tf)
inline constexpr std::int64_t kObjectPeriod = 100000000;   ///< 0.1 s, KITTI's 10 Hz

/// After each frame. A callback may throw (e.g. on Ctrl-C) to stop: the bag is then removed.
struct ImportProgress {
  std::string bag;     ///< the bag being written
  std::size_t done = 0, total = 0;  ///< frames of this bag
};
using ProgressCallback = std::function<void(const ImportProgress&)>;

struct KittiImportOptions {
  BagCompression compression = BagCompression::kNone;
  ProgressCallback progress;  ///< optional
};

/// What went into one bag.
struct ImportReport {
  std::string bag;
  std::size_t frames = 0;
  std::size_t with_scan = 0;          ///< frames with a Velodyne cloud
  std::size_t with_sparse_depth = 0;  ///< frames with a velodyne_raw depth image
  std::size_t with_ground_truth = 0;  ///< frames with a groundtruth depth image
  /// Frames whose scan file holds no point (a 0-byte .bin: a copy that failed?); their cloud is
  /// empty, so the node sees no LiDAR there. Named by their .bin file.
  std::vector<std::string> empty_scans;
};

/// A raw drive (all frames, or the given file numbers, in ascending order) to one bag: images,
/// camera_info, tf_static, the clouds when the drive has .bin scans, and
/// depth_sparse / depth_gt where proj_depth annotations exist; stamps from image_02/timestamps.txt.
/// @throws std::runtime_error for a drive without any LiDAR data (no scans, no velodyne_raw),
///         an unknown frame, or any error of the files (see openKittiRawDrive, loadKittiRawFrame).
ImportReport importKittiRawDrive(const KittiRawDrive& drive, const std::string& bag_path,
                                 const std::vector<int>& frames = {}, const KittiImportOptions& options = {});

/// Object frames to one bag, in the given order, stamped as described at kObjectStamp0.
/// @throws std::runtime_error when frames have different calibrations (KITTI's object frames come
///         from several days: give each calibration its own bag) or a file is bad.
ImportReport importKittiObjectFrames(const std::vector<KittiObjectFiles>& frames, const std::string& bag_path,
                                     const KittiImportOptions& options = {});

/// The paper's protocol: each list file becomes a folder <out_dir>/<list name without
/// extension>/ with one bag per drive (<drive>.bag; a bag is one rig). Raw drives are found as
/// <raw_root>/<date>/<drive>, with the calibration in <raw_root>/<date>. Every list, drive and
/// frame is checked before the first bag is written.
std::vector<ImportReport> importKittiSplits(const std::string& raw_root, const std::vector<std::string>& list_files,
                                            const std::string& out_dir, const KittiRawOptions& raw_options = {},
                                            const KittiImportOptions& options = {});

}  // namespace listereo::rosio
