// What predicting the disparity at 1/s and upsampling it costs, independent of any training: a perfect
// full-resolution disparity map, area-averaged to 1/s, brought back (1) bilinearly, as the lite network
// does by default, and (2) by the best convex combination of the 3x3 cells around each pixel, the most
// that learned convex upsampling (net/convex_upsampling.h) can reach from the same coarse map.
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_registry.h"
#include "listereo/core/kitti/calib.h"
#include "listereo/core/metrics.h"
#include "listereo/core/nearest_fill.h"
#include "listereo/eval/baselines/sgbm_stereo.h"
#include "listereo/sim/generator.h"

namespace listereo::bench {
namespace {

constexpr int kScales[] = {2, 4, 8};

/// The ground-truth disparity clamped to the range of the 3x3 cells around its own: a convex
/// combination of those cells can take any value in that range and none outside it.
cv::Mat bestConvex(const cv::Mat& coarse, const cv::Mat& gt_disparity) {
  cv::Mat lo, hi;
  cv::erode(coarse, lo, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::dilate(coarse, hi, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::resize(lo, lo, gt_disparity.size(), 0, 0, cv::INTER_NEAREST);  // each pixel its cell's range
  cv::resize(hi, hi, gt_disparity.size(), 0, 0, cv::INTER_NEAREST);
  return cv::min(cv::max(gt_disparity, lo), hi);
}

/// Upsamples one frame both ways at each scale into `collected`. @param dense the disparity to downsample
/// [px]; @param ref_disparity [px] and @param ref_depth [m] what it is scored against (0 = not scored).
void upsampleFrame(const cv::Mat& dense, const cv::Mat& ref_disparity, const cv::Mat& ref_depth,
                   double focal_baseline, std::map<std::string, std::vector<cv::Mat>>& collected) {
  for (int s : kScales) {
    cv::Mat coarse, bilinear;
    cv::resize(dense, coarse, cv::Size(dense.cols / s, dense.rows / s), 0, 0, cv::INTER_AREA);
    cv::resize(coarse, bilinear, dense.size(), 0, 0, cv::INTER_LINEAR);
    const cv::Mat convex = bestConvex(coarse, ref_disparity);
    for (const auto& [mode, up] : {std::pair<std::string, cv::Mat>{"bilinear", bilinear}, {"best_convex", convex}}) {
      const std::string k = mode + "_s" + std::to_string(s);
      collected[k + "_disp"].push_back(up);
      collected[k + "_depth"].push_back(focal_baseline / cv::max(up, 1e-3));
    }
  }
  collected["ref_disp"].push_back(ref_disparity);
  collected["ref_depth"].push_back(ref_depth);
}

/// Adds "<mode>_s<s>_{epe_px,rmse_mm,mae_mm}", all pixels of all frames pooled.
void report(Result& r, std::map<std::string, std::vector<cv::Mat>>& c) {
  cv::Mat ref_disp, ref_depth;
  cv::vconcat(c["ref_disp"], ref_disp);
  cv::vconcat(c["ref_depth"], ref_depth);
  for (int s : kScales)
    for (const std::string mode : {"bilinear", "best_convex"}) {
      const std::string k = mode + "_s" + std::to_string(s);
      cv::Mat disp, depth;
      cv::vconcat(c[k + "_disp"], disp);
      cv::vconcat(c[k + "_depth"], depth);
      const DisparityMetrics m = computeDisparityMetrics(disp, ref_disp);
      const DepthMetrics d = computeDepthMetrics(depth, ref_depth, DepthRange{0.f, 80.f});
      r.add(k + "_epe_px", m.epe);
      r.add(k + "_rmse_mm", d.rmse_mm);
      r.add(k + "_mae_mm", d.mae_mm);
      if (s == 2 && mode == "bilinear") r.add("pixels", static_cast<double>(m.pixels));
    }
}

/// A size both 1/2, 1/4 and 1/8 divide: the top-left crop, as the network pads to a multiple of 8.
cv::Rect divisibleCrop(cv::Size size) { return {0, 0, size.width / 8 * 8, size.height / 8 * 8}; }

// Reference: SGBM on the real KITTI pair, scored on its valid pixels (holes nearest-filled before the
// downsampling so that they do not bleed in as zeros).
Result kittiObject(const Context& ctx) {
  const std::string dir = ctx.data_dir + "/kitti_object/";
  const cv::Mat left = cv::imread(dir + "left.png"), right = cv::imread(dir + "right.png");
  if (left.empty() || right.empty()) throw std::runtime_error("cannot read the images in " + dir);
  const StereoLidarRig rig = loadKittiObjectCalib(dir + "calib.txt", left.size());
  const eval::StereoResult sgbm = eval::sgbmStereo(left, right, rig.camera);
  const cv::Rect crop = divisibleCrop(left.size());
  const cv::Mat dense = nearestFill(sgbm.disparity)(crop).clone();
  Result r;
  r.name = "net_lowres_cost_kitti_object";
  r.threads = 1;
  std::map<std::string, std::vector<cv::Mat>> collected;
  r.times_ms = timeRuns(std::min(ctx.runs, 5), [&] {
    collected.clear();
    upsampleFrame(dense, sgbm.disparity(crop).clone(), sgbm.depth(crop).clone(), rig.camera.focalBaseline(),
                collected);
  }, 0);
  report(r, collected);
  return r;
}

// Reference: the 8 frames of held-out street 1000 (listereo_sim --seed 1000 --frames 8, as in the
// evaluation), the dense ground truth downsampled, scored on the semi-dense ground truth (all frames pooled).
Result syntheticStreet(const Context& ctx) {
  sim::SimConfig config;
  config.seed = 1000;
  config.frames = 8;
  const sim::Generator generator(config);
  const double fb = generator.rig().camera.focalBaseline();
  Result r;
  r.name = "net_lowres_cost_synthetic_street";
  r.threads = 1;
  std::vector<sim::SimFrame> frames;
  for (int i = 0; i < config.frames; ++i) frames.push_back(generator.frame(i));
  std::map<std::string, std::vector<cv::Mat>> collected;
  r.times_ms = timeRuns(std::min(ctx.runs, 3), [&] {
    collected.clear();
    for (const sim::SimFrame& f : frames) {
      const cv::Rect crop = divisibleCrop(f.depth_dense.size());
      cv::Mat dense, ref;
      cv::divide(fb, f.depth_dense, dense);  // the sky (depth 0) gets disparity 0: OpenCV's x/0 is 0
      cv::divide(fb, f.depth_semi_dense, ref);
      upsampleFrame(dense(crop), ref(crop).clone(), f.depth_semi_dense(crop).clone(), fb, collected);
    }
  }, 0);
  report(r, collected);
  return r;
}

const Registrar kKitti{"net_lowres_cost_kitti_object",
                       "a perfect 1/2, 1/4, 1/8 disparity map upsampled bilinearly or by the best convex weights, vs "
                       "SGBM on the real KITTI pair",
                       kittiObject};
const Registrar kSynthetic{"net_lowres_cost_synthetic_street",
                           "the same against the ground truth of the 8 frames of held-out street 1000",
                           syntheticStreet};

}  // namespace
}  // namespace listereo::bench
