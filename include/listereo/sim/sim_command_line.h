#pragma once
/// @file Options of the listereo_sim tool, parsed apart from main() so that they are tested.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/sim/generator.h"

namespace listereo::sim {

struct SimCommandLine {
  SimConfig config;
  std::string bag_path;      ///< --out: the rosbag to write; empty = none
  std::string kitti_dir;     ///< --kitti-dir: the KITTI date folder to write into; empty = none
  std::string compression = "none";  ///< --compression: none, lz4 or bz2
  bool help = false;
};

/// "1242x375" -> 1242 x 375. @throws std::invalid_argument naming the text.
cv::Size parseImageSize(const std::string& text);

/// Parses the arguments after the program name. Unknown options, missing or malformed values
/// and a run without any output throw std::invalid_argument with a message that names the
/// option; roslaunch's __name:= / __log:= arguments are ignored.
SimCommandLine parseSimCommandLine(const std::vector<std::string>& args);

/// The usage text (options, defaults, presets).
std::string simUsage();

/// KITTI's drive folder name for a run: <date of the first stamp>_drive_<seed mod 10000>_sync.
std::string kittiDriveName(const SimConfig& config);

}  // namespace listereo::sim
