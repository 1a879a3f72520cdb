#include "listereo/core/kitti/object.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/velodyne_bin.h"

namespace listereo {

namespace fs = std::filesystem;

std::vector<KittiObjectFiles> listKittiObjectFrames(const std::string& dir_name, const std::vector<std::string>& ids) {
  const fs::path dir(dir_name);
  if (!fs::is_directory(dir)) throw std::runtime_error("KITTI object frames: folder " + dir_name + " does not exist");
  const auto require = [](const fs::path& p) {
    if (!fs::is_regular_file(p)) throw std::runtime_error("KITTI object frame: " + p.string() + " does not exist");
    return p.string();
  };
  std::vector<KittiObjectFiles> out;
  if (!fs::is_directory(dir / "image_2")) {  // a single frame: calib.txt, left.png, right.png, lidar.bin
    if (!ids.empty()) throw std::runtime_error(dir_name + " holds a single frame (no image_2/): frame ids do not apply");
    const fs::path abs = fs::absolute(dir).lexically_normal();
    out.push_back({(abs.has_filename() ? abs : abs.parent_path()).filename().string(), require(dir / "calib.txt"),
                   require(dir / "left.png"), require(dir / "right.png"), require(dir / "lidar.bin")});
    return out;
  }
  std::vector<std::string> wanted = ids;
  if (wanted.empty()) {
    for (const auto& e : fs::directory_iterator(dir / "image_2"))
      if (e.path().extension() == ".png") wanted.push_back(e.path().stem().string());
    std::sort(wanted.begin(), wanted.end());
    if (wanted.empty()) throw std::runtime_error("KITTI object frames: " + (dir / "image_2").string() + " holds no .png");
  }
  for (const std::string& id : wanted)
    out.push_back({id, require(dir / "calib" / (id + ".txt")), require(dir / "image_2" / (id + ".png")),
                   require(dir / "image_3" / (id + ".png")), require(dir / "velodyne" / (id + ".bin"))});
  return out;
}

KittiObjectFrame loadKittiObjectFrame(const KittiObjectFiles& files, std::int64_t stamp_ns) {
  KittiObjectFrame o;
  o.frame.stamp_ns = stamp_ns;
  o.frame.left = readColorPng(files.left);
  o.rig = loadKittiObjectCalib(files.calib, o.frame.left.size());
  o.frame.right = readColorPng(files.right, o.frame.left.size(), "the left image " + files.left);
  o.frame.scan = readVelodyneBin(files.velodyne);
  return o;
}

}  // namespace listereo
