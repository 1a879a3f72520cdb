#include "listereo/core/scan_coverage.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace listereo {

ScanTop scanTop(const cv::Mat& sparse, int window) {
  if (sparse.type() != CV_32FC1) throw std::invalid_argument("scanTop: expected CV_32FC1 depth [m]");
  if (window < 0) throw std::invalid_argument("scanTop: window must be >= 0 px");
  const int cols = sparse.cols;
  // The two highest returns of each column alone, found from the bottom up.
  std::vector<int> first(cols, INT_MAX), second(cols, INT_MAX);
  for (int r = sparse.rows - 1; r >= 0; --r) {
    const float* s = sparse.ptr<float>(r);
    for (int c = 0; c < cols; ++c)
      if (std::isfinite(s[c]) && s[c] > 0) {
        second[c] = first[c];
        first[c] = r;
      }
  }
  ScanTop out;
  std::vector<int> gaps;
  for (int c = 0; c < cols; ++c)
    if (second[c] != INT_MAX) gaps.push_back(second[c] - first[c]);
  if (!gaps.empty()) {  // the lower quartile: where a ring misses a column (sky, sparse azimuth) the gap is wider
    std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 4, gaps.end());
    out.ring_spacing = gaps[gaps.size() / 4];
  }

  std::vector<int>& top = out.rows;
  top.assign(cols, INT_MAX);
  for (int c = 0; c < cols; ++c)
    for (int k = std::max(0, c - window); k <= std::min(cols - 1, c + window); ++k) top[c] = std::min(top[c], first[k]);

  // Columns with no return in their window: the straight line between the nearest bounded columns.
  std::vector<int> bounded;
  for (int c = 0; c < cols; ++c)
    if (top[c] != INT_MAX) bounded.push_back(c);
  if (bounded.empty()) return {};
  for (int c = 0; c < bounded.front(); ++c) top[c] = top[bounded.front()];
  for (int c = bounded.back() + 1; c < cols; ++c) top[c] = top[bounded.back()];
  for (std::size_t i = 1; i < bounded.size(); ++i) {
    const int a = bounded[i - 1], b = bounded[i];
    for (int c = a + 1; c < b; ++c)
      top[c] = static_cast<int>(std::lround(top[a] + static_cast<double>(top[b] - top[a]) * (c - a) / (b - a)));
  }
  return out;
}

cv::Mat aboveScanMask(const cv::Mat& sparse, const AboveScanMaskOptions& options) {
  if (options.margin < 0) throw std::invalid_argument("aboveScanMask: margin must be >= 0 px");
  cv::Mat mask = cv::Mat::zeros(sparse.size(), CV_8UC1);
  if (!options.enabled) return mask;
  const ScanTop top = scanTop(sparse, options.window);
  if (top.rows.empty()) return mask;
  const int kept = top.ring_spacing / 2 + options.margin;  // [px] rows above the highest return still covered
  for (int c = 0; c < sparse.cols; ++c)
    for (int r = 0; r < std::min(sparse.rows, top.rows[c] - kept); ++r) mask.at<std::uint8_t>(r, c) = 255;
  return mask;
}

}  // namespace listereo
