#include "listereo/core/kitti/raw_drive_writer.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/png.h"
#include "listereo/core/kitti/raw_drive.h"
#include "listereo/core/kitti/timestamps.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/util/atomic_file.h"

namespace fs = std::filesystem;

namespace listereo {
namespace {

void createFolder(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot create " + path + ": " + ec.message());
}

void requireImage(const cv::Mat& m, int type, const cv::Size& size, const char* what) {
  if (m.type() != type || m.size() != size)
    throw std::invalid_argument(std::string("KittiRawDriveWriter: ") + what + " is " + std::to_string(m.cols) + "x" +
                                std::to_string(m.rows) + " of type " + std::to_string(m.type()) + ", expected " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) + " of type " +
                                std::to_string(type));
}

}  // namespace

KittiRawDriveWriter::KittiRawDriveWriter(const std::string& date_dir, const std::string& drive,
                                         const StereoLidarRig& rig, double rate_hz, const Eigen::Vector3d& left_offset)
    : rig_(rig), drive_dir_(date_dir + "/" + drive) {
  if (drive.empty() || drive.find('/') != std::string::npos)
    throw std::invalid_argument("KittiRawDriveWriter: drive name \"" + drive + "\" must be one non-empty folder name");
  if (!(rate_hz > 0)) throw std::invalid_argument("KittiRawDriveWriter: rate_hz must be positive");
  half_sweep_ns_ = static_cast<std::int64_t>(std::llround(0.5e9 / rate_hz));
  for (const char* sub : {"image_02/data", "image_03/data"}) createFolder(drive_dir_ + "/" + sub);
  writeKittiRawCalib(date_dir, rig_, left_offset);
}

KittiRawDriveWriter::~KittiRawDriveWriter() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() reports errors to callers that call it.
  }
}

void KittiRawDriveWriter::write(const StereoLidarFrame& f) {
  const cv::Size size = rig_.camera.size;
  requireImage(f.left, CV_8UC3, size, "left image");
  requireImage(f.right, CV_8UC3, size, "right image");
  if (!f.depth_sparse.empty()) requireImage(f.depth_sparse, CV_32FC1, size, "depth_sparse");
  if (!f.depth_gt.empty()) requireImage(f.depth_gt, CV_32FC1, size, "depth_gt");
  const bool scan = f.scan.size() > 0;
  if (frames_ == 0 && scan) {
    scans_ = true;
    createFolder(drive_dir_ + "/velodyne_points/data");
  } else if (scan != scans_) {
    throw std::invalid_argument("KittiRawDriveWriter: frame " + std::to_string(frames_) +
                                (scans_ ? " has no scan" : " has a scan") + " unlike frame 0");
  }

  const int index = static_cast<int>(frames_);
  const std::string png = kittiFrameName(index, ".png");
  writeColorPng(drive_dir_ + "/image_02/data/" + png, f.left);
  writeColorPng(drive_dir_ + "/image_03/data/" + png, f.right);
  if (scan) writeVelodyneBin(drive_dir_ + "/velodyne_points/data/" + kittiFrameName(index, ".bin"), f.scan);
  for (const auto& [kind, depth] : {std::pair{"velodyne_raw", &f.depth_sparse}, std::pair{"groundtruth", &f.depth_gt}}) {
    if (depth->empty()) continue;
    const std::string folder = drive_dir_ + "/proj_depth/" + kind + "/image_02";
    createFolder(folder);
    writeDepthPng(folder + "/" + png, *depth);
  }
  const std::string stamp = formatKittiTimestamp(f.stamp_ns);
  stamps_ += stamp + "\n";
  if (scan) {
    stamps_velo_start_ += formatKittiTimestamp(f.stamp_ns - half_sweep_ns_) + "\n";
    stamps_velo_end_ += formatKittiTimestamp(f.stamp_ns + half_sweep_ns_) + "\n";
  }
  ++frames_;
}

void KittiRawDriveWriter::close() {
  if (closed_) return;
  closed_ = true;
  util::writeFileAtomically(drive_dir_ + "/image_02/timestamps.txt", stamps_);
  util::writeFileAtomically(drive_dir_ + "/image_03/timestamps.txt", stamps_);
  if (!scans_) return;
  util::writeFileAtomically(drive_dir_ + "/velodyne_points/timestamps.txt", stamps_);
  util::writeFileAtomically(drive_dir_ + "/velodyne_points/timestamps_start.txt", stamps_velo_start_);
  util::writeFileAtomically(drive_dir_ + "/velodyne_points/timestamps_end.txt", stamps_velo_end_);
}

}  // namespace listereo
