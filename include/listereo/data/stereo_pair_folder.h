#pragma once
/// @file A folder of rectified stereo pairs without LiDAR or ground truth (a user's recording, the
/// Middlebury-style layout of public pairs) as training samples for the photometric and smoothness
/// terms. Layout, either of:
///   left/NAME.EXT + right/NAME.EXT          (a recording, e.g. image_view's extract_images per camera)
///   [NAME_]left.EXT + [NAME_]right.EXT      (left.png + right.png; urban1_left.pgm + urban1_right.pgm)
/// EXT: png, jpg, jpeg, pgm, ppm, bmp, tif, tiff; grey images are read as BGR. The rig comes from a
/// calibration YAML (docs/training.md, "Real stereo pairs"):
///   fx: 721.5          # [px]
///   baseline: 0.537    # [m], right camera at +x
///   rectified: true    # required: pairs must be rectified (rows aligned); checked on the pixels too
///   fy, cx, cy, doffs  # optional [px]: fy = fx, principal point at the image centre, doffs 0
///   pairs: DIR         # optional: the images' folder, relative to the YAML (default: its own folder)
///   left_folder, right_folder  # optional: the subfolders' names (left, right; a KITTI raw drive: image_02/data)
/// A folder holds its calibration as stereo_pairs.yaml; a YAML given instead of a folder describes
/// pairs elsewhere (read-only data sets) without writing into them.

#include <cstddef>
#include <string>
#include <vector>

#include "listereo/data/training_sample.h"

namespace listereo::data {

/// The calibration file a pair folder holds.
inline constexpr const char* kStereoPairCalibration = "stereo_pairs.yaml";

struct StereoPairCalibration {
  double fx = 0, fy = 0;  ///< [px]; fy 0 = fx
  double cx = -1, cy = -1;  ///< [px]; negative = the image centre
  double doffs = 0;       ///< cx_left - cx_right [px]
  double baseline = 0;    ///< [m]
  bool rectified = false;
};

struct StereoPairFiles {
  std::string left, right;  ///< image paths
};

struct StereoPairFolder {
  std::string calibration_file;  ///< the YAML the rig came from
  std::string images;            ///< the folder of the pairs
  std::string left_folder = "left", right_folder = "right";  ///< its subfolders, in the subfolder layout
  StereoPairCalibration calibration;
  std::vector<StereoPairFiles> pairs;  ///< in file-name order
};

/// Reads the description of `entry`: a folder holding stereo_pairs.yaml, or such a YAML.
/// @throws std::invalid_argument naming the file: no calibration, a bad or unknown key, rectified
///         not true, no pairs, a left image without its right image (or the reverse)
StereoPairFolder openStereoPairFolder(const std::string& entry);

/// Pair `i` as a training sample: BGR images, sparse depth all zeros (no return), no ground truth,
/// no rings; stamp_ns = i. The rig passes StereoCamera's checks (core/stereo_camera.h).
/// @param check_rows measure the row alignment (data/row_alignment.h): refused beyond 1 px
/// @throws std::invalid_argument naming the files: unreadable, sizes differ, a bad rig, rows not aligned
TrainingSample readStereoPair(const StereoPairFolder& folder, std::size_t i, bool check_rows);

/// The largest vertical offset [px] between matched rows accepted as rectified.
inline constexpr double kMaxRowOffset = 1.0;

}  // namespace listereo::data
