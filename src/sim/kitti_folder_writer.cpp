#include "listereo/sim/kitti_folder_writer.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti_folder.h"
#include "listereo/core/kitti_io.h"

namespace fs = std::filesystem;

namespace listereo::sim {
namespace {

// 17 significant digits: the numbers read back bit for bit.
std::string numbers(const std::vector<double>& v) {
  std::string out;
  char buf[40];
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::snprintf(buf, sizeof(buf), "%s%.16e", i ? " " : "", v[i]);
    out += buf;
  }
  return out;
}

std::vector<double> rowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> v;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  return v;
}

std::string frameName(std::size_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%010zu%s", index, ext);
  return buf;
}

std::ofstream openText(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  return out;
}

void requireImage(const cv::Mat& m, int type, const cv::Size& size, const char* what) {
  if (m.type() != type || m.size() != size)
    throw std::invalid_argument(std::string("KittiFolderWriter: ") + what + " is " + std::to_string(m.cols) + "x" +
                                std::to_string(m.rows) + " of type " + std::to_string(m.type()) + ", expected " +
                                std::to_string(size.width) + "x" + std::to_string(size.height) + " of type " +
                                std::to_string(type));
}

void writePng(const std::string& path, const cv::Mat& image) {
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write " + path);
}

}  // namespace

void writeKittiRawCalib(const std::string& date_dir, const StereoLidarRig& rig) {
  const StereoCamera& cam = rig.camera;
  const Eigen::Matrix3d K = cam.K();
  Eigen::Matrix3d K_right = K;
  K_right(0, 2) = cam.cx - cam.doffs;
  // Optical centres relative to camera 0 as KITTI's T_0x (p_camx = p_cam0 + T_0x): the grey pair
  // 00/01 and the colour pair 02/03 share the baseline; camera 2 keeps the calibration's offset.
  const Eigen::Vector3d t_base(-cam.baseline, 0, 0);
  const Eigen::Vector3d offsets[4] = {Eigen::Vector3d::Zero(), t_base, cam.left_offset, cam.left_offset + t_base};
  const std::vector<double> size = {static_cast<double>(cam.size.width), static_cast<double>(cam.size.height)};
  const std::vector<double> identity = rowMajor(Eigen::Matrix3d::Identity());

  std::ofstream c = openText(date_dir + "/calib_cam_to_cam.txt");
  c << "calib_time: synthetic (listereo_sim)\ncorner_dist: " << numbers({0.0995}) << "\n";
  for (int k = 0; k < 4; ++k) {
    const Eigen::Matrix3d& Kk = (k % 2 == 1) ? K_right : K;
    Eigen::Matrix<double, 3, 4> P;
    P.leftCols<3>() = Kk;
    P.col(3) = Kk * offsets[k];
    char id[4];
    std::snprintf(id, sizeof(id), "%02d", k);
    c << "S_" << id << ": " << numbers(size) << "\n"
      << "K_" << id << ": " << numbers(rowMajor(Kk)) << "\n"
      << "D_" << id << ": " << numbers({0, 0, 0, 0, 0}) << "\n"
      << "R_" << id << ": " << numbers(identity) << "\n"
      << "T_" << id << ": " << numbers({offsets[k].x(), offsets[k].y(), offsets[k].z()}) << "\n"
      << "S_rect_" << id << ": " << numbers(size) << "\n"
      << "R_rect_" << id << ": " << numbers(identity) << "\n"
      << "P_rect_" << id << ": " << numbers(rowMajor(P)) << "\n";
  }
  if (!c.flush()) throw std::runtime_error("cannot write " + date_dir + "/calib_cam_to_cam.txt");

  // KITTI's chain is p_cam2 = R_rect_00 * (R p_velo + T) + left_offset; here R_rect_00 = I.
  const Eigen::Vector3d T = rig.T_cam_lidar.translation() - cam.left_offset;
  std::ofstream v = openText(date_dir + "/calib_velo_to_cam.txt");
  v << "calib_time: synthetic (listereo_sim)\n"
    << "R: " << numbers(rowMajor(rig.T_cam_lidar.linear())) << "\n"
    << "T: " << numbers({T.x(), T.y(), T.z()}) << "\n"
    << "delta_f: " << numbers({0, 0}) << "\n"
    << "delta_c: " << numbers({0, 0}) << "\n";
  if (!v.flush()) throw std::runtime_error("cannot write " + date_dir + "/calib_velo_to_cam.txt");
}

