#include "listereo/eval/baselines/classical_fusion.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace listereo::eval {
namespace {

void requireDepths(const cv::Mat& sgbm, const cv::Mat& ip_basic, const char* what) {
  if (sgbm.type() != CV_32FC1 || ip_basic.type() != CV_32FC1 || sgbm.size() != ip_basic.size())
    throw std::invalid_argument(std::string(what) + ": SGBM and IP-Basic depths must be CV_32FC1 of one size");
}

// IP-Basic's depth, SGBM's where `take_sgbm` (CV_8UC1) is set.
cv::Mat choose(const cv::Mat& sgbm, const cv::Mat& ip_basic, const cv::Mat& take_sgbm) {
  cv::Mat out = ip_basic.clone();
  sgbm.copyTo(out, take_sgbm);
  return out;
}

}  // namespace

cv::Mat fusionRange(const cv::Mat& sgbm, const cv::Mat& ip_basic, const FusionRangeOptions& o) {
  requireDepths(sgbm, ip_basic, "fusionRange");
  return choose(sgbm, ip_basic, (sgbm > 0) & (ip_basic > o.far_m));
}

cv::Mat fusionDisagree(const cv::Mat& sgbm, const cv::Mat& ip_basic, const cv::Mat& sparse,
                       const FusionDisagreeOptions& o) {
  requireDepths(sgbm, ip_basic, "fusionDisagree");
  if (sparse.type() != CV_32FC1 || sparse.size() != sgbm.size())
    throw std::invalid_argument("fusionDisagree: the sparse input must be CV_32FC1 of the depths' size");
  cv::Mat gap_px;  // exact Euclidean distance [px] to the nearest return; no return at all: every pixel is far
  cv::distanceTransform(~(sparse > 0), gap_px, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  cv::Mat difference;
  cv::absdiff(sgbm, ip_basic, difference);
  const cv::Mat disagree = difference > o.disagreement * ip_basic;
  return choose(sgbm, ip_basic, (sgbm > 0) & (gap_px > o.min_gap_px) & disagree);
}

}  // namespace listereo::eval
