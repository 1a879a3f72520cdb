#pragma once
/// @file Scores depth-completion methods frame by frame with the KITTI metrics.
///
/// Protocol per frame: the hold-out (eval/holdout.h) decides which LiDAR returns a method gets;
/// the target is the frame's ground truth (frame.depth_gt) where it has one, else the withheld
/// returns ("held-out LiDAR"). By default a frame with ground truth gets every return and one
/// without gets pixels:0.2; EvalOptions::holdout applies one protocol to every frame. At each
/// level of sparsity (LoS) the input is then subsampled, always from the same pixels (pixel hash,
/// fixed seed). Scores are the KITTI devkit's (its interpolateBackground fill of a prediction's
/// gaps, core/metrics.h) with the miss-as-error figure and the coverage beside them.

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "listereo/core/frame.h"
#include "listereo/core/metrics.h"
#include "listereo/core/pipeline_options.h"
#include "listereo/eval/candidate_weights.h"
#include "listereo/eval/depth_method.h"
#include "listereo/eval/holdout.h"
#include "listereo/eval/invented_geometry.h"
#include "listereo/eval/reliability.h"

namespace listereo::eval {

enum class Protocol { GroundTruth, HeldOutLidar };
const char* protocolName(Protocol p);

struct EvalOptions {
  std::vector<double> los = {1.0};       ///< fractions of the sparse pixels kept as input
  /// One protocol for every frame; unset: none where a frame has ground truth, `held_out` elsewhere.
  std::optional<HoldoutSpec> holdout;
  HoldoutSpec held_out;                  ///< frames without ground truth, by default (pixels:0.2)
  std::uint64_t los_seed = 4;
  std::vector<DepthRange> bins = {{0, 10}, {10, 20}, {20, 40}, {40, 80}};  ///< [m]
  /// Pixels by their distance [px] to the nearest LiDAR pixel of the method's input (min/max in px
  /// here): where a method has to rely on the images rather than on a nearby return.
  std::vector<DepthRange> gap_bins = {{0, 2}, {2, 5}, {5, 10}, {10, std::numeric_limits<float>::infinity()}};
  int visualize_frames = 3;              ///< frames for which panels are kept (at the first LoS)
  /// Projection of a frame's scan (the node's: config/pipeline.yaml); the methods built by
  /// listereo_eval take its anchoring and mask too.
  PipelineOptions pipeline;
  /// Names of frame sources (bag file names) whose frames the evaluated networks saw in training:
  /// the report marks each frame seen or unseen.
  std::vector<std::string> seen_in_training;
  /// The published points counted for invented geometry (the node's points_decimation and points_max_range).
  UnsupportedPointsOptions points;
};

/// Where a frame came from, for the report.
struct FrameSource {
  std::string name;        ///< e.g. the bag's file name, or "synthetic seed 1000"
  std::size_t index = 0;   ///< frame within it
};

/// One frame as it was scored.
struct FrameInfo {
  FrameSource source;
  std::int64_t stamp_ns = 0;
  Protocol protocol = Protocol::GroundTruth;
  HoldoutSpec holdout;
  bool seen_in_training = false;  ///< its source is in EvalOptions::seen_in_training
  std::size_t target_pixels = 0;
  RingSplitInfo rings;            ///< ring hold-outs only
};

/// One method on one frame at one LoS.
struct FrameRecord {
  std::size_t frame = 0;
  std::int64_t stamp_ns = 0;
  std::string method;
  double los = 1;
  Protocol protocol = Protocol::GroundTruth;
  DepthMetrics metrics;         ///< devkit scoring
  DepthMetrics metrics_strict;  ///< a miss as an error
  double time_ms = 0;  ///< the method's complete() call
  std::size_t input_pixels = 0;
  NoSurfaceCounts no_surface;            ///< the frame's no-surface pixels (none without the mask)
  std::size_t unsupported_points = 0;  ///< published points > 1 m above the lens, < 15 m ahead, no return supports
};

struct MethodSummary {
  std::string method, description;
  double los = 1;
  std::size_t frames = 0;
  DepthMetrics mean;                 ///< per image, averaged over images (the devkit's figure)
  DepthMetrics mean_strict;          ///< the same with a miss as an error (no devkit fill)
  DepthMetrics pooled;               ///< all pixels together
  std::vector<DepthMetrics> bins;    ///< mean per distance bin (frames without pixels in a bin are skipped)
  std::vector<DepthMetrics> gap_bins;  ///< mean per bin of distance to the nearest LiDAR input pixel
  double median_time_ms = 0;
  /// A fusion stage's mean weight per candidate (names in candidates) in each bin and gap bin, over the scored
  /// pixels; empty for a method that reports none (DepthMethod::candidateWeights) or a bin without pixels.
  std::vector<std::string> candidates;
  std::vector<std::vector<double>> weight_bins, weight_gap_bins;
  NoSurfaceCounts no_surface;           ///< over every frame with a no-surface mask
  std::size_t no_surface_frames = 0;    ///< frames with a no-surface mask (StereoLidarFrame::no_surface)
  std::size_t unsupported_points = 0;   ///< over every frame (FrameRecord::unsupported_points)
  /// The confidence's reliability diagram over every scored pixel with a depth (reliability.h); empty for a
  /// method without a confidence (DepthMethod::confidence).
  std::vector<ReliabilityBin> reliability;
  std::vector<ThresholdRow> reliability_thresholds;
};

/// Side-by-side images of one frame: input, and per method colourized depth and error map.
struct FramePanel {
  std::size_t frame = 0;
  cv::Mat input;                              ///< left image with the sparse input drawn on it
  std::map<std::string, cv::Mat> depth, error;  ///< by method name, CV_8UC3
};

/// The hold-out a frame is scored with: options.holdout, else none where it has ground truth and
/// options.held_out where it has not.
HoldoutSpec holdoutOf(const StereoLidarFrame& frame, const EvalOptions& options);

/// The LiDAR input every method gets from `frame` before LoS subsampling: the input side of its
/// hold-out, never a withheld return or the ground truth (what listereo_eval --adapt adapts on).
/// @throws std::invalid_argument as Evaluator::addFrame for a frame without LiDAR or a ring hold-out without a scan
cv::Mat methodInput(const StereoLidarFrame& frame, const StereoLidarRig& rig, const EvalOptions& options);

class Evaluator {
 public:
  Evaluator(std::vector<std::unique_ptr<DepthMethod>> methods, EvalOptions options);

