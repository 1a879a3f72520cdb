#include "listereo/core/metrics.h"

#include "listereo/core/interpolate_background.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace listereo {
namespace {

void requirePair(const cv::Mat& pred, const cv::Mat& gt, const char* what) {
  if (pred.type() != CV_32FC1 || gt.type() != CV_32FC1)
    throw std::invalid_argument(std::string(what) + ": prediction and ground truth must be CV_32FC1");
  if (pred.size() != gt.size())
    throw std::invalid_argument(std::string(what) + ": prediction is " + std::to_string(pred.cols) + "x" +
                                std::to_string(pred.rows) + " but ground truth is " + std::to_string(gt.cols) +
                                "x" + std::to_string(gt.rows));
}

inline bool valid(float v) { return std::isfinite(v) && v > 0; }

}  // namespace

const char* missPolicyName(MissPolicy p) { return p == MissPolicy::kDevkitFill ? "devkit_fill" : "miss_as_error"; }

DepthMetricsAccumulator::Sums DepthMetricsAccumulator::sums(const cv::Mat& pred, const cv::Mat& scored,
                                                            const cv::Mat& gt, DepthRange range) {
  requirePair(pred, gt, "depth metrics");
  requirePair(scored, gt, "depth metrics");
  Sums s;
  for (int r = 0; r < gt.rows; ++r) {
    const float* g = gt.ptr<float>(r);
    const float* p = scored.ptr<float>(r);
    const float* raw = pred.ptr<float>(r);
    for (int c = 0; c < gt.cols; ++c) {
      if (!valid(g[c]) || g[c] < range.min || g[c] >= range.max) continue;
      const double gm = g[c];
      const bool ok = valid(p[c]);
      const double pm = ok ? p[c] : 0.0;
      const double err_mm = 1000.0 * (pm - gm);
      // inverse depth [1/km] = 1000 / depth [m]
      const double ierr = (ok ? 1000.0 / pm : 0.0) - 1000.0 / gm;
      s.sq += err_mm * err_mm;
      s.abs += std::abs(err_mm);
      s.sum += err_mm;
      s.isq += ierr * ierr;
      s.iabs += std::abs(ierr);
      s.rel += std::abs(pm - gm) / gm;
      if (ok && std::max(pm / gm, gm / pm) < 1.25) s.delta1 += 1;
      if (valid(raw[c])) s.valid += 1;
      s.n += 1;
    }
  }
  return s;
}

DepthMetrics DepthMetricsAccumulator::fromSums(const Sums& s) {
  DepthMetrics m;
  m.pixels = static_cast<std::size_t>(s.n);
  if (s.n == 0) return m;
  m.rmse_mm = std::sqrt(s.sq / s.n);
  m.mae_mm = s.abs / s.n;
  m.bias_mm = s.sum / s.n;
  m.irmse_km = std::sqrt(s.isq / s.n);
  m.imae_km = s.iabs / s.n;
  m.abs_rel = s.rel / s.n;
  m.delta1 = s.delta1 / s.n;
  m.coverage = s.valid / s.n;
  return m;
}

DepthMetrics computeDepthMetrics(const cv::Mat& pred, const cv::Mat& gt, DepthRange range, MissPolicy policy) {
  requirePair(pred, gt, "depth metrics");
  const cv::Mat scored = policy == MissPolicy::kDevkitFill ? interpolateBackground(pred) : pred;
  return DepthMetricsAccumulator::fromSums(DepthMetricsAccumulator::sums(pred, scored, gt, range));
}

bool DepthMetricsAccumulator::add(const cv::Mat& pred, const cv::Mat& gt, const cv::Mat& filled) {
  requirePair(pred, gt, "depth metrics");
  cv::Mat scored = pred;
  if (policy_ == MissPolicy::kDevkitFill) scored = filled.empty() ? interpolateBackground(pred) : filled;
  const Sums s = sums(pred, scored, gt, range_);
  last_ = fromSums(s);
  if (s.n == 0) return false;
  const DepthMetrics& m = last_;
  per_image_sum_.rmse_mm += m.rmse_mm;
  per_image_sum_.mae_mm += m.mae_mm;
  per_image_sum_.bias_mm += m.bias_mm;
  per_image_sum_.irmse_km += m.irmse_km;
  per_image_sum_.imae_km += m.imae_km;
  per_image_sum_.abs_rel += m.abs_rel;
  per_image_sum_.delta1 += m.delta1;
  per_image_sum_.coverage += m.coverage;
  per_image_sum_.pixels += m.pixels;
  pooled_.sq += s.sq, pooled_.abs += s.abs, pooled_.sum += s.sum, pooled_.isq += s.isq, pooled_.iabs += s.iabs;
  pooled_.rel += s.rel, pooled_.delta1 += s.delta1, pooled_.valid += s.valid, pooled_.n += s.n;
  ++images_;
  return true;
}

DepthMetrics DepthMetricsAccumulator::mean() const {
  DepthMetrics m = per_image_sum_;
  if (images_ == 0) return m;
  const double k = 1.0 / images_;
  m.rmse_mm *= k, m.mae_mm *= k, m.bias_mm *= k, m.irmse_km *= k, m.imae_km *= k;
  m.abs_rel *= k, m.delta1 *= k, m.coverage *= k;
  return m;  // pixels stays the total
}

DepthMetrics DepthMetricsAccumulator::pooled() const { return fromSums(pooled_); }

DisparityMetrics computeDisparityMetrics(const cv::Mat& pred, const cv::Mat& gt) {
  requirePair(pred, gt, "disparity metrics");
  double outliers = 0, epe = 0, n = 0, covered = 0;
  for (int r = 0; r < gt.rows; ++r) {
    const float* g = gt.ptr<float>(r);
    const float* p = pred.ptr<float>(r);
    for (int c = 0; c < gt.cols; ++c) {
      if (!valid(g[c])) continue;
      const bool ok = valid(p[c]);
      const double e = std::abs((ok ? p[c] : 0.0) - g[c]);
      if (e > 3.0 && e > 0.05 * g[c]) outliers += 1;
      epe += e;
      covered += ok;
      n += 1;
    }
  }
  DisparityMetrics m;
  m.pixels = static_cast<std::size_t>(n);
  if (n > 0) m.d1_all = outliers / n, m.epe = epe / n, m.coverage = covered / n;
  return m;
}

}  // namespace listereo
