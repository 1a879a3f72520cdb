#include "listereo/eval/evaluator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "listereo/core/interpolate_background.h"
#include "listereo/core/statistics.h"
#include "listereo/core/visualization.h"

namespace listereo::eval {
namespace {

cv::Mat sparseOf(const StereoLidarFrame& f, const StereoLidarRig& rig, const ProjectionOptions& opt) {
  if (!f.scan.xyzi.empty())
    return projectToSparseDepth(PointBuffer::fromFloats(f.scan.xyzi.data(), f.scan.size()), rig.T_cam_lidar,
                                rig.camera, opt)
        .depth;
  if (!f.depth_sparse.empty()) return f.depth_sparse;
  throw std::invalid_argument("frame has neither a LiDAR scan nor a sparse depth image");
}

// The input a method gets and the withheld returns, by the frame's hold-out.
data::HeldOutSplit splitOf(const StereoLidarFrame& f, const StereoLidarRig& rig, const HoldoutSpec& spec,
                           const ProjectionOptions& projection, RingSplitInfo& rings) {
  if (!spec.needsScan()) return holdOut(sparseOf(f, rig, projection), spec);
  if (f.scan.xyzi.empty())
    throw std::invalid_argument("hold-out " + spec.str() + " withholds laser rings, but the frame has no scan, only a " +
                                "sparse depth image: use rows:K or pixels:F for such data");
  return holdOutRings(f.scan, spec, rig.T_cam_lidar, rig.camera, projection, &rings);
}

// |pred - target| [m] at the target pixels, coloured (0 m blue ... >= 5 m red), dilated to be visible.
cv::Mat errorMap(const cv::Mat& pred, const cv::Mat& target) {
  cv::Mat level = cv::Mat::zeros(target.size(), CV_8UC1), mask = cv::Mat::zeros(target.size(), CV_8UC1);
  for (int r = 0; r < target.rows; ++r)
    for (int c = 0; c < target.cols; ++c) {
      const float t = target.at<float>(r, c);
      if (!(t > 0)) continue;
      const float p = pred.at<float>(r, c);
      const float e = std::isfinite(p) && p > 0 ? std::abs(p - t) : t;
      level.at<uchar>(r, c) = cv::saturate_cast<uchar>(255.f * std::min(e / 5.f, 1.f));
      mask.at<uchar>(r, c) = 255;
    }
  const cv::Mat k = cv::getStructuringElement(cv::MORPH_ELLIPSE, {3, 3});
  cv::dilate(level, level, k);
  cv::dilate(mask, mask, k);
  cv::Mat colour, out = cv::Mat::zeros(target.size(), CV_8UC3);
  cv::applyColorMap(level, colour, cv::COLORMAP_JET);
  colour.copyTo(out, mask);
  return out;
}

// The target restricted to pixels whose distance [px] to the nearest input return is in `gap`.
cv::Mat targetWithin(const cv::Mat& target, const cv::Mat& gap_px, const DepthRange& gap) {
  cv::Mat out = cv::Mat::zeros(target.size(), CV_32FC1);
  target.copyTo(out, (gap_px >= gap.min) & (gap_px < gap.max));
  return out;
}

// The scored pixels of `target` in [range.min, range.max) [m] (CV_8UC1), as DepthMetricsAccumulator takes them.
cv::Mat scoredIn(const cv::Mat& target, const DepthRange& range) {
  return (target > 0) & (target >= range.min) & (target < range.max);
}

}  // namespace

HoldoutSpec holdoutOf(const StereoLidarFrame& frame, const EvalOptions& options) {
  if (options.holdout) return *options.holdout;
  return frame.depth_gt.empty() ? options.held_out : HoldoutSpec::parse("none");
}

cv::Mat methodInput(const StereoLidarFrame& frame, const StereoLidarRig& rig, const EvalOptions& options) {
  RingSplitInfo rings;
  return splitOf(frame, rig, holdoutOf(frame, options), options.pipeline.projection, rings).input;
}

const char* protocolName(Protocol p) { return p == Protocol::GroundTruth ? "ground_truth" : "held_out_lidar"; }

Evaluator::Evaluator(std::vector<std::unique_ptr<DepthMethod>> methods, EvalOptions options)
    : methods_(std::move(methods)), options_(std::move(options)) {
  if (methods_.empty()) throw std::invalid_argument("Evaluator: no methods to evaluate");
  // Results are reported by name: two methods of one name (two checkpoints both called checkpoint.pt)
  // would be indistinguishable in the report.
  for (std::size_t i = 0; i < methods_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (methods_[i]->name() == methods_[j]->name())
        throw std::invalid_argument("Evaluator: two methods are named '" + methods_[i]->name() +
                                    "' (a checkpoint method is named after its file: give the files distinct names)");
  for (double los : options_.los)
    if (!(los > 0 && los <= 1)) throw std::invalid_argument("Evaluator: LoS must be in (0, 1], got " + std::to_string(los));
  if (options_.points.decimation < 1)
    throw std::invalid_argument("Evaluator: points decimation must be >= 1, got " +
                                std::to_string(options_.points.decimation));
}

void Evaluator::addFrame(const StereoLidarFrame& frame, const StereoLidarRig& rig, const FrameSource& source) {
  const cv::Size size = rig.camera.size;
  if (frame.left.size() != size || frame.right.size() != size)
    throw std::invalid_argument("frame images are not the calibrated size " + std::to_string(size.width) + "x" +
                                std::to_string(size.height));
  const bool has_gt = !frame.depth_gt.empty();
  if (has_gt && frame.depth_gt.size() != size) throw std::invalid_argument("ground truth is not the image size");
  const cv::Mat& no_surface = frame.no_surface;
  if (!no_surface.empty() && (no_surface.size() != size || no_surface.type() != CV_8UC1))
    throw std::invalid_argument("the no-surface mask is not a CV_8UC1 image of the image size");
  const Protocol protocol = has_gt ? Protocol::GroundTruth : Protocol::HeldOutLidar;
  FrameInfo info;
  info.source = source;
  info.stamp_ns = frame.stamp_ns;
  info.protocol = protocol;
  info.holdout = holdoutOf(frame, options_);
  info.seen_in_training = std::find(options_.seen_in_training.begin(), options_.seen_in_training.end(), source.name) !=
                          options_.seen_in_training.end();
  const data::HeldOutSplit split = splitOf(frame, rig, info.holdout, options_.pipeline.projection, info.rings);
  const cv::Mat available = split.input, target = has_gt ? frame.depth_gt : split.target;
  info.target_pixels = static_cast<std::size_t>(cv::countNonZero(target > 0));
  if (info.target_pixels == 0)
    throw std::invalid_argument("frame " + std::to_string(frames_) + " has nothing to score: no ground truth, and the " +
                                "hold-out " + info.holdout.str() + " withheld no return");
  frame_infos_.push_back(info);  // before the methods run: their records refer to it
  const bool keep_panel = static_cast<int>(panels_.size()) < options_.visualize_frames;
  FramePanel panel;
  panel.frame = frames_;

  for (std::size_t l = 0; l < options_.los.size(); ++l) {
    const double los = options_.los[l];
    const cv::Mat input = los < 1 ? data::subsampleSparse(available, los, options_.los_seed) : available;
    if (keep_panel && l == 0) panel.input = overlaySparseDepth(frame.left, input);
    cv::Mat gap_px;  // [px] to the nearest input return (Euclidean, OpenCV's 5x5 mask)
    cv::distanceTransform(input == 0, gap_px, cv::DIST_L2, cv::DIST_MASK_5);
    std::vector<cv::Mat> gap_targets, bin_pixels, gap_pixels;
    for (const auto& g : options_.gap_bins) {
      gap_targets.push_back(targetWithin(target, gap_px, g));
      gap_pixels.push_back(scoredIn(gap_targets.back(), {}));
    }
    for (const auto& b : options_.bins) bin_pixels.push_back(scoredIn(target, b));
    for (auto& m : methods_) {
      const auto t0 = std::chrono::steady_clock::now();
      const cv::Mat pred = m->complete({frame.left, frame.right, input, rig.camera, &rig.T_cam_lidar});
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (pred.type() != CV_32FC1 || pred.size() != size)
        throw std::runtime_error("method " + m->name() + " returned an image of the wrong type or size");

      auto [it, inserted] = acc_.try_emplace({m->name(), los});
      Accumulators& a = it->second;
      if (inserted) {
        for (const auto& b : options_.bins) a.bins.emplace_back(b);
        a.gap_bins.resize(options_.gap_bins.size());
        a.weight_bins.resize(options_.bins.size());
        a.weight_gap_bins.resize(options_.gap_bins.size());
      }
      const cv::Mat filled = interpolateBackground(pred);  // the devkit's fill, once for every accumulator
      a.all.add(pred, target, filled);
      a.all_strict.add(pred, target);
      for (auto& b : a.bins) b.add(pred, target, filled);
      for (std::size_t g = 0; g < gap_targets.size(); ++g) a.gap_bins[g].add(pred, gap_targets[g], filled);
      const CandidateWeights weights = m->candidateWeights();
      for (std::size_t b = 0; b < bin_pixels.size(); ++b) a.weight_bins[b].add(weights, bin_pixels[b]);
      for (std::size_t g = 0; g < gap_pixels.size(); ++g) a.weight_gap_bins[g].add(weights, gap_pixels[g]);
      a.times_ms.push_back(ms);
      if (const cv::Mat confidence = m->confidence(); !confidence.empty()) {
        if (!a.reliability) a.reliability.emplace();
        a.reliability->add(pred, target, confidence, no_surface);
      }
      const NoSurfaceCounts sky = noSurfaceCounts(pred, no_surface);
      const std::size_t unsupported = unsupportedPointsAhead(pred, input, rig.camera, options_.points);
      a.no_surface += sky;
      a.no_surface_frames += !no_surface.empty();
      a.unsupported_points += unsupported;
      records_.push_back({frames_, frame.stamp_ns, m->name(), los, protocol, a.all.last(), a.all_strict.last(), ms,
                          static_cast<std::size_t>(cv::countNonZero(input)), sky, unsupported});
      if (keep_panel && l == 0) {
        panel.depth[m->name()] = colorizeDepth(pred);
        panel.error[m->name()] = errorMap(pred, target);
      }
    }
  }
  if (keep_panel) panels_.push_back(std::move(panel));
  ++frames_;
}

std::vector<MethodSummary> Evaluator::summary() const {
  std::vector<MethodSummary> out;
  for (double los : options_.los)
    for (const auto& m : methods_) {
      const auto it = acc_.find({m->name(), los});
      if (it == acc_.end()) continue;
      const Accumulators& a = it->second;
      MethodSummary s;
      s.method = m->name();
      s.description = m->description();
      s.los = los;
      s.frames = a.all.images();
      s.mean = a.all.mean();
      s.mean_strict = a.all_strict.mean();
      s.pooled = a.all.pooled();
      for (const auto& b : a.bins) s.bins.push_back(b.mean());
      for (const auto& b : a.gap_bins) s.gap_bins.push_back(b.mean());
      for (const auto& w : a.weight_bins) s.weight_bins.push_back(w.mean());
      for (const auto& w : a.weight_gap_bins) s.weight_gap_bins.push_back(w.mean());
      for (const auto& w : a.weight_bins)
        if (w.images()) s.candidates = w.names();
      s.median_time_ms = a.times_ms.empty() ? 0 : percentile(a.times_ms, 0.5);
      s.no_surface = a.no_surface;
      s.no_surface_frames = a.no_surface_frames;
      s.unsupported_points = a.unsupported_points;
      if (a.reliability) {
        s.reliability = a.reliability->bins();
        s.reliability_thresholds = a.reliability->thresholds();
      }
      out.push_back(std::move(s));
    }
  return out;
}

std::vector<Protocol> Evaluator::protocols() const {
  bool gt = false, held = false;
  for (const auto& r : records_) (r.protocol == Protocol::GroundTruth ? gt : held) = true;
  std::vector<Protocol> p;
  if (gt) p.push_back(Protocol::GroundTruth);
  if (held) p.push_back(Protocol::HeldOutLidar);
  return p;
}

}  // namespace listereo::eval