KittiFolderWriter::KittiFolderWriter(const std::string& date_dir, const std::string& drive,
                                     const StereoLidarRig& rig, double rate_hz)
    : rig_(rig), drive_dir_(date_dir + "/" + drive) {
  if (drive.empty() || drive.find('/') != std::string::npos)
    throw std::invalid_argument("KittiFolderWriter: drive name \"" + drive + "\" must be one non-empty folder name");
  if (!(rate_hz > 0)) throw std::invalid_argument("KittiFolderWriter: rate_hz must be positive");
  half_sweep_ns_ = static_cast<std::int64_t>(std::llround(0.5e9 / rate_hz));
  std::error_code ec;
  for (const char* sub : {"image_02/data", "image_03/data", "velodyne_points/data", "proj_depth/velodyne_raw/image_02",
                          "proj_depth/groundtruth/image_02"}) {
    fs::create_directories(drive_dir_ + "/" + sub, ec);
    if (ec) throw std::runtime_error("cannot create " + drive_dir_ + "/" + sub + ": " + ec.message());
  }
  writeKittiRawCalib(date_dir, rig_);
  stamps_left_ = openText(drive_dir_ + "/image_02/timestamps.txt");
  stamps_right_ = openText(drive_dir_ + "/image_03/timestamps.txt");
  stamps_velo_ = openText(drive_dir_ + "/velodyne_points/timestamps.txt");
  stamps_velo_start_ = openText(drive_dir_ + "/velodyne_points/timestamps_start.txt");
  stamps_velo_end_ = openText(drive_dir_ + "/velodyne_points/timestamps_end.txt");
}

KittiFolderWriter::~KittiFolderWriter() {
  try {
    close();
  } catch (...) {
    // Destructors must not throw; close() reports errors to callers that call it.
  }
}

void KittiFolderWriter::write(const StereoLidarFrame& f) {
  const cv::Size size = rig_.camera.size;
  requireImage(f.left, CV_8UC3, size, "left image");
  requireImage(f.right, CV_8UC3, size, "right image");
  if (!f.depth_sparse.empty()) requireImage(f.depth_sparse, CV_32FC1, size, "depth_sparse");
  if (!f.depth_gt.empty()) requireImage(f.depth_gt, CV_32FC1, size, "depth_gt");
  const std::string png = frameName(frames_, ".png");
  writePng(drive_dir_ + "/image_02/data/" + png, f.left);
  writePng(drive_dir_ + "/image_03/data/" + png, f.right);
  if (!f.scan.xyzi.empty()) {
    LidarScan scan;
    scan.xyzi = f.scan.xyzi;
    writeVelodyneBin(drive_dir_ + "/velodyne_points/data/" + frameName(frames_, ".bin"), scan);
  }
  if (!f.depth_sparse.empty()) writeDepthPng(drive_dir_ + "/proj_depth/velodyne_raw/image_02/" + png, f.depth_sparse);
  if (!f.depth_gt.empty()) writeDepthPng(drive_dir_ + "/proj_depth/groundtruth/image_02/" + png, f.depth_gt);
  stamps_left_ << formatKittiTimestamp(f.stamp_ns) << "\n";
  stamps_right_ << formatKittiTimestamp(f.stamp_ns) << "\n";
  stamps_velo_ << formatKittiTimestamp(f.stamp_ns) << "\n";
  stamps_velo_start_ << formatKittiTimestamp(f.stamp_ns - half_sweep_ns_) << "\n";
  stamps_velo_end_ << formatKittiTimestamp(f.stamp_ns + half_sweep_ns_) << "\n";
  ++frames_;
}

void KittiFolderWriter::close() {
  for (std::ofstream* s : {&stamps_left_, &stamps_right_, &stamps_velo_, &stamps_velo_start_, &stamps_velo_end_}) {
    if (!s->is_open()) continue;
    s->close();
    if (s->fail()) throw std::runtime_error("cannot write the timestamps of " + drive_dir_);
  }
}

}  // namespace listereo::sim
