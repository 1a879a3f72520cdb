#include "listereo/core/kitti_folder.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "listereo/core/kitti_io.h"

namespace listereo {
namespace {

namespace fs = std::filesystem;

constexpr std::int64_t kNsPerSecond = 1000000000;

/// Days from 1970-01-01 to y-m-d in the proleptic Gregorian calendar (the civil-from-days
/// arithmetic with eras of 400 years), so that no time zone or locale is involved.
std::int64_t daysFromCivil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civilFromDays(std::int64_t z, int& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<int>(static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2));
}

std::string frameName(int index, const std::string& ext) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%010d", index);
  return buf + ext;
}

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
  return diff.empty() ? "" : frameName(diff.front(), "");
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

cv::Mat readColor(const std::string& path, const cv::Size& expected, const std::string& size_source) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read image " + path);
  if (!expected.empty() && img.size() != expected)
    throw std::runtime_error(path + " is " + std::to_string(img.cols) + "x" + std::to_string(img.rows) + " but " +
                             size_source + " says " + std::to_string(expected.width) + "x" +
                             std::to_string(expected.height));
  return img;
}

cv::Mat readDepth(const std::string& path, const cv::Size& expected) {
  cv::Mat d = readDepthPng(path);
  if (d.size() != expected)
    throw std::runtime_error(path + " is " + std::to_string(d.cols) + "x" + std::to_string(d.rows) +
                             " but the images are " + std::to_string(expected.width) + "x" +
                             std::to_string(expected.height));
  return d;
}

void writeImage(const fs::path& path, const cv::Mat& img) {
  if (!cv::imwrite(path.string(), img)) throw std::runtime_error("cannot write " + path.string());
}

std::string numbers(const double* v, int n) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(12);
  for (int i = 0; i < n; ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

std::string rowMajor(const Eigen::MatrixXd& m) {
  std::vector<double> v;
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
  return numbers(v.data(), static_cast<int>(v.size()));
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace

std::int64_t parseKittiTimestamp(const std::string& text) {
  static const std::regex format(R"(\s*(\d{4})-(\d{2})-(\d{2}) (\d{2}):(\d{2}):(\d{2})(?:\.(\d{1,9}))?\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, format))
    throw std::invalid_argument("\"" + text + "\" is not a KITTI timestamp (YYYY-MM-DD HH:MM:SS.fffffffff)");
  const int year = std::stoi(m[1]);
  const unsigned month = std::stoul(m[2]), day = std::stoul(m[3]);
  const int hour = std::stoi(m[4]), minute = std::stoi(m[5]), second = std::stoi(m[6]);
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60)
    throw std::invalid_argument("\"" + text + "\" has a field out of range");
  std::string frac = m[7].matched ? m[7].str() : "";
  frac.resize(9, '0');
  const std::int64_t seconds =
      daysFromCivil(year, month, day) * 86400 + static_cast<std::int64_t>(hour) * 3600 + minute * 60 + second;
  return seconds * kNsPerSecond + std::stoll(frac);
}

std::string formatKittiTimestamp(std::int64_t stamp_ns) {
  std::int64_t seconds = stamp_ns / kNsPerSecond, ns = stamp_ns % kNsPerSecond;
  if (ns < 0) {
    ns += kNsPerSecond;
    --seconds;
  }
  std::int64_t days = seconds / 86400, sod = seconds % 86400;
  if (sod < 0) {
    sod += 86400;
    --days;
  }
  int y;
  unsigned mo, d;
  civilFromDays(days, y, mo, d);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%04d-%02u-%02u %02d:%02d:%02d.%09lld", y, mo, d, static_cast<int>(sod / 3600),
                static_cast<int>(sod / 60 % 60), static_cast<int>(sod % 60), static_cast<long long>(ns));
  return buf;
}

std::vector<std::int64_t> readKittiTimestamps(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open timestamps file " + path);
  std::vector<std::int64_t> stamps;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      stamps.push_back(parseKittiTimestamp(line));
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + e.what());
    }
  }
  return stamps;
}

void writeKittiTimestamps(const std::string& path, const std::vector<std::int64_t>& stamps_ns) {
  std::string text;
  for (const std::int64_t s : stamps_ns) text += formatKittiTimestamp(s) + "\n";
  writeText(path, text);
}

std::string KittiRawDrive::framePath(const std::string& sub_dir, int index, const std::string& ext) const {
  return (fs::path(dir) / sub_dir / frameName(index, ext)).string();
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
  d.rig = loadKittiRawCalib((calib_dir / "calib_cam_to_cam.txt").string(), (calib_dir / "calib_velo_to_cam.txt").string());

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
                             frameName(d.frames.back(), ".png"));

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
    throw std::runtime_error("KITTI raw drive " + d.name + " has no frame " + frameName(index, ""));
  StereoLidarFrame f;
  f.stamp_ns = d.stamps.at(static_cast<std::size_t>(index));
  const cv::Size size = d.rig.camera.size;
  f.left = readColor(d.framePath("image_02/data", index, ".png"), size, "S_rect_02");
  f.right = readColor(d.framePath("image_03/data", index, ".png"), size, "S_rect_03");
  if (d.has_scans) f.scan = readVelodyneBin(d.framePath("velodyne_points/data", index, ".bin"));
  const auto annotation = [&](const std::string& folder) {
    const fs::path p = fs::path(folder) / frameName(index, ".png");
    return (!folder.empty() && fs::is_regular_file(p)) ? readDepth(p.string(), size) : cv::Mat();
  };
  f.depth_sparse = annotation(d.velodyne_raw_dir);
  f.depth_gt = annotation(d.groundtruth_dir);
  return f;
}

