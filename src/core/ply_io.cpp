#include "listereo/core/ply_io.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "listereo/util/atomic_file.h"

namespace listereo {

std::size_t writePly(const std::string& path, const OrganizedCloud& cloud) {
  std::size_t n = 0;
  for (const auto& p : cloud.points) n += std::isfinite(p.z);
  std::ostringstream out;  // written whole through an AtomicFile
  out << "ply\nformat binary_little_endian 1.0\ncomment listereo dense depth, left optical frame [m]\n"
      << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const auto& p : cloud.points) {
    if (!std::isfinite(p.z)) continue;
    const float xyz[3] = {p.x, p.y, p.z};  // x86 and ARM are little-endian: raw floats are the format
    const unsigned char rgb[3] = {p.r, p.g, p.b};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
    out.write(reinterpret_cast<const char*>(rgb), sizeof rgb);
  }
  util::writeFileAtomically(path, out.str());
  return n;
}

}  // namespace listereo
