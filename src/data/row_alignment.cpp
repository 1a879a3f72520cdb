#include "listereo/data/row_alignment.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace listereo::data {
namespace {

constexpr int kHalf = 7;           // 15x15 patches
constexpr int kMaxVertical = 8;    // [px] searched above and below the row
constexpr double kMinStdDev = 6;   // grey levels: flatter patches match anywhere
constexpr double kMaxCost = 0.05;  // normalised SSD of a confident match

cv::Mat grey(const cv::Mat& m) {
  if (m.channels() == 1) return m;
  cv::Mat g;
  cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  return g;
}

}  // namespace

RowAlignment measureRowAlignment(const cv::Mat& left_image, const cv::Mat& right_image) {
  const cv::Mat left = grey(left_image), right = grey(right_image);
  const int w = left.cols, h = left.rows;
  const int max_disparity = w / 4;
  const int margin = kHalf + kMaxVertical;
  std::vector<double> offsets;
  if (right.size() != left.size() || h < 2 * margin + 1 || w < 2 * kHalf + 1) return {};
  for (int gy = 0; gy < 8; ++gy) {
    const int y = margin + (h - 2 * margin - 1) * (2 * gy + 1) / 16;
    for (int gx = 0; gx < 12; ++gx) {
      // Left pixel x is at x - d in the right image: patches need room for the disparities on their left.
      const int x = kHalf + max_disparity / 2 + (w - 2 * kHalf - max_disparity / 2 - 1) * (2 * gx + 1) / 24;
      const cv::Mat patch = left(cv::Rect(x - kHalf, y - kHalf, 2 * kHalf + 1, 2 * kHalf + 1));
      cv::Scalar mean, stddev;
      cv::meanStdDev(patch, mean, stddev);
      if (stddev[0] < kMinStdDev) continue;
      const int x0 = std::max(0, x - kHalf - max_disparity), x1 = std::min(w, x + kHalf + 1 + 2);
      const cv::Rect window(x0, y - margin, x1 - x0, 2 * margin + 1);
      cv::Mat cost;
      cv::matchTemplate(right(window), patch, cost, cv::TM_SQDIFF_NORMED);
      double best;
      cv::Point at;
      cv::minMaxLoc(cost, &best, nullptr, &at, nullptr);
      if (best <= kMaxCost) offsets.push_back(at.y - kMaxVertical);
    }
  }
  RowAlignment r;
  r.matches = offsets.size();
  if (offsets.empty()) return r;
  std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
  r.vertical_offset = offsets[offsets.size() / 2];
  return r;
}

}  // namespace listereo::data
