#pragma once
/// @file KITTI depth-completion metrics (devkit definitions) and stereo disparity metrics.
///
/// Depth metrics are taken over pixels with a ground truth > 0. A prediction that is not a
/// finite positive number counts as a miss: its depth error is the full ground truth (as if it
/// predicted 0 m) and its inverse-depth error is 1/gt (as if it predicted infinitely far). So
/// sparse methods are not rewarded for abstaining; `coverage` says how often they did.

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
struct DepthRange {
  float min = 0.f;
  float max = std::numeric_limits<float>::infinity();
};

/// Metrics of one image. @param pred, gt CV_32FC1 [m] of the same size; gt 0 or NaN = no ground truth.
DepthMetrics computeDepthMetrics(const cv::Mat& pred, const cv::Mat& gt, DepthRange range = {});

/// Collects images; mean() is the devkit's figure (per image, then averaged over images),
/// pooled() treats all pixels of all images as one set.
class DepthMetricsAccumulator {
 public:
  explicit DepthMetricsAccumulator(DepthRange range = {}) : range_(range) {}
  /// Adds one image; images without ground truth are skipped (returns false).
  bool add(const cv::Mat& pred, const cv::Mat& gt);
  DepthMetrics mean() const;
  DepthMetrics pooled() const;
  std::size_t images() const { return images_; }

 private:
  struct Sums {
    double sq = 0, abs = 0, sum = 0, isq = 0, iabs = 0, rel = 0, delta1 = 0, valid = 0, n = 0;
  };
  static Sums sums(const cv::Mat& pred, const cv::Mat& gt, DepthRange range);
  static DepthMetrics fromSums(const Sums& s);
  DepthMetrics per_image_sum_;
  Sums pooled_;
  std::size_t images_ = 0;
  DepthRange range_;
  friend DepthMetrics computeDepthMetrics(const cv::Mat&, const cv::Mat&, DepthRange);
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
