#include "listereo/core/kitti/calib.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "listereo/util/atomic_file.h"

namespace listereo {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

Eigen::Isometry3d isometryFromRt(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const std::string& what) {
  // Calibration files print R with ~7 digits: accept that, reject anything that is not a rotation.
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || R.determinant() < 0)
    throw std::runtime_error(what + ": rotation is not orthonormal with determinant +1");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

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

// At most 40 bytes of `text` for an error message, quoted, other than printable ASCII as \xNN: a binary
// file given as a calibration must not write raw bytes (terminal escapes) to the terminal.
std::string excerpt(const std::string& text) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f && c != '"' && c != '\\') {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  out += text.size() > kMax ? "\"... (" + std::to_string(text.size()) + " bytes)" : "\"";
  return out;
}

}  // namespace

CalibFile CalibFile::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open calibration file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path);
}

CalibFile CalibFile::parse(const std::string& text, const std::string& name) {
  CalibFile f;
  f.name_ = name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos || trim(line.substr(0, colon)).empty())
      throw std::runtime_error(name + ":" + std::to_string(line_no) + ": expected \"key: values\", got " +
                               excerpt(trim(line)) + " (not a KITTI calibration file?)");
    f.entries_[trim(line.substr(0, colon))] = trim(line.substr(colon + 1));
  }
  return f;
}

std::vector<double> CalibFile::numbers(const std::string& key, std::size_t count) const {
  const auto it = entries_.find(key);
  if (it == entries_.end()) throw std::runtime_error(name_ + ": missing key " + key);
  std::istringstream in(it->second);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(tok, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != tok.size() || !std::isfinite(x))
      throw std::runtime_error(name_ + ": key " + key + " has a non-numeric value " + excerpt(tok));
    v.push_back(x);
  }
  if (v.size() != count)
    throw std::runtime_error(name_ + ": key " + key + " has " + std::to_string(v.size()) + " values, expected " +
                             std::to_string(count) + " (truncated file?)");
  return v;
}

Eigen::Matrix<double, 3, 4> CalibFile::matrix3x4(const std::string& key) const {
  const auto v = numbers(key, 12);
  return Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(v.data());
}

Eigen::Matrix3d CalibFile::matrix3x3(const std::string& key) const {
  const auto v = numbers(key, 9);
  return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data());
}

Eigen::Vector3d kittiLeftOffset(const StereoCamera& camera, const ProjectionMatrix& P_left) {
  return camera.K().inverse() * P_left.col(3);  // as StereoCamera::fromProjections computes the baseline
}

Eigen::Isometry3d kittiCamFromVelo(const Eigen::Vector3d& left_offset, const Eigen::Matrix3d& R_rect,
                                   const Eigen::Isometry3d& T_cam0_velo) {
  // P2 * R_rect * Tr = K [I | left_offset] * R_rect * Tr: rotate into the rectified frame,
  // then shift to camera 2's optical centre.
  Eigen::Isometry3d rect = isometryFromRt(R_rect, Eigen::Vector3d::Zero(), "R_rect");
  Eigen::Isometry3d T = rect * T_cam0_velo;
  T.pretranslate(left_offset);
  return T;
}

StereoLidarRig loadKittiRawCalib(const std::string& cam_to_cam_path, const std::string& velo_to_cam_path,
                                 Eigen::Vector3d* left_offset) {
  const CalibFile cam = CalibFile::load(cam_to_cam_path);
  const CalibFile velo = CalibFile::load(velo_to_cam_path);
  const auto s2 = cam.numbers("S_rect_02", 2), s3 = cam.numbers("S_rect_03", 2);
  const cv::Size size2(static_cast<int>(std::lround(s2[0])), static_cast<int>(std::lround(s2[1])));
  const cv::Size size3(static_cast<int>(std::lround(s3[0])), static_cast<int>(std::lround(s3[1])));
  StereoLidarRig c;
  const ProjectionMatrix P2 = cam.matrix3x4("P_rect_02");
  c.camera = StereoCamera::fromProjections(P2, cam.matrix3x4("P_rect_03"), size2, size3);
  const Eigen::Vector3d offset = kittiLeftOffset(c.camera, P2);
  if (left_offset) *left_offset = offset;
  const auto t = velo.numbers("T", 3);
  const Eigen::Isometry3d T_cam0_velo =
      isometryFromRt(velo.matrix3x3("R"), Eigen::Vector3d(t[0], t[1], t[2]), velo_to_cam_path + ": R");
  c.T_cam_lidar = kittiCamFromVelo(offset, cam.matrix3x3("R_rect_00"), T_cam0_velo);
  return c;
}

StereoLidarRig loadKittiObjectCalib(const std::string& calib_path, const cv::Size& image_size) {
  const CalibFile f = CalibFile::load(calib_path);
  StereoLidarRig c;
  const ProjectionMatrix P2 = f.matrix3x4("P2");
  c.camera = StereoCamera::fromProjections(P2, f.matrix3x4("P3"), image_size, image_size);
  const Eigen::Matrix<double, 3, 4> tr = f.matrix3x4("Tr_velo_to_cam");
  const Eigen::Isometry3d T_cam0_velo =
      isometryFromRt(tr.leftCols<3>(), tr.col(3), calib_path + ": Tr_velo_to_cam");
  c.T_cam_lidar = kittiCamFromVelo(kittiLeftOffset(c.camera, P2), f.matrix3x3("R0_rect"), T_cam0_velo);
  return c;
}

void writeKittiRawCalib(const std::string& date_dir, const StereoLidarRig& rig, const Eigen::Vector3d& left_offset) {
  const StereoCamera& cam = rig.camera;
  const Eigen::Matrix3d K = cam.K();
  Eigen::Matrix3d K_right = K;
  K_right(0, 2) = cam.cx - cam.doffs;
  // Optical centres relative to camera 0 as KITTI's T_0x (p_camx = p_cam0 + T_0x): the grey pair
  // 00/01 and the colour pair 02/03 share the baseline; camera 2 keeps the calibration's offset.
  const Eigen::Vector3d t_base(-cam.baseline, 0, 0);
  const Eigen::Vector3d offsets[4] = {Eigen::Vector3d::Zero(), t_base, left_offset, left_offset + t_base};
  const std::vector<double> size = {static_cast<double>(cam.size.width), static_cast<double>(cam.size.height)};
  const std::vector<double> identity = rowMajor(Eigen::Matrix3d::Identity());

  std::ostringstream c;
  c << "calib_time: written by listereo\ncorner_dist: " << numbers({0.0995}) << "\n";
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
  util::writeFileAtomically(date_dir + "/calib_cam_to_cam.txt", c.str());

  // KITTI's chain is p_cam2 = R_rect_00 * (R p_velo + T) + left_offset; here R_rect_00 = I.
  const Eigen::Vector3d T = rig.T_cam_lidar.translation() - left_offset;
  std::ostringstream v;
  v << "calib_time: written by listereo\n"
    << "R: " << numbers(rowMajor(rig.T_cam_lidar.linear())) << "\n"
    << "T: " << numbers({T.x(), T.y(), T.z()}) << "\n"
    << "delta_f: " << numbers({0, 0}) << "\n"
    << "delta_c: " << numbers({0, 0}) << "\n";
  util::writeFileAtomically(date_dir + "/calib_velo_to_cam.txt", v.str());
}

}  // namespace listereo
