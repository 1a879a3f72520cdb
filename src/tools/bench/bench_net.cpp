// The LiStereo network: forward latency, GFLOPs (counted from the layers' shapes), parameters,
// peak RSS and time per module, for the paper, lite and fast configs; the Engine on the real KITTI
// frame (lite and fast, untrained: the time does not depend on the weights); one training step. (What predicting at 1/s costs: bench_upsampling.cpp.)
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <tuple>

#include <opencv2/imgcodecs.hpp>
#include <torch/torch.h>

#include "bench_registry.h"
#include "listereo/core/depth_conversions.h"
#include "listereo/core/ip_basic.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/core/projection.h"
#include "listereo/net/disparity_regression.h"
#include "listereo/net/engine.h"
#include "listereo/net/fill_fusion.h"
#include "listereo/net/lidar_fill.h"
#include "listereo/net/losses.h"
#include "listereo/net/memory_tuning.h"
#include "listereo/net/profiler.h"
#include "listereo/util/package_paths.h"

namespace listereo::bench {
namespace {

using namespace listereo::net;

// The paper model takes seconds per frame on a CPU: a few runs give a stable median.
constexpr int kPaperMaxRuns = 3;

ModelConfig benchConfig(const std::string& name) {
  return loadModelConfig(listereo::util::packageDir() + "/config/model_" + name + ".yaml");
}

// Peak resident set size [MiB] since the last reset (Linux: VmHWM; writing 5 to clear_refs resets it).
void resetPeakRss() { std::ofstream("/proc/self/clear_refs") << "5"; }
double peakRssMb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

struct Inputs {
  torch::Tensor left, right, sparse;
};

// Random images and a 5 %-dense sparse depth (about a Velodyne HDL-64E's density in KITTI).
Inputs randomInputs(int64_t batch, int64_t h, int64_t w, double d_max) {
  torch::manual_seed(0);
  Inputs in;
  in.left = torch::rand({batch, 3, h, w}) * 2 - 1;
  in.right = torch::rand({batch, 3, h, w}) * 2 - 1;
  const torch::Tensor depth = (torch::rand({batch, 1, h, w}) < 0.05).to(torch::kFloat32) * (torch::rand({batch, 1, h, w}) * 75 + 5);
  in.sparse = invertSparseDepth(depth, d_max);
  return in;
}

// Median wall time of each stage over the timed runs.
class StageTimes {
 public:
  void record(const ForwardProfiler& p) {
    for (const auto& s : p.stages()) ms_[s.name].push_back(s.ms);
    macs_ = p.totalMacs();
    if (order_.empty())
      for (const auto& s : p.stages()) order_.push_back(s.name), stage_macs_[s.name] = s.macs;
  }
  void addTo(Result& r) const {
    r.add("gflops", 2 * macs_ / 1e9);
    for (const auto& name : order_) {
      r.add("ms_" + name, percentile(ms_.at(name), 0.5));
      r.add("gflops_" + name, 2 * stage_macs_.at(name) / 1e9);
    }
  }
  double gflops() const { return 2 * macs_ / 1e9; }