void writeKittiRawDrive(const std::string& date_dir, const std::string& drive_name, const StereoLidarSequence& seq) {
  const StereoCamera& cam = seq.rig.camera;
  const bool scans = !seq.frames.empty() && seq.frames.front().scan.size() > 0;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    if (seq.frames[k].left.empty() || seq.frames[k].right.empty())
      throw std::invalid_argument("writeKittiRawDrive: frame " + std::to_string(k) + " has no images");
    if ((seq.frames[k].scan.size() > 0) != scans)
      throw std::invalid_argument("writeKittiRawDrive: frame " + std::to_string(k) +
                                  (scans ? " has no scan" : " has a scan") + " unlike frame 0");
  }
  const fs::path date(date_dir), drive = date / drive_name;
  for (const char* sub : {"image_02/data", "image_03/data"}) fs::create_directories(drive / sub);

  // Camera 0 (the calibration's reference) is put at the left colour camera, rectified: R_rect_00 = I.
  Eigen::Matrix3d K_right = cam.K();
  K_right(0, 2) = cam.cx - cam.doffs;
  ProjectionMatrix P2, P3;
  P2 << cam.K(), cam.K() * cam.left_offset;
  P3 << K_right, K_right * (cam.left_offset - Eigen::Vector3d(cam.baseline, 0, 0));
  const double size[2] = {static_cast<double>(cam.size.width), static_cast<double>(cam.size.height)};
  writeText(date / "calib_cam_to_cam.txt",
            "calib_time: written by listereo\n"
            "R_rect_00: " + rowMajor(Eigen::Matrix3d::Identity()) + "\n" +
            "S_rect_02: " + numbers(size, 2) + "\nR_rect_02: " + rowMajor(Eigen::Matrix3d::Identity()) +
            "\nP_rect_02: " + rowMajor(P2) + "\n" +
            "S_rect_03: " + numbers(size, 2) + "\nR_rect_03: " + rowMajor(Eigen::Matrix3d::Identity()) +
            "\nP_rect_03: " + rowMajor(P3) + "\n");
  Eigen::Isometry3d T_cam0_velo = seq.rig.T_cam_lidar;
  T_cam0_velo.pretranslate(-cam.left_offset);
  writeText(date / "calib_velo_to_cam.txt", "calib_time: written by listereo\nR: " +
                                                rowMajor(T_cam0_velo.linear()) + "\nT: " +
                                                rowMajor(T_cam0_velo.translation().transpose()) + "\n");

  std::vector<std::int64_t> stamps;
  for (std::size_t k = 0; k < seq.frames.size(); ++k) {
    const StereoLidarFrame& f = seq.frames[k];
    const int i = static_cast<int>(k);
    stamps.push_back(f.stamp_ns);
    writeImage(drive / "image_02/data" / frameName(i, ".png"), f.left);
    writeImage(drive / "image_03/data" / frameName(i, ".png"), f.right);
    if (scans) {
      fs::create_directories(drive / "velodyne_points/data");
      LidarScan bin;
      bin.xyzi = f.scan.xyzi;
      writeVelodyneBin((drive / "velodyne_points/data" / frameName(i, ".bin")).string(), bin);
    }
    for (auto [kind, depth] : {std::pair{"velodyne_raw", &f.depth_sparse}, std::pair{"groundtruth", &f.depth_gt}}) {
      if (depth->empty()) continue;
      const fs::path folder = drive / "proj_depth" / kind / "image_02";
      fs::create_directories(folder);
      writeDepthPng((folder / frameName(i, ".png")).string(), *depth);
    }
  }
  writeKittiTimestamps((drive / "image_02/timestamps.txt").string(), stamps);
  writeKittiTimestamps((drive / "image_03/timestamps.txt").string(), stamps);
  if (scans) writeKittiTimestamps((drive / "velodyne_points/timestamps.txt").string(), stamps);
}

std::vector<KittiObjectFiles> listKittiObjectFrames(const std::string& dir_name, const std::vector<std::string>& ids) {
  const fs::path dir(dir_name);
  requireDir(dir, "KITTI object frames");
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
  o.frame.left = readColor(files.left, {}, "");
  o.rig = loadKittiObjectCalib(files.calib, o.frame.left.size());
  o.frame.right = readColor(files.right, o.frame.left.size(), "the left image " + files.left);
  o.frame.scan = readVelodyneBin(files.velodyne);
  return o;
}

}  // namespace listereo
