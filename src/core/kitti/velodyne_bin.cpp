#include "listereo/core/kitti/velodyne_bin.h"

#include <fstream>
#include <stdexcept>

#include "listereo/util/atomic_file.h"

namespace listereo {

LidarScan readVelodyneBin(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error("cannot open Velodyne scan " + path);
  const std::streamoff bytes = in.tellg();
  constexpr std::streamoff kPointBytes = 4 * sizeof(float);
  if (bytes % kPointBytes != 0)
    throw std::runtime_error(path + ": size " + std::to_string(bytes) +
                             " bytes is not a multiple of 16 (x, y, z, reflectance float32): truncated or not a KITTI .bin");
  LidarScan scan;
  scan.xyzi.resize(static_cast<std::size_t>(bytes / sizeof(float)));
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(scan.xyzi.data()), bytes))
    throw std::runtime_error("cannot read Velodyne scan " + path);
  return scan;
}

void writeVelodyneBin(const std::string& path, const LidarScan& scan) {
  util::writeFileAtomically(path, scan.xyzi.data(), scan.xyzi.size() * sizeof(float));
}

}  // namespace listereo