 private:
  std::map<std::string, std::vector<double>> ms_;
  std::map<std::string, double> stage_macs_;
  std::vector<std::string> order_;
  double macs_ = 0;
};

// channels_last: the network as the Engine runs it (inferenceCopy: BatchNorm folded, NHWC) on NHWC inputs.
Result forward(const Context& ctx, const std::string& config, int h, int w, int threads, bool channels_last = false) {
  torch::set_num_threads(threads);
  keepFreedMemoryForReuse();  // as the Engine does
  resetPeakRss();
  const ModelConfig c = benchConfig(config);
  torch::manual_seed(0);
  LiStereoNet net(c);
  net->eval();
  Inputs in = randomInputs(1, h, w, c.d_max);
  if (channels_last) {
    net = inferenceCopy(net, InferenceLayout{true, Precision::float32});
    for (torch::Tensor* t : {&in.left, &in.right, &in.sparse}) *t = t->contiguous(torch::MemoryFormat::ChannelsLast);
  }
  const bool paper = config == "paper";
  const int runs = paper ? std::min(ctx.runs, kPaperMaxRuns) : ctx.runs;
  torch::NoGradGuard no_grad;
  StageTimes stages;
  int call = 0;
  const int warmup = paper ? 1 : 3;
  Result r;
  r.name = "net_forward_" + config + "_" + std::to_string(w) + "x" + std::to_string(h) + "_t" + std::to_string(threads) +
           (channels_last ? "_nhwc" : "");
  r.threads = threads;
  r.times_ms = timeRuns(runs, [&] {
    ForwardProfiler profiler;
    net->forward(in.left, in.right, in.sparse, 388.8);
    if (call++ >= warmup) stages.record(profiler);
  }, warmup);
  r.add("min_ms", percentile(r.times_ms, 0.0));  // the least disturbed run, where others share the cores
  r.add("params", static_cast<double>(net->parameterCount()));
  r.add("gflops_per_s", stages.gflops() / (percentile(r.times_ms, 0.5) / 1000.0));
  r.add("peak_rss_mb", peakRssMb());
  stages.addTo(r);
  return r;
}

// options: the Engine's layout (channels-last + folded BatchNorm, precision) or the float32 NCHW reference.
Result engineOnKitti(const Context& ctx, const std::string& config, const std::string& name,
                     const EngineOptions& options) {
  const std::string dir = ctx.data_dir + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png"), right = cv::imread(dir + "right.png");
  if (left.empty() || right.empty()) throw std::runtime_error("cannot read the images in " + dir);
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  const cv::Mat sparse =
      projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera).depth;
  resetPeakRss();
  torch::manual_seed(0);
  Engine engine(LiStereoNet(benchConfig(config)), options);
  EngineOutput out;
  Result r;
  r.name = name;
  r.threads = 2;
  // Emulated bfloat16 (no avx512_bf16/amx_bf16) is seconds per frame: a few runs say so.
  const bool emulated = engine.precision() == Precision::bfloat16 && !cpuHasBfloat16();
  std::map<std::string, std::vector<double>> stage_ms;  // EngineTimings per timed run
  int call = 0;
  const int warmup = emulated ? 1 : 3;
  r.times_ms = timeRuns(emulated ? std::min(ctx.runs, 3) : ctx.runs, [&] {
    engine.infer(left, right, sparse, rig.camera, out);
    if (call++ < warmup) return;
    const EngineTimings& t = out.timings;
    for (const auto& [key, ms] : {std::pair<const char*, double>{"ms_preprocessing", t.preprocessing_ms},
                                  {"ms_network", t.network_ms}, {"ms_confidence", t.confidence_ms},
                                  {"ms_output", t.output_ms}, {"ms_anchoring", t.anchoring_ms}})
      stage_ms[key].push_back(ms);
  }, warmup);
  r.add("min_ms", percentile(r.times_ms, 0.0));
  for (const auto& [key, v] : stage_ms) r.add(key, percentile(v, 0.5));  // medians of Engine::infer's stages
  r.add("peak_rss_mb", peakRssMb());
  r.add("precision", toString(engine.precision()));
  r.add("layout", engine.channelsLast() ? "NHWC, BatchNorm folded" : "NCHW, as trained");
  return r;
}

// The fill fusion stage alone on the real frame's LiDAR (random image and network disparity: its cost does not
// depend on them), float32 NCHW, 2 threads: the whole stage, its two fills (lidarFill: nearest + IP-Basic and
// the conversions) and each fill alone (core/nearest_fill.h, core/ip_basic.h); the rest is its tensor work.
// OpenCV's own threads (opencv_threads; TBB in Debian's build) already run IP-Basic's filters on both cores.
Result fillFusionOnKitti(const Context& ctx, const std::string& config) {
  torch::set_num_threads(2);
  keepFreedMemoryForReuse();
  const std::string dir = ctx.data_dir + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png");
  if (left.empty()) throw std::runtime_error("cannot read the images in " + dir);
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  cv::Mat sparse =
      projectToSparseDepth(PointBuffer::fromFloats(scan.xyzi.data(), scan.size()), rig.T_cam_lidar, rig.camera).depth;
  const ModelConfig c = benchConfig(config);
  torch::manual_seed(0);
  FillFusion fusion(c.fill_fusion_channels, c.fill_levels, c.maxDisparity(), c.d_max, c.leaky_relu_slope);
  fusion->eval();
  const int64_t h = left.rows, w = left.cols;
  const torch::Tensor depth = torch::from_blob(sparse.data, {1, 1, h, w}, torch::kFloat32).clone();
  const torch::Tensor inverted = invertSparseDepth(depth, c.d_max);
  const torch::Tensor image = torch::rand({1, 3, h, w}) * 2 - 1, network = torch::rand({1, 1, h, w}) * c.maxDisparity();
  const torch::Tensor fb = torch::full({1}, rig.camera.focalBaseline());
  IpBasicOptions ip;
  ip.max_depth = static_cast<float>(c.d_max);
  torch::NoGradGuard no_grad;
  const int runs = std::min(ctx.runs, 20);
  const auto median = [&](const std::function<void()>& f) { return percentile(timeRuns(runs, f, 2), 0.5); };
  Result r;
  r.name = "net_fill_fusion_" + config + "_kitti_object_1242x375_t2";
  r.threads = 2;
  r.times_ms = timeRuns(runs, [&] { fusion->forward(network, image, inverted, fb); }, 2);
  r.add("ms_lidar_fill", median([&] { lidarFill(inverted, fb, c.d_max, c.maxDisparity()); }));
  r.add("ms_nearest_fill", median([&] { nearestFill(sparse); }));
  r.add("ms_ip_basic", median([&] { ipBasicComplete(sparse, ip); }));
  r.add("opencv_threads", static_cast<double>(cv::getNumThreads()));
  return r;
}

EngineOptions engineOptions(const std::string& precision, bool channels_last) {
  EngineOptions o{"cpu", 2};
  o.precision = precision;
  o.channels_last = channels_last;
  return o;
}

Result trainStep(const Context& ctx) {
  torch::set_num_threads(2);
  keepFreedMemoryForReuse();  // as the Trainer does
  resetPeakRss();
  const ModelConfig c = benchConfig("lite");
  torch::manual_seed(0);
  LiStereoNet net(c);
  net->train();
  const Inputs in = randomInputs(2, 256, 1024, c.d_max);
  const torch::Tensor target = torch::where(in.sparse > 0, c.d_max - in.sparse, torch::zeros_like(in.sparse));
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(1e-4));
  Result r;
  r.name = "net_train_step_lite_256x1024_b2_t2";
  r.threads = 2;
  double total = 0;
  r.times_ms = timeRuns(std::min(ctx.runs, 10), [&] {
    adam.zero_grad();
    const NetOutput o = net->forward(in.left, in.right, in.sparse, 388.8);
    const LossTerms t = totalLoss(o.disparity, o.depth, in.left, in.right, target);
    t.total.backward();
    adam.step();
    total = t.total.item<double>();
  }, 1);
  r.add("loss", total);
  r.add("peak_rss_mb", peakRssMb());
  return r;
}

