#pragma once
/// @file The confidence's reliability diagram (#34): scored pixels binned by the published confidence, against
/// the observed share whose depth is right, |error| < max(1 m, 5 % of the target) (core/depth_tolerance.h); and
/// per threshold, the share of the pixels kept (confidence >= it, as the node's min_confidence) and their RMSE.
/// No-surface pixels (sky, where a frame marks them) that get a depth count as wrong, as in the validity head's
/// label (net/validity_loss.h), with no error in the RMSE. A calibrated confidence has, in every bin, an observed
/// share equal to its mean confidence.

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

namespace listereo::eval {

struct ReliabilityBin {
  double lower = 0, upper = 0;   ///< confidence in [lower, upper) (the last bin includes 1)
  std::size_t pixels = 0;        ///< scored and no-surface pixels the method gave a depth, with a confidence in the bin
  std::size_t no_surface = 0;    ///< of them, no-surface pixels (always wrong)
  std::size_t within = 0;        ///< of them, right within the tolerance
  double confidence_sum = 0;     ///< sum of their confidences (mean = confidence_sum / pixels)
  double squared_error_sum = 0;  ///< [m^2] over the scored (surface) pixels
};

/// One threshold of the diagram: what a planner keeps with min_confidence = threshold.
struct ThresholdRow {
  double threshold = 0;
  std::size_t kept = 0;          ///< pixels with a confidence >= threshold (surface and no-surface)
  double kept_share = 0;         ///< kept / every pixel with a depth that the bins hold
  double within_share = 0;       ///< of the kept, the share within the tolerance (NaN when none is kept)
  double rmse_mm = 0;            ///< of the kept surface pixels, pooled (NaN when none is kept)
  double no_surface_kept_share = 0;  ///< of the no-surface pixels given a depth, the share kept (NaN: none)
};

class ReliabilityAccumulator {
 public:
  /// @param bins equal confidence bins over [0, 1]; the thresholds are their lower edges
  explicit ReliabilityAccumulator(int bins = 10);

  /// @param depth CV_32FC1 [m] as the method gives it (NaN, +Inf, 0: no depth, not scored here)
  /// @param target CV_32FC1 [m], > 0 and finite where scored;  @param confidence CV_32FC1 of the same size
  /// @param no_surface CV_8UC1, non-zero where the frame knows there is no surface; empty: none
  void add(const cv::Mat& depth, const cv::Mat& target, const cv::Mat& confidence, const cv::Mat& no_surface = {});

  const std::vector<ReliabilityBin>& bins() const { return bins_; }
  /// A row per lower bin edge (0, 0.1, ..., 0.9 with 10 bins), from the bins (exact: the thresholds are edges).
  std::vector<ThresholdRow> thresholds() const;
  std::size_t pixels() const;

 private:
  std::vector<ReliabilityBin> bins_;
};

}  // namespace listereo::eval
