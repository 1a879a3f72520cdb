#include "listereo/eval/reliability.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "listereo/core/depth_tolerance.h"

namespace listereo::eval {

ReliabilityAccumulator::ReliabilityAccumulator(int bins) {
  if (bins < 1) throw std::invalid_argument("ReliabilityAccumulator: at least one bin");
  for (int k = 0; k < bins; ++k) {
    ReliabilityBin b;
    b.lower = static_cast<double>(k) / bins;
    b.upper = static_cast<double>(k + 1) / bins;
    bins_.push_back(b);
  }
}

void ReliabilityAccumulator::add(const cv::Mat& depth, const cv::Mat& target, const cv::Mat& confidence,
                                 const cv::Mat& no_surface) {
  if (depth.type() != CV_32FC1 || target.type() != CV_32FC1 || confidence.type() != CV_32FC1 ||
      target.size() != depth.size() || confidence.size() != depth.size() ||
      (!no_surface.empty() && (no_surface.type() != CV_8UC1 || no_surface.size() != depth.size())))
    throw std::invalid_argument("ReliabilityAccumulator: depth, target and confidence must be CV_32FC1 of one size "
                                "(and a no-surface mask CV_8UC1 of it)");
  const auto n = static_cast<int>(bins_.size());
  for (int r = 0; r < depth.rows; ++r) {
    const float *d = depth.ptr<float>(r), *t = target.ptr<float>(r), *c = confidence.ptr<float>(r);
    const uchar* sky = no_surface.empty() ? nullptr : no_surface.ptr<uchar>(r);
    for (int x = 0; x < depth.cols; ++x) {
      if (!(d[x] > 0 && std::isfinite(d[x]) && std::isfinite(c[x]))) continue;
      const bool surface = t[x] > 0 && std::isfinite(t[x]);
      if (!surface && !(sky && sky[x])) continue;
      ReliabilityBin& b = bins_[static_cast<std::size_t>(std::clamp(static_cast<int>(c[x] * n), 0, n - 1))];
      ++b.pixels;
      b.confidence_sum += c[x];
      if (!surface) {  // a depth where nothing is: wrong, and no error to square
        ++b.no_surface;
        continue;
      }
      b.within += withinTolerance(d[x], t[x]);
      b.squared_error_sum += static_cast<double>(d[x] - t[x]) * (d[x] - t[x]);
    }
  }
}

std::size_t ReliabilityAccumulator::pixels() const {
  std::size_t n = 0;
  for (const auto& b : bins_) n += b.pixels;
  return n;
}

std::vector<ThresholdRow> ReliabilityAccumulator::thresholds() const {
  const double nan = std::numeric_limits<double>::quiet_NaN(), all = static_cast<double>(pixels());
  std::size_t all_sky = 0;
  for (const auto& b : bins_) all_sky += b.no_surface;
  std::vector<ThresholdRow> rows;
  for (std::size_t k = 0; k < bins_.size(); ++k) {
    ThresholdRow row;
    row.threshold = bins_[k].lower;
    std::size_t within = 0, sky = 0;
    double squared = 0;
    for (std::size_t j = k; j < bins_.size(); ++j) {
      row.kept += bins_[j].pixels;
      sky += bins_[j].no_surface;
      within += bins_[j].within;
      squared += bins_[j].squared_error_sum;
    }
    row.kept_share = all > 0 ? static_cast<double>(row.kept) / all : nan;
    row.within_share = row.kept ? static_cast<double>(within) / static_cast<double>(row.kept) : nan;
    const std::size_t surface = row.kept - sky;
    row.rmse_mm = surface ? 1000.0 * std::sqrt(squared / static_cast<double>(surface)) : nan;
    row.no_surface_kept_share = all_sky ? static_cast<double>(sky) / static_cast<double>(all_sky) : nan;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace listereo::eval
