#include "node_schema.h"

namespace listereo::nodelets {
namespace {

// [s]: a lookup that waits longer than a minute for a transform has lost the frame long before.
constexpr double kMaxTfTimeout = 60.0;
// [s]: every other duration; a day is beyond any use and far inside ros::Duration's 2^31 s, which
// throws from its constructor beyond, outside any check.
constexpr double kMaxDuration = 86400.0;

}  // namespace

util::options::Fields nodeFields(NodeParameters& p) {
  util::options::Fields f;
  f.group("network");
  f.add("model", p.model, "LiStereo checkpoint; empty: the package's `models/listereo_lite.pt`, found at run time (util/package_paths.h)");
  f.add("device", p.device, "`cpu`, `cuda`, `cuda:N` or `auto` (CUDA when LibTorch has it and a GPU is present)");
  f.add("precision", p.precision, "`auto`: bfloat16 layers where the CPU has avx512_bf16 or amx_bf16, float32 elsewhere and on CUDA; "
        "the disparity distribution and soft argmax are float32 either way")
      .oneOf({"auto", "float32", "bfloat16"});
  f.add("threads", p.threads, "LibTorch intra-op threads; more than the cores present are lowered to them")
      .atLeast(0).note("0 = all cores");
  f.group("inputs");
  f.add("lidar_input", p.lidar_input, "`cloud` (PointCloud2 on velodyne_points) or `sparse_depth` (32FC1 on sparse_depth_in)")
      .oneOf({"cloud", "sparse_depth"});
  f.add("image_transport", p.image_transport,
        "transport of the image inputs (`compressed`, ...); one whose plugin is not installed (Debian 12 ships no "
        "`compressed`) falls back to `raw` with an error naming the plugin and a WARN diagnostic");
  f.group("extrinsic");
  f.add("tf_timeout", p.tf_timeout, "wait for the LiDAR -> left optical transform at the cloud stamp")
      .unit("s").atLeast(0).atMost(kMaxTfTimeout);
  f.add("static_extrinsic", p.static_extrinsic, "look the transform up once and reuse it (a rigid mount)");
  f.add(pipelineFields(p.pipeline));
  f.group("output");
  f.add("points_decimation", p.points_decimation, "every n-th pixel in each direction goes into `points`")
      .unit("px").atLeast(1).note("1 = every pixel").runtime();
  f.add("points_max_range", p.points_max_range, "deeper pixels become NaN points").unit("m").above(0).runtime();
  f.add("mask_saturated", p.mask_saturated, "NaN (not d_max) where the network's depth saturates (README, \"Depth range\")")
      .runtime();
  f.add("min_confidence", p.min_confidence,
        "with a validity head (the shipped model has one): NaN depth and disparity, and no point, where "
        "`confidence/image`, the probability that the depth is within max(1 m, 5 %), is below this; a model without "
        "one is never thresholded (README, \"Confidence\")")
      .atLeast(0).atMost(1).note("0 = off").runtime();
  f.group("diagnostics");
  f.add("diagnostic_window", p.health.window, "sliding window of wall time of the values below (not /clock: under a replay it starts at 0 and stops with the bag)")
      .unit("s").above(0).atMost(kMaxDuration).runtime();
  f.add("diagnostic_min_rate", p.health.min_rate, "output rate below: WARN (once a full window has passed and an output has subscribers)")
      .unit("Hz").above(0).runtime();
  f.add("diagnostic_max_rate", p.health.max_rate, "output rate above: WARN").unit("Hz").above(0).runtime();
  f.add("diagnostic_warn_drop_ratio", p.health.warn_drop_ratio, "dropped / (dropped + published) at or above: WARN")
      .above(0).runtime();
  f.add("diagnostic_error_drop_ratio", p.health.error_drop_ratio, "dropped / (dropped + published) at or above: ERROR")
      .above(0).runtime();
  f.add("diagnostic_warn_latency", p.health.warn_latency, "mean latency, left stamp -> outputs out, at or above: WARN")
      .unit("s").above(0).atMost(kMaxDuration).runtime();
  f.add("diagnostic_error_latency", p.health.error_latency, "mean latency, left stamp -> outputs out, at or above: ERROR")
      .unit("s").above(0).atMost(kMaxDuration).runtime();
  f.group("adaptation");
  f.add("online_adaptation", p.online_adaptation,
        "fine-tune the network on the incoming frames in a background thread (README, \"Adapting to your vehicle\")");
  f.add("adaptation_period", p.adaptation_period, "a self-supervised step on every n-th synced frame")
      .unit("frames").atLeast(1).note("1 = every synced frame");
  f.add("adaptation_threads", p.adaptation_threads, "LibTorch intra-op threads of the adapter thread (the Engine keeps `threads`); at most the cores present")
      .atLeast(1);
  f.add("adaptation_save_period", p.adaptation_save_period, "between saves of the adapted weights (atomic), and one at shutdown")
      .unit("s").above(0).atMost(kMaxDuration);
  f.add("adaptation_output", p.adaptation_output, "file of the adapted weights; empty = not saved (a warning); the model file is refused");
  return f;
}

}  // namespace listereo::nodelets
