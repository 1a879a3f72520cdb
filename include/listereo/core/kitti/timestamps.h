#pragma once
/// @file KITTI raw-drive timestamps (image_02/timestamps.txt, velodyne_points/timestamps*.txt).

#include <cstdint>
#include <string>
#include <vector>

namespace listereo {

/// "2011-09-26 13:02:25.594360375" -> [ns since the epoch], full precision. KITTI gives no time
/// zone: the clock reading is taken as UTC, so stamps do not depend on the reader's locale.
/// @throws std::invalid_argument naming the text when it is not such a date and time.
std::int64_t parseKittiTimestamp(const std::string& text);
/// The inverse, always with 9 fractional digits.
std::string formatKittiTimestamp(std::int64_t stamp_ns);

/// One stamp per line (timestamps.txt). @throws std::runtime_error naming file:line.
std::vector<std::int64_t> readKittiTimestamps(const std::string& path);

}  // namespace listereo
