#pragma once
/// @file Scores depth-completion methods frame by frame with the KITTI metrics.
///
/// Protocol per frame: with ground truth (frame.depth_gt) every method gets the whole sparse
/// input and is scored on the ground truth; without it, a fixed fraction of the LiDAR pixels
/// is withheld from the input and scored ("held-out LiDAR"). At each level of sparsity (LoS)
/// the input is subsampled first, always from the same pixels (pixel hash, fixed seed).

#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "listereo/core/frame.h"
#include "listereo/core/metrics.h"
#include "listereo/core/projection.h"
#include "listereo/eval/depth_method.h"

namespace listereo::eval {

enum class Protocol { GroundTruth, HeldOutLidar };
const char* protocolName(Protocol p);

struct EvalOptions {
  std::vector<double> los = {1.0};       ///< fractions of the sparse pixels kept as input
  double held_out_fraction = 0.2;        ///< withheld when there is no ground truth
  std::uint64_t held_out_seed = 20181001;
  std::uint64_t los_seed = 4;
  std::vector<DepthRange> bins = {{0, 10}, {10, 20}, {20, 40}, {40, 80}};  ///< [m]
  /// Pixels by their distance [px] to the nearest LiDAR pixel of the method's input (min/max in px
  /// here): where a method has to rely on the images rather than on a nearby return.
  std::vector<DepthRange> gap_bins = {{0, 2}, {2, 5}, {5, 10}, {10, std::numeric_limits<float>::infinity()}};
  int visualize_frames = 3;              ///< frames for which panels are kept (at the first LoS)
  ProjectionOptions projection;          ///< when a frame carries a scan rather than a sparse image
};

/// One method on one frame at one LoS.
struct FrameRecord {
  std::size_t frame = 0;
  std::int64_t stamp_ns = 0;
  std::string method;
  double los = 1;
  Protocol protocol = Protocol::GroundTruth;
  DepthMetrics metrics;
  double time_ms = 0;  ///< the method's complete() call
  std::size_t input_pixels = 0;
};

struct MethodSummary {
  std::string method, description;
  double los = 1;
  std::size_t frames = 0;
  DepthMetrics mean;                 ///< per image, averaged over images (the devkit's figure)
  DepthMetrics pooled;               ///< all pixels together
  std::vector<DepthMetrics> bins;    ///< mean per distance bin (frames without pixels in a bin are skipped)
  std::vector<DepthMetrics> gap_bins;  ///< mean per bin of distance to the nearest LiDAR input pixel
  double median_time_ms = 0;
};

/// Side-by-side images of one frame: input, and per method colourized depth and error map.
struct FramePanel {
  std::size_t frame = 0;
  cv::Mat input;                              ///< left image with the sparse input drawn on it
  std::map<std::string, cv::Mat> depth, error;  ///< by method name, CV_8UC3
};

class Evaluator {
 public:
  Evaluator(std::vector<std::unique_ptr<DepthMethod>> methods, EvalOptions options);

  /// Scores every method at every LoS on one frame.
  /// @throws std::invalid_argument when the frame has neither a scan nor a sparse depth image,
  ///         or its images do not match the calibration's size.
  void addFrame(const StereoLidarFrame& frame, const KittiStereoCalib& calib);

  std::vector<MethodSummary> summary() const;
  const std::vector<FrameRecord>& records() const { return records_; }
  const std::vector<FramePanel>& panels() const { return panels_; }
  const EvalOptions& options() const { return options_; }
  std::size_t frames() const { return frames_; }
  /// The protocols the frames were scored with ("ground_truth", "held_out_lidar", or both).
  std::vector<Protocol> protocols() const;

 private:
  struct Accumulators {
    DepthMetricsAccumulator all;
    std::vector<DepthMetricsAccumulator> bins, gap_bins;
    std::vector<double> times_ms;
  };
  std::vector<std::unique_ptr<DepthMethod>> methods_;
  EvalOptions options_;
  std::map<std::pair<std::string, double>, Accumulators> acc_;
  std::vector<FrameRecord> records_;
  std::vector<FramePanel> panels_;
  std::size_t frames_ = 0;
};

}  // namespace listereo::eval
