#include "listereo/sim/sim_command_line.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "listereo/core/kitti/timestamps.h"

namespace listereo::sim {
namespace {

[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& why) {
  throw std::invalid_argument(option + " " + value + ": " + why);
}

long long parseInteger(const std::string& option, const std::string& value, long long lo, long long hi) {
  std::size_t used = 0;
  long long v = 0;
  try {
    v = std::stoll(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size()) bad(option, value, "expected an integer");
  if (v < lo || v > hi) bad(option, value, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

double parseNumber(const std::string& option, const std::string& value) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size() || !std::isfinite(v)) bad(option, value, "expected a number");
  return v;
}

}  // namespace

cv::Size parseImageSize(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos) bad("--size", text, "expected WIDTHxHEIGHT, e.g. 1242x375");
  const auto w = parseInteger("--size", text.substr(0, x), 16, 16384);
  const auto h = parseInteger("--size", text.substr(x + 1), 16, 16384);
  return {static_cast<int>(w), static_cast<int>(h)};
}

SimCommandLine parseSimCommandLine(const std::vector<std::string>& args) {
  SimCommandLine cl;
  std::string lidar = "hdl64";
  cv::Size size(1242, 375);
  double fx = 0, baseline = 0, height = 0;
  bool have_fx = false, have_baseline = false, have_height = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("__", 0) == 0) continue;  // roslaunch's __name:= and __log:=
    if (a == "-h" || a == "--help") {
      cl.help = true;
      return cl;
    }
    if (a.rfind("--", 0) != 0) throw std::invalid_argument("unexpected argument \"" + a + "\" (options start with --)");
    if (i + 1 >= args.size()) throw std::invalid_argument(a + ": missing value");
    const std::string& v = args[++i];
    if (a == "--out") cl.bag_path = v;
    else if (a == "--kitti-dir") cl.kitti_dir = v;
    else if (a == "--frames") cl.config.frames = static_cast<int>(parseInteger(a, v, 1, 1000000));
    else if (a == "--seed") cl.config.seed = static_cast<std::uint64_t>(parseInteger(a, v, 0, 1LL << 62));
    else if (a == "--lidar") lidar = v;
    else if (a == "--size") size = parseImageSize(v);
    else if (a == "--threads") cl.config.threads = static_cast<int>(parseInteger(a, v, 0, 1024));
    else if (a == "--fx") fx = parseNumber(a, v), have_fx = true;
    else if (a == "--baseline") baseline = parseNumber(a, v), have_baseline = true;
    else if (a == "--camera-height") height = parseNumber(a, v), have_height = true;
    else if (a == "--noise") cl.config.camera.noise_sigma = parseNumber(a, v);
    else if (a == "--gt") {
      if (v == "semi") cl.config.ground_truth = GroundTruth::SemiDense;
      else if (v == "dense") cl.config.ground_truth = GroundTruth::Dense;
      else bad(a, v, "choose semi or dense");
    } else if (a == "--compression") {
      if (v != "none" && v != "lz4" && v != "bz2") bad(a, v, "choose none, lz4 or bz2");
      cl.compression = v;
    } else {
      throw std::invalid_argument("unknown option " + a + " (see --help)");
    }
  }
  if (cl.bag_path.empty() && cl.kitti_dir.empty())
    throw std::invalid_argument("nothing to write: give --out PATH.bag and/or --kitti-dir DIR");
  const double noise = cl.config.camera.noise_sigma;
  cl.config.camera = CameraOptions::kitti(size);
  cl.config.camera.noise_sigma = noise;
  if (have_fx) cl.config.camera.fx = fx;
  if (have_baseline) cl.config.camera.baseline = baseline;
  if (have_height) cl.config.camera.height = height;
  cl.config.lidar = LidarModel::preset(lidar);
  cl.config.validate();  // names the field, e.g. "camera: baseline must be positive"
  return cl;
}

std::string simUsage() {
  return "usage: listereo_sim --out PATH.bag [--kitti-dir DIR] [options]\n"
         "Synthetic KITTI-like street drives: rectified stereo pair, Velodyne scan, ground-truth depth.\n"
         "  --out PATH.bag      rosbag in the kitti2bag layout (/kitti/camera_color_left/image_raw, ...)\n"
         "  --kitti-dir DIR     also (or only) a KITTI raw drive: DIR/calib_*.txt and\n"
         "                      DIR/<date>_drive_<seed>_sync/{image_02,image_03,velodyne_points,proj_depth}\n"
         "  --frames N          frames at 10 Hz (default 100)\n"
         "  --seed S            street, traffic and trajectory; same seed, same bytes (default 0)\n"
         "  --lidar NAME        hdl64 (64 beams +2..-24.9 deg, 4000 steps, 120 m; default),\n"
         "                      hdl32 (32 beams +10.67..-30.67 deg, 100 m) or vlp16 (16 beams +-15 deg, 100 m)\n"
         "  --size WxH          image size (default 1242x375); KITTI intrinsics scaled with the width\n"
         "  --fx PX             focal length [px] (default 721.5377 at 1242 px)\n"
         "  --baseline M        stereo baseline [m] (default 0.54)\n"
         "  --camera-height M   left camera above the road [m] (default 1.65)\n"
         "  --noise SIGMA       image noise [8-bit levels] (default 1)\n"
         "  --gt semi|dense     ground truth on depth_gt: semi = limited to the LiDAR's field of view\n"
         "                      like KITTI's (default), dense = every pixel but the sky\n"
         "  --compression none|lz4|bz2  bag chunk compression (default none)\n"
         "  --threads N         render threads, 0 = all cores (default 0)\n";
}

std::string kittiDriveName(const SimConfig& config) {
  const std::string stamp = formatKittiTimestamp(config.start_stamp_ns);  // "YYYY-MM-DD hh:..."
  std::string date = stamp.substr(0, 10);
  for (char& c : date)
    if (c == '-') c = '_';
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%s_drive_%04llu_sync", date.c_str(),
                static_cast<unsigned long long>(config.seed % 10000));
  return buf;
}

}  // namespace listereo::sim
