#include "listereo/core/kitti/raw_drive.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <set>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/timestamps.h"
#include "listereo/core/kitti/velodyne_bin.h"

namespace listereo {
namespace {

namespace fs = std::filesystem;

/// Frame numbers of the <10 digits><ext> files in `dir`, ascending; other files are ignored.
std::vector<int> frameIndices(const fs::path& dir, const std::string& ext) {
  static const std::regex name("([0-9]{10})\\.(png|bin)");
  std::vector<int> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string f = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(f, m, name) && "." + m[2].str() == ext)
      out.push_back(std::stoi(m[1].str()));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void requireDir(const fs::path& p, const std::string& what) {
  if (!fs::is_directory(p)) throw std::runtime_error(what + ": folder " + p.string() + " does not exist");
}

std::string firstMissing(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> diff;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(diff));
  return diff.empty() ? "" : kittiFrameName(diff.front(), "");
}

/// The depth annotation folder `kind` (velodyne_raw, groundtruth) of a drive, or "".
std::string findAnnotations(const fs::path& drive_dir, const std::string& name, const std::string& kind,
                            const std::vector<std::string>& roots) {
  std::vector<fs::path> candidates = {drive_dir / "proj_depth"};
  for (const std::string& r : roots)
    for (const char* sub : {"", "train", "val"}) candidates.push_back(fs::path(r) / sub / name / "proj_depth");
  for (const fs::path& c : candidates)
    if (fs::is_directory(c / kind / "image_02")) return (c / kind / "image_02").string();
  return "";
}

cv::Mat readDepth(const std::string& path, const cv::Size& expected) {
  cv::Mat d = readDepthPng(path);
  if (d.size() != expected)
    throw std::runtime_error(path + " is " + std::to_string(d.cols) + "x" + std::to_string(d.rows) +
                             " but the images are " + std::to_string(expected.width) + "x" +
                             std::to_string(expected.height));
  return d;
}

}  // namespace

std::string kittiFrameName(int index, const std::string& ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%010d", index);
  return buf + ext;
}

std::string KittiRawDrive::framePath(const std::string& sub_dir, int index, const std::string& ext) const {
  return (fs::path(dir) / sub_dir / kittiFrameName(index, ext)).string();
}

KittiRawDrive openKittiRawDrive(const std::string& drive_dir, const KittiRawOptions& options) {
  fs::path dir = fs::path(drive_dir).lexically_normal();
  if (!dir.has_filename()) dir = dir.parent_path();  // "drive/" -> "drive"
  requireDir(dir, "KITTI raw drive");
  KittiRawDrive d;
  d.dir = dir.string();
  d.name = dir.filename().string();
  const fs::path calib_dir = options.calib_dir.empty() ? fs::absolute(dir).parent_path() : fs::path(options.calib_dir);
  for (const char* f : {"calib_cam_to_cam.txt", "calib_velo_to_cam.txt"})
    if (!fs::is_regular_file(calib_dir / f))
      throw std::runtime_error("KITTI raw drive " + d.name + ": calibration file " + (calib_dir / f).string() +
                               " does not exist (give the date folder with --calib-dir)");
  d.rig = loadKittiRawCalib((calib_dir / "calib_cam_to_cam.txt").string(),
                            (calib_dir / "calib_velo_to_cam.txt").string(), &d.left_offset);

  requireDir(dir / "image_02" / "data", "KITTI raw drive " + d.name);
  requireDir(dir / "image_03" / "data", "KITTI raw drive " + d.name);
  d.frames = frameIndices(dir / "image_02" / "data", ".png");
  const std::vector<int> right = frameIndices(dir / "image_03" / "data", ".png");
  if (d.frames.empty()) throw std::runtime_error("KITTI raw drive " + d.name + ": image_02/data holds no frames");
  if (d.frames != right) {
    const std::string a = firstMissing(d.frames, right), b = firstMissing(right, d.frames);
    throw std::runtime_error("KITTI raw drive " + d.name + ": image_02 has " + std::to_string(d.frames.size()) +
                             " frames but image_03 has " + std::to_string(right.size()) + " (" +
                             (a.empty() ? "image_02 lacks " + b : "image_03 lacks " + a) + ".png)");
  }
  d.stamps = readKittiTimestamps((dir / "image_02" / "timestamps.txt").string());
  if (d.stamps.size() <= static_cast<std::size_t>(d.frames.back()))
    throw std::runtime_error("KITTI raw drive " + d.name + ": image_02/timestamps.txt has " +
                             std::to_string(d.stamps.size()) + " lines but the frames go up to " +
                             kittiFrameName(d.frames.back(), ".png"));

  if (fs::is_directory(dir / "velodyne_points" / "data")) {
    const std::vector<int> scans = frameIndices(dir / "velodyne_points" / "data", ".bin");
    const std::string missing = firstMissing(d.frames, scans);
    if (!missing.empty())
      throw std::runtime_error("KITTI raw drive " + d.name + ": velodyne_points/data has " +
                               std::to_string(scans.size()) + " scans for " + std::to_string(d.frames.size()) +
                               " frames (no " + missing + ".bin)");
    d.has_scans = true;
  }
  for (auto [kind, out] : {std::pair{"velodyne_raw", &d.velodyne_raw_dir}, std::pair{"groundtruth", &d.groundtruth_dir}}) {
    *out = findAnnotations(dir, d.name, kind, options.depth_roots);
    if (out->empty()) continue;
    const std::string orphan = firstMissing(frameIndices(*out, ".png"), d.frames);
    if (!orphan.empty())
      throw std::runtime_error("KITTI raw drive " + d.name + ": " + *out + "/" + orphan +
                               ".png has no image_02 frame (annotations of another drive?)");
  }
  return d;
}

StereoLidarFrame loadKittiRawFrame(const KittiRawDrive& d, int index) {
  if (!std::binary_search(d.frames.begin(), d.frames.end(), index))
    throw std::runtime_error("KITTI raw drive " + d.name + " has no frame " + kittiFrameName(index, ""));
  StereoLidarFrame f;
  f.stamp_ns = d.stamps.at(static_cast<std::size_t>(index));
  const cv::Size size = d.rig.camera.size;
  f.left = readColorPng(d.framePath("image_02/data", index, ".png"), size, "S_rect_02");
  f.right = readColorPng(d.framePath("image_03/data", index, ".png"), size, "S_rect_03");
  if (d.has_scans) f.scan = readVelodyneBin(d.framePath("velodyne_points/data", index, ".bin"));
  const auto annotation = [&](const std::string& folder) {
    const fs::path p = fs::path(folder) / kittiFrameName(index, ".png");
    return (!folder.empty() && fs::is_regular_file(p)) ? readDepth(p.string(), size) : cv::Mat();
  };
  f.depth_sparse = annotation(d.velodyne_raw_dir);
  f.depth_gt = annotation(d.groundtruth_dir);
  return f;
}

}  // namespace listereo
