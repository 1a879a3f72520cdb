#pragma once
/// @file KITTI depth-completion metrics (devkit definitions) and stereo disparity metrics.
///
/// Depth metrics are taken over pixels with a ground truth > 0. A prediction that is not a
/// finite positive number is invalid; how it is scored is the MissPolicy:
/// - kDevkitFill (the default, the KITTI devkit's and the leaderboard's): the prediction is filled
///   with interpolateBackground first and every pixel with ground truth is scored;
/// - kAsError: an invalid prediction is a miss, its depth error is the full ground truth (as if it
///   predicted 0 m) and its inverse-depth error 1/gt (as if infinitely far).
/// `coverage` is the fraction of scored pixels with a valid prediction before any fill, under both.

#include <cstddef>
#include <limits>

#include <opencv2/core.hpp>

namespace listereo {

struct DepthMetrics {
  double rmse_mm = 0;    ///< root mean squared error [mm]
  double mae_mm = 0;     ///< mean absolute error [mm]
  double bias_mm = 0;    ///< mean signed error, prediction - ground truth [mm]: < 0 too near, > 0 too far
  double irmse_km = 0;   ///< RMSE of inverse depth [1/km]
  double imae_km = 0;    ///< MAE of inverse depth [1/km]
  double abs_rel = 0;    ///< mean |pred - gt| / gt
  double delta1 = 0;     ///< fraction of pixels with max(pred/gt, gt/pred) < 1.25
  double coverage = 0;   ///< fraction of evaluated pixels with a valid prediction
  std::size_t pixels = 0;  ///< pixels with ground truth
};

/// Which ground-truth pixels are scored: gt in [min, max) [m], e.g. the distance bins
/// 0-10, 10-20, 20-40, 40-80 m. The default scores every pixel with gt > 0.
/// How an invalid prediction is scored (see the file comment).
enum class MissPolicy { kDevkitFill, kAsError };
const char* missPolicyName(MissPolicy p);

struct DepthRange {
  float min = 0.f;
  float max = std::numeric_limits<float>::infinity();
};

/// Metrics of one image. @param pred, gt CV_32FC1 [m] of the same size; gt 0 or NaN = no ground truth.
DepthMetrics computeDepthMetrics(const cv::Mat& pred, const cv::Mat& gt, DepthRange range = {},
                                 MissPolicy policy = MissPolicy::kDevkitFill);

/// Collects images; mean() is the devkit's figure (per image, then averaged over images),
/// pooled() treats all pixels of all images as one set.
class DepthMetricsAccumulator {
 public:
  explicit DepthMetricsAccumulator(DepthRange range = {}, MissPolicy policy = MissPolicy::kDevkitFill)
      : range_(range), policy_(policy) {}
  /// Adds one image; images without ground truth are skipped (returns false). `filled`, when given
  /// under kDevkitFill, is interpolateBackground(pred) computed once by a caller scoring one
  /// prediction in several accumulators.
  bool add(const cv::Mat& pred, const cv::Mat& gt, const cv::Mat& filled = cv::Mat());
  DepthMetrics mean() const;
  DepthMetrics pooled() const;
  /// The metrics of the image added last (pixels = 0 when it had no ground truth in range).
  const DepthMetrics& last() const { return last_; }
  std::size_t images() const { return images_; }

 private:
  struct Sums {
    double sq = 0, abs = 0, sum = 0, isq = 0, iabs = 0, rel = 0, delta1 = 0, valid = 0, n = 0;
  };
  /// @param scored what the errors are taken of (pred, or its fill); coverage counts `pred`.
  static Sums sums(const cv::Mat& pred, const cv::Mat& scored, const cv::Mat& gt, DepthRange range);
  static DepthMetrics fromSums(const Sums& s);
  DepthMetrics per_image_sum_, last_;
  Sums pooled_;
  std::size_t images_ = 0;
  DepthRange range_;
  MissPolicy policy_;
  friend DepthMetrics computeDepthMetrics(const cv::Mat&, const cv::Mat&, DepthRange, MissPolicy);
};

/// KITTI 2015 stereo metrics over pixels with a ground-truth disparity > 0.
struct DisparityMetrics {
  double d1_all = 0;  ///< fraction of outliers: |d - gt| > 3 px and > 5 % of gt
  double epe = 0;     ///< mean end-point error |d - gt| [px]
  double coverage = 0;
  std::size_t pixels = 0;
};

/// @param pred, gt CV_32FC1 [px]; an invalid prediction (not finite or <= 0) counts as d = 0.
DisparityMetrics computeDisparityMetrics(const cv::Mat& pred, const cv::Mat& gt);

}  // namespace listereo
