#include "listereo/core/lidar_anchoring.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace listereo {
namespace {

// Gaussian blur of `image` at `sigma` [px]; wide kernels run on a 4x smaller image (same result
// within the interpolation, a sixteenth of the work).
cv::Mat blurAt(const cv::Mat& image, double sigma) {
  cv::Mat out;
  if (sigma < 8) {
    cv::GaussianBlur(image, out, cv::Size(0, 0), sigma, sigma, cv::BORDER_CONSTANT);
    return out;
  }
  cv::Mat small;
  cv::resize(image, small, cv::Size((image.cols + 3) / 4, (image.rows + 3) / 4), 0, 0, cv::INTER_AREA);
  cv::GaussianBlur(small, small, cv::Size(0, 0), sigma / 4, sigma / 4, cv::BORDER_CONSTANT);
  cv::resize(small, out, image.size(), 0, 0, cv::INTER_LINEAR);
  return out;
}

}  // namespace

cv::Mat anchorToLidar(const cv::Mat& predicted, const cv::Mat& sparse, const LidarAnchoringOptions& options) {
  if (predicted.type() != CV_32FC1 || sparse.type() != CV_32FC1 || predicted.size() != sparse.size())
    throw std::invalid_argument("anchorToLidar: predicted and sparse depth must be CV_32FC1 of one size");
  cv::Mat out = predicted.clone();
  if (!options.enabled) return out;

  // Log-ratio at the returns where both depths are valid and the ratio is a plausible bias.
  cv::Mat ratio_sum = cv::Mat::zeros(predicted.size(), CV_32FC1), count = cv::Mat::zeros(predicted.size(), CV_32FC1);
  int samples = 0;
  for (int r = 0; r < predicted.rows; ++r) {
    const float* p = predicted.ptr<float>(r);
    const float* s = sparse.ptr<float>(r);
    float* num = ratio_sum.ptr<float>(r);
    float* den = count.ptr<float>(r);
    for (int c = 0; c < predicted.cols; ++c) {
      if (!(s[c] > 0.f && std::isfinite(s[c]) && p[c] > 0.f && std::isfinite(p[c]))) continue;
      const float log_ratio = std::log(s[c] / p[c]);
      if (std::abs(log_ratio) > options.max_log_ratio) continue;
      num[c] = log_ratio;
      den[c] = 1.f;
      ++samples;
    }
  }
  if (samples == 0) return out;

  // Normalised convolution: near returns dominate where they exist, the far scale fills gaps
  // between scan lines and columns, and the prior weight fades the correction out beyond both.
  const auto w_far = static_cast<float>(options.far_weight);
  const cv::Mat num = blurAt(ratio_sum, options.sigma_near) + w_far * blurAt(ratio_sum, options.sigma_far);
  const cv::Mat den = blurAt(count, options.sigma_near) + w_far * blurAt(count, options.sigma_far) +
                      static_cast<float>(options.prior_weight);
  for (int r = 0; r < out.rows; ++r) {
    float* o = out.ptr<float>(r);
    const float* n = num.ptr<float>(r);
    const float* d = den.ptr<float>(r);
    for (int c = 0; c < out.cols; ++c)
      if (o[c] > 0.f && std::isfinite(o[c])) o[c] *= std::exp(n[c] / d[c]);
  }
  return out;
}

}  // namespace listereo
