#include "listereo/data/sparsity.h"

#include <cmath>
#include <stdexcept>

#include "listereo/data/splitmix.h"

namespace listereo::data {
namespace {

void requireSparse(const cv::Mat& m, const char* what) {
  if (m.type() != CV_32FC1) throw std::invalid_argument(std::string(what) + ": expected CV_32FC1 depth [m]");
}

inline bool valid(float v) { return std::isfinite(v) && v > 0; }

}  // namespace

double pixelHash(std::uint64_t seed, int row, int col) {
  const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(row)) << 32) |
                            static_cast<std::uint32_t>(col);
  return (splitmix64(splitmix64(seed) ^ key) >> 11) * 0x1.0p-53;
}

cv::Mat subsampleSparse(const cv::Mat& sparse, double keep, std::uint64_t seed) {
  requireSparse(sparse, "subsampleSparse");
  if (!(keep >= 0 && keep <= 1)) throw std::invalid_argument("subsampleSparse: keep fraction must be in [0,1]");
  cv::Mat out = cv::Mat::zeros(sparse.size(), CV_32FC1);
  for (int r = 0; r < sparse.rows; ++r)
    for (int c = 0; c < sparse.cols; ++c) {
      const float v = sparse.at<float>(r, c);
      if (valid(v) && pixelHash(seed, r, c) < keep) out.at<float>(r, c) = v;
    }
  return out;
}

HeldOutSplit holdOutSparse(const cv::Mat& sparse, double held_fraction, std::uint64_t seed) {
  requireSparse(sparse, "holdOutSparse");
  if (!(held_fraction > 0 && held_fraction < 1)) throw std::invalid_argument("holdOutSparse: fraction must be in (0,1)");
  HeldOutSplit s{cv::Mat::zeros(sparse.size(), CV_32FC1), cv::Mat::zeros(sparse.size(), CV_32FC1)};
  for (int r = 0; r < sparse.rows; ++r)
    for (int c = 0; c < sparse.cols; ++c) {
      const float v = sparse.at<float>(r, c);
      if (!valid(v)) continue;
      (pixelHash(seed, r, c) < held_fraction ? s.target : s.input).at<float>(r, c) = v;
    }
  return s;
}

}  // namespace listereo::data
