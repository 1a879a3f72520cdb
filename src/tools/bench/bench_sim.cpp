// Synthetic frames (listereo::sim): a whole frame on all cores — 1242x375 stereo pair, a LiDAR
// revolution, dense and semi-dense ground truth, the projected scan — and its two largest parts
// on one core. Frames cycle through a 100-frame drive (seed 1).
#include <ctime>
#include <thread>

#include "bench_registry.h"
#include "listereo/sim/camera_renderer.h"
#include "listereo/sim/generator.h"
#include "listereo/sim/lidar_model.h"

namespace listereo::bench {
namespace {

constexpr int kFrames = 100;
constexpr int kStride = 7;  // walk the street, not one spot

sim::SimConfig config(const std::string& lidar, int threads) {
  sim::SimConfig c;
  c.seed = 1;
  c.frames = kFrames;
  c.lidar = sim::LidarModel::preset(lidar);
  c.threads = threads;
  return c;
}

Result simFrame(const Context& ctx, const std::string& name, const std::string& lidar) {
  const sim::SimConfig c = config(lidar, 0);
  const sim::Generator generator(c);
  int index = 0;
  std::size_t points = 0;
  Result r;
  r.name = name;
  generator.frame(0);  // warm-up outside the CPU-time window
  const std::clock_t cpu0 = std::clock();
  r.times_ms = timeRuns(
      ctx.runs,
      [&] {
        points = generator.frame(index).frame.scan.size();
        index = (index + kStride) % kFrames;
      },
      0);
  // CPU time of all threads per frame: what a frame costs, whatever else shares the machine.
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC / ctx.runs;
  r.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  r.add("frames_per_s", 1000.0 / percentile(r.times_ms, 0.5));
  r.add("cpu_ms_per_frame", cpu_ms);
  r.add("points", static_cast<double>(points));
  r.add("primitives", static_cast<double>(generator.scene().primitives.size()));
  return r;
}

/// One part of a frame on one thread, on the snapshots of the frames the drive passes through.
template <class Part>
Result simPart(const Context& ctx, const std::string& name, const Part& part) {
  const sim::SimConfig c = config("hdl64", 1);
  const sim::Generator generator(c);
  int index = 0;
  Result r;
  r.name = name;
  r.times_ms = timeRuns(ctx.runs, [&] {
    const double t = index / c.rate_hz;
    const sim::SceneSnapshot snapshot(generator.scene(), t);
    part(generator, snapshot, generator.trajectory().cameraPose(t));
    index = (index + kStride) % kFrames;
  });
  r.threads = 1;
  return r;
}

Result leftView(const Context& ctx) {
  return simPart(ctx, "sim_view_kitti_1242x375",
                 [](const sim::Generator& g, const sim::SceneSnapshot& s, const Eigen::Isometry3d& T) {
                   const StereoCamera& cam = g.rig().camera;
                   sim::RenderOptions options;
                   options.threads = 1;
                   cv::Mat image, depth;
                   sim::renderView(s, {cam.fx, cam.fy, cam.cx, cam.cy, cam.size, T}, options, image, &depth);
                 });
}

Result hdl64Scan(const Context& ctx) {
  return simPart(ctx, "sim_scan_hdl64",
                 [](const sim::Generator& g, const sim::SceneSnapshot& s, const Eigen::Isometry3d& T) {
                   sim::scanLidar(s, g.config().lidar, T * g.rig().T_cam_lidar, 1, 1);
                 });
}

const Registrar kHdl64{"sim_frame_kitti_1242x375_hdl64",
                       "one synthetic frame: 1242x375 stereo pair, HDL-64E scan, ground truth (all cores)",
                       [](const Context& ctx) { return simFrame(ctx, "sim_frame_kitti_1242x375_hdl64", "hdl64"); }};
const Registrar kVlp16{"sim_frame_kitti_1242x375_vlp16",
                       "one synthetic frame: 1242x375 stereo pair, VLP-16 scan, ground truth (all cores)",
                       [](const Context& ctx) { return simFrame(ctx, "sim_frame_kitti_1242x375_vlp16", "vlp16"); }};
const Registrar kView{"sim_view_kitti_1242x375", "ray-cast one shaded 1242x375 view with its depth (one core)",
                      leftView};
const Registrar kScan{"sim_scan_hdl64", "ray-cast one HDL-64E revolution, 256,000 firings (one core)", hdl64Scan};

}  // namespace
}  // namespace listereo::bench
