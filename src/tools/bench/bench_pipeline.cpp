// One frame of the pipeline the node runs (pipeline::FrameProcessor, the call the nodelet and listereo_eval make):
// the real KITTI object frame's scan projected, the shipped model, the anchoring and the masks, with the median
// time of each stage.
#include <map>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "bench_registry.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/kitti/velodyne_bin.h"
#include "listereo/core/statistics.h"
#include "listereo/net/inference_copy.h"
#include "listereo/pipeline/frame_processor.h"
#include "listereo/util/package_paths.h"

namespace listereo::bench {
namespace {

// mask: the node's mask_above_scan (off by default), to time the masks' stage with it.
Result frameOnKitti(const Context& ctx, const std::string& name, bool mask) {
  const std::string dir = ctx.data_dir + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png"), right = cv::imread(dir + "right.png");
  if (left.empty() || right.empty()) throw std::runtime_error("cannot read the images in " + dir);
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const LidarScan scan = readVelodyneBin(dir + "lidar.bin");
  const PointBuffer points = PointBuffer::fromFloats(scan.xyzi.data(), scan.size());
  pipeline::FrameOptions options;  // the node's defaults
  options.pipeline.mask_above_scan.enabled = mask;
  pipeline::FrameProcessor processor(
      std::make_unique<net::Engine>(util::packageFile("models/listereo_lite.pt"), net::EngineOptions{"cpu", 2}), options);
  std::map<std::string, std::vector<double>> stages;
  Result r;
  r.name = name;
  r.threads = 2;
  constexpr int kWarmup = 3;  // timeRuns' untimed calls: their stage times are not recorded either
  int call = 0;
  r.times_ms = timeRuns(ctx.runs, [&] {
    const pipeline::StageTimes& t = processor.process(left, right, points, rig).times;
    if (call++ < kWarmup) return;
    for (const auto& [stage, ms] : {std::pair<const char*, double>{"projection_ms", t.projection_ms},
                                    {"network_ms", t.engine.network_ms}, {"anchoring_ms", t.engine.anchoring_ms},
                                    {"mask_ms", t.mask_ms}})
      stages[stage].push_back(ms);
  }, kWarmup);
  r.add("min_ms", percentile(r.times_ms, 0.0));
  for (const auto& [stage, ms] : stages) r.add("median_" + stage, percentile(ms, 0.5));
  r.add("precision", toString(processor.engine().precision()));
  return r;
}

const bool kRegistered = [] {
  const std::string what = "pipeline::FrameProcessor::process (projection, shipped lite model, anchoring, masks) on the "
                           "real KITTI frame, 2 threads, ";
  Registrar("pipeline_frame_kitti_object_1242x375_t2", what + "the node's defaults",
            [](const Context& ctx) { return frameOnKitti(ctx, "pipeline_frame_kitti_object_1242x375_t2", false); });
  Registrar("pipeline_frame_kitti_object_1242x375_t2_mask_above_scan", what + "mask_above_scan on", [](const Context& ctx) {
    return frameOnKitti(ctx, "pipeline_frame_kitti_object_1242x375_t2_mask_above_scan", true);
  });
  return true;
}();

}  // namespace
}  // namespace listereo::bench
