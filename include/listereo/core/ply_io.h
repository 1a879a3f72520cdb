#pragma once
/// @file Dense clouds as PLY files (binary little-endian, x y z float [m] + red green blue uchar),
/// readable by MeshLab, CloudCompare, Open3D and pcl_viewer (via pcl_ply2pcd).

#include <string>

#include "listereo/core/depth_conversions.h"

namespace listereo {

/// Writes the finite points of `cloud` (NaN points of an organized cloud are skipped).
/// @return the number of points written. @throws std::runtime_error when the file cannot be written.
std::size_t writePly(const std::string& path, const OrganizedCloud& cloud);

}  // namespace listereo
