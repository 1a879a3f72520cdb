#include "listereo/core/kitti/split.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <random>
#include <regex>
#include <stdexcept>

#include "listereo/util/atomic_file.h"

namespace listereo {
namespace {

namespace fs = std::filesystem;

const std::regex& driveRegex() {
  static const std::regex r("(\\d{4}_\\d{2}_\\d{2})_drive_\\d{4}_sync");
  return r;
}

/// Uniform integer in [0, n) from a 64-bit generator by rejection (std::uniform_int_distribution
/// is implementation-defined, and the split must be the same everywhere).
std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do x = rng();
  while (x >= limit);
  return x % n;
}

}  // namespace

std::string kittiDriveDate(const std::string& drive) {
  std::smatch m;
  if (!std::regex_match(drive, m, driveRegex()))
    throw std::invalid_argument("\"" + drive + "\" is not a KITTI raw drive name (YYYY_MM_DD_drive_NNNN_sync)");
  return m[1];
}

std::vector<KittiFrameRef> readKittiFrameList(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open frame list " + path);
  // drive, then either "/.../<10 digits>.png" or whitespace, a number and an optional side.
  static const std::regex path_form("(?:.*/)?(\\d{4}_\\d{2}_\\d{2}_drive_\\d{4}_sync)/(.*/)?(\\d{10})\\.png");
  static const std::regex pair_form("(?:\\d{4}_\\d{2}_\\d{2}/)?(\\d{4}_\\d{2}_\\d{2}_drive_\\d{4}_sync)\\s+(\\d+)(?:\\s+([lr]))?");
  std::vector<KittiFrameRef> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const std::string text = line.substr(b, line.find_last_not_of(" \t\r") - b + 1);
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    std::smatch m;
    bool right = false;
    if (std::regex_match(text, m, path_form)) {
      right = m[2].str().find("image_03") != std::string::npos;
      out.push_back({m[1], std::stoi(m[3])});
    } else if (std::regex_match(text, m, pair_form)) {
      right = m[3].matched && m[3] == "r";
      out.push_back({m[1], std::stoi(m[2])});
    } else {
      throw std::runtime_error(where + "expected \"<date>_drive_<nnnn>_sync <frame>\" or a path to a frame's .png, got \"" +
                               text + "\"");
    }
    if (right)
      throw std::runtime_error(where + "names the right camera; list frames by their left image (image_02, side l)");
  }
  if (out.empty()) throw std::runtime_error("frame list " + path + " is empty");
  return out;
}

void writeKittiFrameList(const std::string& path, const std::vector<KittiFrameRef>& frames) {
  std::string out;
  char buf[16];
  for (const KittiFrameRef& f : frames) {
    std::snprintf(buf, sizeof(buf), "%010d", f.frame);
    out += f.drive + " " + buf + "\n";
  }
  util::writeFileAtomically(path, out);
}

std::vector<KittiFrameRef> listAnnotatedFrames(const std::string& root) {
  if (!fs::is_directory(root)) throw std::runtime_error("depth benchmark folder " + root + " does not exist");
  static const std::regex png("(\\d{10})\\.png");
  std::vector<KittiFrameRef> out;
  for (const auto& drive : fs::directory_iterator(root)) {
    const std::string name = drive.path().filename().string();
    const fs::path gt = drive.path() / "proj_depth" / "groundtruth" / "image_02";
    if (!std::regex_match(name, driveRegex()) || !fs::is_directory(gt)) continue;
    for (const auto& f : fs::directory_iterator(gt)) {
      std::smatch m;
      const std::string file = f.path().filename().string();
      if (std::regex_match(file, m, png)) out.push_back({name, std::stoi(m[1])});
    }
  }
  if (out.empty())
    throw std::runtime_error(root + " holds no <drive>/proj_depth/groundtruth/image_02/*.png (give the val or train folder)");
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::vector<KittiFrameRef>> randomSplit(std::vector<KittiFrameRef> frames,
                                                    const std::vector<std::size_t>& sizes, std::uint64_t seed) {
  const std::size_t total = std::accumulate(sizes.begin(), sizes.end(), std::size_t{0});
  if (total > frames.size())
    throw std::invalid_argument("randomSplit: parts of " + std::to_string(total) + " frames from only " +
                                std::to_string(frames.size()));
  std::sort(frames.begin(), frames.end());  // independent of directory order
  std::mt19937_64 rng(seed);
  for (std::size_t i = frames.size(); i > 1; --i) std::swap(frames[i - 1], frames[uniformBelow(rng, i)]);
  std::vector<std::vector<KittiFrameRef>> parts;
  auto it = frames.begin();
  for (const std::size_t n : sizes) {
    parts.emplace_back(it, it + static_cast<std::ptrdiff_t>(n));
    std::sort(parts.back().begin(), parts.back().end());
    it += static_cast<std::ptrdiff_t>(n);
  }
  return parts;
}

}  // namespace listereo