  /// Scores every method at every LoS on one frame.
  /// @throws std::invalid_argument when the frame has neither a scan nor a sparse depth image,
  ///         its images do not match the calibration's size, the hold-out needs a scan it does not
  ///         have, or it has no ground truth and the hold-out withholds nothing.
  void addFrame(const StereoLidarFrame& frame, const StereoLidarRig& rig, const FrameSource& source = {});

  std::vector<MethodSummary> summary() const;
  const std::vector<FrameRecord>& records() const { return records_; }
  const std::vector<FrameInfo>& frameInfos() const { return frame_infos_; }
  const std::vector<FramePanel>& panels() const { return panels_; }
  const EvalOptions& options() const { return options_; }
  std::size_t frames() const { return frames_; }
  /// The protocols the frames were scored with ("ground_truth", "held_out_lidar", or both).
  std::vector<Protocol> protocols() const;

 private:
  struct Accumulators {
    DepthMetricsAccumulator all, all_strict{{}, MissPolicy::kAsError};
    std::vector<DepthMetricsAccumulator> bins, gap_bins;
    std::vector<CandidateWeightMeans> weight_bins, weight_gap_bins;
    std::vector<double> times_ms;
    NoSurfaceCounts no_surface;
    std::size_t no_surface_frames = 0, unsupported_points = 0;
    std::optional<ReliabilityAccumulator> reliability;  ///< once the method gives a confidence
  };
  std::vector<std::unique_ptr<DepthMethod>> methods_;
  EvalOptions options_;
  std::map<std::pair<std::string, double>, Accumulators> acc_;
  std::vector<FrameRecord> records_;
  std::vector<FrameInfo> frame_infos_;
  std::vector<FramePanel> panels_;
  std::size_t frames_ = 0;
};

}  // namespace listereo::eval
