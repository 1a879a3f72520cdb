#include "listereo/rosio/kitti_import.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "listereo/util/atomic_file.h"

namespace listereo::rosio {
namespace {

namespace fs = std::filesystem;

/// Same rig up to the digits a calibration file prints.
bool sameRig(const StereoLidarRig& a, const StereoLidarRig& b) {
  const StereoCamera &x = a.camera, &y = b.camera;
  constexpr double kTol = 1e-9;
  return x.size == y.size && std::abs(x.fx - y.fx) < kTol && std::abs(x.fy - y.fy) < kTol &&
         std::abs(x.cx - y.cx) < kTol && std::abs(x.cy - y.cy) < kTol && std::abs(x.baseline - y.baseline) < kTol &&
         std::abs(x.doffs - y.doffs) < kTol && (a.T_cam_lidar.matrix() - b.T_cam_lidar.matrix()).cwiseAbs().maxCoeff() < kTol;
}

void count(const StereoLidarFrame& f, ImportReport& r) {
  ++r.frames;
  r.with_scan += f.scan.size() > 0;
  r.with_sparse_depth += !f.depth_sparse.empty();
  r.with_ground_truth += !f.depth_gt.empty();
}

void report(const KittiImportOptions& o, const ImportReport& r, std::size_t total) {
  if (o.progress) o.progress({r.bag, r.frames, total});
}

}  // namespace

ImportReport importKittiRawDrive(const KittiRawDrive& drive, const std::string& bag_path, const std::vector<int>& frames,
                                 const KittiImportOptions& options) {
  if (!drive.has_scans && drive.velodyne_raw_dir.empty())
    throw std::runtime_error("KITTI raw drive " + drive.name +
                             " has neither velodyne_points/data nor proj_depth/velodyne_raw/image_02: the bag would "
                             "have no LiDAR input (give the depth benchmark's folder with --depth-root)");
  std::vector<int> selected = frames.empty() ? drive.frames : frames;
  std::sort(selected.begin(), selected.end());
  selected.erase(std::unique(selected.begin(), selected.end()), selected.end());
  for (const int i : selected)
    if (!std::binary_search(drive.frames.begin(), drive.frames.end(), i))
      throw std::runtime_error("KITTI raw drive " + drive.name + " has no frame " + std::to_string(i) +
                               " (its image_02/data holds " + std::to_string(drive.frames.size()) + " frames)");

  ImportReport r;
  r.bag = bag_path;
  BagWriter writer(bag_path, drive.rig, options.compression);
  for (const int i : selected) {
    const StereoLidarFrame f = loadKittiRawFrame(drive, i);
    try {
      writer.write(f);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("KITTI raw drive " + drive.name + ", frame " + std::to_string(i) + ": " + e.what());
    }
    count(f, r);
    if (drive.has_scans && f.scan.size() == 0) r.empty_scans.push_back(drive.name + " frame " + std::to_string(i));
    report(options, r, selected.size());
  }
  writer.close();
  return r;
}

ImportReport importKittiObjectFrames(const std::vector<KittiObjectFiles>& frames, const std::string& bag_path,
                                     const KittiImportOptions& options) {
  if (frames.empty()) throw std::runtime_error("no KITTI object frames to write to " + bag_path);
  // The writer needs the calibration up front: the first frame gives it.
  KittiObjectFrame first = loadKittiObjectFrame(frames.front(), kObjectStamp0);
  ImportReport r;
  r.bag = bag_path;
  BagWriter writer(bag_path, first.rig, options.compression);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const KittiObjectFrame o =
        k == 0 ? std::move(first) : loadKittiObjectFrame(frames[k], kObjectStamp0 + static_cast<std::int64_t>(k) * kObjectPeriod);
    if (k > 0 && !sameRig(o.rig, writer.rig()))
      throw std::runtime_error("KITTI object frame " + frames[k].id + " (" + frames[k].calib +
                               ") has another calibration than frame " + frames.front().id +
                               ": a bag holds one rig, write these frames to separate bags");
    writer.write(o.frame);
    count(o.frame, r);
    if (o.frame.scan.size() == 0) r.empty_scans.push_back(frames[k].velodyne);
    report(options, r, frames.size());
  }
  writer.close();
  return r;
}

std::vector<ImportReport> importKittiSplits(const std::string& raw_root, const std::vector<std::string>& list_files,
                                            const std::string& out_dir, const KittiRawOptions& raw_options,
                                            const KittiImportOptions& options) {
  if (list_files.empty()) throw std::runtime_error("no frame list given");
  struct Job {
    std::string bag;
    std::string drive;
    std::vector<int> frames;
  };
  std::vector<Job> jobs;
  std::map<std::string, KittiRawDrive> drives;
  for (const std::string& list : list_files) {
    const std::string part = util::fileInFolder(out_dir, fs::path(list).stem().string(), "frame list " + list + ": its name");
    std::map<std::string, std::vector<int>> by_drive;
    for (const KittiFrameRef& f : readKittiFrameList(list)) by_drive[f.drive].push_back(f.frame);
    for (auto& [drive, frame_ids] : by_drive) {
      if (!drives.count(drive)) {
        KittiRawOptions o = raw_options;
        const fs::path date_dir = fs::path(raw_root) / kittiDriveDate(drive);
        if (o.calib_dir.empty()) o.calib_dir = date_dir.string();
        drives.emplace(drive, openKittiRawDrive((date_dir / drive).string(), o));
      }
      const KittiRawDrive& d = drives.at(drive);
      for (const int i : frame_ids)
        if (!std::binary_search(d.frames.begin(), d.frames.end(), i))
          throw std::runtime_error(list + ": frame " + std::to_string(i) + " of " + drive + " is not in " + d.dir);
      jobs.push_back({(fs::path(part) / (drive + ".bag")).string(), drive, frame_ids});
    }
  }
  std::vector<ImportReport> reports;
  for (const Job& j : jobs) {
    fs::create_directories(fs::path(j.bag).parent_path());
    reports.push_back(importKittiRawDrive(drives.at(j.drive), j.bag, j.frames, options));
  }
  return reports;
}

}  // namespace listereo::rosio
