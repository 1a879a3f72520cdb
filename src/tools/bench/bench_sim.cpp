// One synthetic frame: a 1242x375 stereo pair, a LiDAR revolution, dense and semi-dense ground
// truth and the projected scan, on all cores. Frames cycle through a 100-frame drive (seed 1).
#include <ctime>
#include <thread>

#include "bench_registry.h"
#include "listereo/sim/generator.h"

namespace listereo::bench {
namespace {

Result simFrame(const Context& ctx, const std::string& name, const std::string& lidar) {
  sim::SimConfig config;
  config.seed = 1;
  config.frames = 100;
  config.lidar = sim::LidarModel::preset(lidar);
  const sim::Generator generator(config);
  int index = 0;
  std::size_t points = 0;
  Result r;
  r.name = name;
  generator.frame(0);  // warm-up outside the CPU-time window
  const std::clock_t cpu0 = std::clock();
  r.times_ms = timeRuns(
      ctx.runs,
      [&] {
        const sim::SimFrame f = generator.frame(index);
        points = f.frame.scan.size();
        index = (index + 7) % config.frames;  // walk the street, not one spot
      },
      0);
  // CPU time of all threads per frame: what the frame costs, whatever else shares the machine.
  const double cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC / ctx.runs;
  r.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  r.add("frames_per_s", 1000.0 / percentile(r.times_ms, 0.5));
  r.add("cpu_ms_per_frame", cpu_ms);
  r.add("points", static_cast<double>(points));
  r.add("primitives", static_cast<double>(generator.scene().primitives.size()));
  return r;
}

const Registrar kHdl64{"sim_frame_kitti_1242x375_hdl64",
                       "render one synthetic frame: 1242x375 stereo pair, HDL-64E scan, ground truth (all cores)",
                       [](const Context& ctx) { return simFrame(ctx, "sim_frame_kitti_1242x375_hdl64", "hdl64"); }};
const Registrar kVlp16{"sim_frame_kitti_1242x375_vlp16",
                       "render one synthetic frame: 1242x375 stereo pair, VLP-16 scan, ground truth (all cores)",
                       [](const Context& ctx) { return simFrame(ctx, "sim_frame_kitti_1242x375_vlp16", "vlp16"); }};

}  // namespace
}  // namespace listereo::bench
