#pragma once
/// @file The two classical stereo + LiDAR fusions of #33: per pixel, SGBM's depth or IP-Basic's, by a
/// fixed rule. They are what a user assembles from the classical parts in an afternoon, so a learned
/// fusion has to beat them, not only each sensor alone.

#include <opencv2/core.hpp>

namespace listereo::eval {

struct FusionRangeOptions {
  float far_m = 30.f;  ///< [m] IP-Basic beyond this: its fills pull far pixels onto nearer returns
};

/// `fusion_range`: SGBM's depth where SGBM is valid (> 0) and IP-Basic's depth is beyond far_m, IP-Basic's
/// elsewhere. @param sgbm, ip_basic CV_32FC1 [m] of one size, 0 = no depth
cv::Mat fusionRange(const cv::Mat& sgbm, const cv::Mat& ip_basic, const FusionRangeOptions& options = {});

struct FusionDisagreeOptions {
  float min_gap_px = 2.f;        ///< [px] SGBM only farther than this from the nearest input return
  float disagreement = 0.15f;    ///< |SGBM - IP-Basic| above this fraction of IP-Basic's depth
};

/// `fusion_disagree`: SGBM's depth where SGBM is valid, the pixel is more than min_gap_px (Euclidean) from
/// the nearest return of `sparse`, and |SGBM - IP-Basic| > disagreement * IP-Basic; IP-Basic's elsewhere.
/// @param sgbm, ip_basic, sparse CV_32FC1 [m] of one size, 0 = none (sparse: the methods' LiDAR input)
cv::Mat fusionDisagree(const cv::Mat& sgbm, const cv::Mat& ip_basic, const cv::Mat& sparse,
                       const FusionDisagreeOptions& options = {});

}  // namespace listereo::eval