const bool kRegistered = [] {
  for (const std::string config : {"lite", "fast", "paper"})
    for (auto [w, h] : {std::pair<int, int>{1242, 375}, {1024, 256}})
      for (int t : {1, 2}) {
        std::ostringstream name, what;
        name << "net_forward_" << config << "_" << w << "x" << h << "_t" << t;
        what << config << " model forward, batch 1, " << w << "x" << h << ", " << t << " thread(s), random inputs"
             << (config == "paper" ? " (at most 3 runs)" : "");
        Registrar(name.str(), what.str(), [=](const Context& ctx) { return forward(ctx, config, h, w, t); });
        if (config != "paper")
          Registrar(name.str() + "_nhwc", what.str() + "; BatchNorm folded, NHWC (as the Engine runs it)",
                    [=](const Context& ctx) { return forward(ctx, config, h, w, t, true); });
      }
  for (const std::string config : {"lite", "fast"}) {
    const std::string what = "Engine::infer (preprocessing, " + config +
                             " forward, confidence, cv::Mat out) on the real KITTI frame, 2 threads";
    for (const auto& [suffix, precision, channels_last, how] :
         {std::tuple<std::string, std::string, bool, std::string>{"", "auto", true, "as the node runs it (precision auto)"},
          {"_float32_nchw", "float32", false, "the reference: float32, NCHW, BatchNorm as trained"},
          {"_float32_nhwc", "float32", true, "float32, NHWC, BatchNorm folded"},
          {"_bfloat16_nhwc", "bfloat16", true, "bfloat16 forced (emulated where the CPU lacks bf16)"}}) {
      const std::string name = "net_engine_" + config + "_kitti_object_1242x375_t2" + suffix;
      const EngineOptions options = engineOptions(precision, channels_last);
      Registrar(name, what + ", " + how, [=](const Context& ctx) { return engineOnKitti(ctx, config, name, options); });
    }
  }
  for (const std::string config : {"lite", "fast"})
    Registrar("net_fill_fusion_" + config + "_kitti_object_1242x375_t2",
              "the " + config + " model's fill fusion stage alone on the real frame's LiDAR, float32 NCHW, 2 threads; " +
                  "its fills and each fill alone (ms_*)",
              [=](const Context& ctx) { return fillFusionOnKitti(ctx, config); });
  Registrar("net_train_step_lite_256x1024_b2_t2",
            "lite forward + self-supervised loss + backward + Adam, batch 2 of 256x1024, 2 threads (at most 10 runs)",
            trainStep);
  return true;
}();

}  // namespace
}  // namespace listereo::bench
