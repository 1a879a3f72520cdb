#pragma once
/// @file KITTI object-format frames: <dir>/image_2/<6 digits>.png, image_3/, velodyne/<id>.bin,
/// calib/<id>.txt, or one frame as <dir>/calib.txt, left.png, right.png, lidar.bin.

#include <cstdint>
#include <string>
#include <vector>

#include "listereo/core/frame.h"

namespace listereo {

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
