#include "listereo/sim/sim_command_line.h"

#include <cstdio>
#include <optional>
#include <stdexcept>

#include "listereo/core/kitti/timestamps.h"
#include "listereo/util/command_line.h"

namespace listereo::sim {
namespace {

[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& why) {
  throw std::invalid_argument(option + " " + value + ": " + why);
}

long long integer(const std::string& option, const std::string& value, long long lo, long long hi) {
  try {
    return util::parseInteger(value, lo, hi);
  } catch (const std::invalid_argument& e) {
    bad(option, value, e.what());
  }
}

// The camera is built from these after parsing (its intrinsics scale with --size).
struct Camera {
  std::string lidar = "hdl64";
  cv::Size size{1242, 375};
  std::optional<double> fx, baseline, height;
};

util::CommandLine commandLine(SimCommandLine& cl, Camera& cam) {
  util::CommandLine line("listereo_sim", "--out PATH.bag [--kitti-dir DIR] [options]",
                         "Synthetic KITTI-like street drives: rectified stereo pair, Velodyne scan, ground-truth depth.");
  line.option("--out", cl.bag_path, "PATH.bag", "rosbag in the kitti2bag layout (/kitti/camera_color_left/image_raw, ...)");
  line.option("--kitti-dir", cl.kitti_dir, "DIR",
              "also (or only) a KITTI raw drive: DIR/calib_*.txt and\n"
              "DIR/<date>_drive_<seed>_sync/{image_02,image_03,velodyne_points,proj_depth}");
  line.option("--frames", "N", "frames at 10 Hz", std::to_string(cl.config.frames),
              [&](const std::string& v) { cl.config.frames = static_cast<int>(integer("--frames", v, 1, 1000000)); });
  line.option("--seed", "S", "street, traffic and trajectory; same seed, same bytes", std::to_string(cl.config.seed),
              [&](const std::string& v) { cl.config.seed = static_cast<std::uint64_t>(integer("--seed", v, 0, 1LL << 62)); });
  line.option("--lidar", cam.lidar, "NAME",
              "hdl64 (64 beams +2..-24.9 deg, 4000 steps, 120 m),\n"
              "hdl32 (32 beams +10.67..-30.67 deg, 100 m) or vlp16 (16 beams +-15 deg, 100 m)");
  line.option("--size", "WxH", "image size; KITTI intrinsics scaled with the width", "1242x375",
              [&](const std::string& v) { cam.size = parseImageSize(v); });
  line.option("--fx", "PX", "focal length [px]", "721.5377 at 1242 px", [&](const std::string& v) { cam.fx = util::parseNumber(v); });
  line.option("--baseline", "M", "stereo baseline [m]", "0.54", [&](const std::string& v) { cam.baseline = util::parseNumber(v); });
  line.option("--camera-height", "M", "left camera above the road [m]", "1.65",
              [&](const std::string& v) { cam.height = util::parseNumber(v); });
  line.option("--noise", cl.config.camera.noise_sigma, "SIGMA", "image noise [8-bit levels]");
  line.option("--gt", "semi|dense",
              "ground truth on depth_gt: semi = limited to the LiDAR's field of view\n"
              "like KITTI's, dense = every pixel but the sky",
              "semi", [&](const std::string& v) {
                if (v == "semi") cl.config.ground_truth = GroundTruth::SemiDense;
                else if (v == "dense") cl.config.ground_truth = GroundTruth::Dense;
                else throw std::invalid_argument("choose semi or dense");
              });
  line.option("--compression", "none|lz4|bz2", "bag chunk compression", cl.compression, [&](const std::string& v) {
    if (v != "none" && v != "lz4" && v != "bz2") throw std::invalid_argument("choose none, lz4 or bz2");
    cl.compression = v;
  });
  line.option("--threads", "N", "render threads, 0 = all cores", std::to_string(cl.config.threads),
              [&](const std::string& v) { cl.config.threads = static_cast<int>(integer("--threads", v, 0, 1024)); });
  return line;
}

}  // namespace

cv::Size parseImageSize(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos) bad("--size", text, "expected WIDTHxHEIGHT, e.g. 1242x375");
  const auto w = integer("--size", text.substr(0, x), 16, 16384);
  const auto h = integer("--size", text.substr(x + 1), 16, 16384);
  return {static_cast<int>(w), static_cast<int>(h)};
}

SimCommandLine parseSimCommandLine(const std::vector<std::string>& args) {
  SimCommandLine cl;
  Camera cam;
  if (!commandLine(cl, cam).parse(args)) {
    cl.help = true;
    return cl;
  }
  if (cl.bag_path.empty() && cl.kitti_dir.empty())
    throw std::invalid_argument("nothing to write: give --out PATH.bag and/or --kitti-dir DIR");
  const double noise = cl.config.camera.noise_sigma;
  cl.config.camera = CameraOptions::kitti(cam.size);
  cl.config.camera.noise_sigma = noise;
  if (cam.fx) cl.config.camera.fx = *cam.fx;
  if (cam.baseline) cl.config.camera.baseline = *cam.baseline;
  if (cam.height) cl.config.camera.height = *cam.height;
  cl.config.lidar = LidarModel::preset(cam.lidar);
  cl.config.validate();  // names the field, e.g. "camera: baseline must be positive"
  return cl;
}

std::string simUsage() {
  SimCommandLine cl;
  Camera cam;
  return commandLine(cl, cam).help();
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
