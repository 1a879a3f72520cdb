// Training throughput of the real training loop (Trainer: cache reads, bottom crops, LoS, batch
// tensors, forward, losses, backward, Adam) for the lite and paper models at the paper's 256x1024
// crops, and the cost of preparing one batch alone. Synthetic KITTI-sized frames (1242x375:
// random texture, 5 % LiDAR density) in a temporary sample cache.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/core.hpp>

#include "bench_registry.h"
#include "listereo/data/sample_cache.h"
#include "listereo/net/model_config.h"
#include "listereo/train/trainer.h"
#include "listereo/util/package_paths.h"

namespace listereo::bench {
namespace {

namespace fs = std::filesystem;

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("listereo_bench_train_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
};

// Peak resident set size of the process [MiB] (Linux VmHWM).
double peakRssMb() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

data::TrainingSample kittiSizedSample(int seed) {
  data::TrainingSample s;
  s.stamp_ns = 1'000'000'000LL * (seed + 1);
  s.camera.fx = s.camera.fy = 721.5377;
  s.camera.cx = 609.5593;
  s.camera.cy = 172.854;
  s.camera.baseline = 0.5372;
  s.camera.size = {1242, 375};
  cv::RNG rng(static_cast<std::uint64_t>(seed) + 7);
  s.left.create(375, 1242, CV_8UC3);
  s.right.create(375, 1242, CV_8UC3);
  rng.fill(s.left, cv::RNG::UNIFORM, 0, 256);
  rng.fill(s.right, cv::RNG::UNIFORM, 0, 256);
  s.sparse = cv::Mat::zeros(375, 1242, CV_32FC1);
  for (int k = 0; k < 375 * 1242 / 20; ++k) s.sparse.at<float>(rng.uniform(100, 375), rng.uniform(0, 1242)) = rng.uniform(5.f, 80.f);
  return s;
}

train::TrainingData syntheticData(const fs::path& dir, int frames) {
  train::TrainingData d;
  d.train.add(data::SampleCache::openOrBuild((dir / "frames.samples").string(), "bench", [&](const auto& sink) {
    for (int i = 0; i < frames; ++i) sink(kittiSizedSample(i));
  }));
  d.description = std::to_string(frames) + " synthetic 1242x375 frames";
  return d;
}

train::TrainConfig benchRun(const fs::path& dir, int batch, int steps) {
  train::TrainConfig c;
  c.output_dir = (dir / "out").string();
  c.batch_size = batch;
  c.epochs = 1;
  c.max_steps = steps;
  c.checkpoint_every = 0;
  c.log_every = 1000000;
  c.threads = 2;
  return c;
}

// Steps of one Trainer::run; the first (allocations, oneDNN primitive creation) is dropped.
// `suffix`, `precision`, `channels_last`: the layout variant (TrainConfig's keys; defaults = as listereo_train runs).
Result throughput(const Context& ctx, const std::string& model, int batch, int max_runs, const std::string& suffix = "",
                  const std::string& precision = train::TrainConfig{}.precision,
                  bool channels_last = train::TrainConfig{}.channels_last) {
  Scratch scratch;
  const int runs = std::min(ctx.runs, max_runs);
  train::TrainConfig config = benchRun(scratch.dir, batch, runs + 1);
  config.precision = precision;
  config.channels_last = channels_last;
  std::ostringstream quiet;
  train::Trainer trainer(config, net::loadModelConfig(listereo::util::packageDir() + "/config/model_" + model + ".yaml"),
                         syntheticData(scratch.dir, batch * (runs + 1)), quiet);
  trainer.run([] { return false; });
  Result r;
  r.name = "train_step_" + model + "_256x1024_b" + std::to_string(batch) + suffix;
  r.threads = config.threads;
  const auto steps = train::TrainingLog::readSteps(config.output_dir + "/train_log.csv");
  for (std::size_t i = 1; i < steps.size(); ++i) r.times_ms.push_back(1000.0 * batch / steps[i].samples_per_s);
  r.add("samples_per_s", batch * 1000.0 / percentile(r.times_ms, 0.5));
  r.add("batch", static_cast<double>(batch));
  r.add("peak_rss_mb", peakRssMb());
  r.add("mixed_precision", trainer.trainingStep().mixedPrecision() ? "bfloat16 autocast" : "float32");
  r.add("layout", config.channels_last ? "NHWC activations" : "NCHW");
  return r;
}

// Reading a batch of 10 frames from the (page-cached) sample cache, cropping, LoS 0.5, tensors;
// optionally with every augmentation on.
Result prepareBatch(const Context& ctx, bool augmented) {
  Scratch scratch;
  train::TrainConfig config = benchRun(scratch.dir, 10, 1);
  config.los = 0.5;
  if (augmented) {
    data::Augmentation& a = config.augmentation;
    a.flip = 0.5;
    a.lidar.ring_keep_every = {1, 2, 4};  // these frames have no rings: elevation bins
    a.lidar.los_min = 0.3;
    a.lidar.extrinsic_deg = 0.5;
    a.lidar.extrinsic_m = 0.02;
    a.image = {0.05, 0.2, 0.2, 0.1, 0.02, 1.0, 0.1};
  }
  std::ostringstream quiet;
  train::Trainer trainer(config, net::loadModelConfig(listereo::util::packageDir() + "/config/model_lite.yaml"),
                         syntheticData(scratch.dir, 20), quiet);
  Result r;
  r.name = augmented ? "train_prepare_batch_b10_kitti_augmented" : "train_prepare_batch_b10_kitti";
  r.threads = 1;  // the trainer prepares the next batch on one background thread
  std::int64_t step = 0;
  r.times_ms = timeRuns(std::min(ctx.runs, 20), [&] { trainer.loadBatch(0, step++ % trainer.stepsPerEpoch()); }, 2);
  return r;
}

const Registrar kLite{"train_step_lite_256x1024_b2",
                      "Trainer steps, lite model, batch 2 of 256x1024 bottom crops, 2 threads (samples_per_s)",
                      [](const Context& ctx) { return throughput(ctx, "lite", 2, 10); }};
const Registrar kLiteReference{
    "train_step_lite_256x1024_b2_float32_nchw",
    "the same, float32 and NCHW (the reference the mixed-precision channels-last figure is a multiple of)",
    [](const Context& ctx) { return throughput(ctx, "lite", 2, 10, "_float32_nchw", "float32", false); }};
// The default (train.yaml) is NCHW where channels-last was measured slower; this is the NHWC variant.
const Registrar kLiteNhwc{"train_step_lite_256x1024_b2_float32_nhwc", "the same, float32 with NHWC activations",
                          [](const Context& ctx) { return throughput(ctx, "lite", 2, 10, "_float32_nhwc", "float32", true); }};
const Registrar kLiteBf16{
    "train_step_lite_256x1024_b2_bfloat16_nhwc",
    "the same, bfloat16 autocast forced, NHWC (emulated, slow, where the CPU lacks bf16; 3 steps)",
    [](const Context& ctx) { return throughput(ctx, "lite", 2, 3, "_bfloat16_nhwc", "bfloat16", true); }};
// The paper model's 193-bin full-resolution distribution needs several GB per sample: batch 1.
const Registrar kPaper{"train_step_paper_256x1024_b1",
                       "Trainer steps, paper model, batch 1 of 256x1024 bottom crops, 2 threads (3 steps)",
                       [](const Context& ctx) { return throughput(ctx, "paper", 1, 3); }};
const Registrar kPrepare{"train_prepare_batch_b10_kitti",
                         "one batch of 10 from the sample cache: 1242x375 frames, crop, LoS 0.5, tensors",
                         [](const Context& ctx) { return prepareBatch(ctx, false); }};
const Registrar kPrepareAugmented{"train_prepare_batch_b10_kitti_augmented",
                                  "the same with every augmentation on (flip, rings, LoS, extrinsics, images)",
                                  [](const Context& ctx) { return prepareBatch(ctx, true); }};

}  // namespace
}  // namespace listereo::bench
