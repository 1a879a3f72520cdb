#pragma once
/// @file The node's `min_confidence` (#34): a pixel whose published confidence is below it gets no depth
/// (NaN, REP 118's "unknown"), so no disparity and no point either. listereo_eval's `listereo` method applies
/// the same function, so its figures are the node's.

#include <cstddef>

#include <opencv2/core.hpp>

namespace listereo {

/// The node's default min_confidence, with a validity head: the smallest threshold that left at most 1 % of the
/// sky of validation street 999 with a depth below 30 m (docs/training.md, "The validity head").
constexpr double kDefaultMinConfidence = 0.10;
/// The node's default mask_above_scan_min_confidence: the smallest threshold above the top ring that left at most
/// 100 unsupported points above the lens on every frame of validation drive 0023 (the acceptance bounds a frame,
/// not a mean; docs/training.md).
constexpr double kDefaultAboveScanMinConfidence = 0.80;

/// CV_8UC1, 255 where `confidence` (CV_32FC1) is below `min_confidence` (NaN confidence counts as below);
/// all 0 for min_confidence <= 0 (off).
cv::Mat belowConfidence(const cv::Mat& confidence, double min_confidence);

/// A stricter threshold within a region: above the LiDAR's top ring only the stereo constrains the network
/// (AboveScanMaskOptions::min_confidence).
struct RegionThreshold {
  cv::Mat region;             ///< CV_8UC1 of the confidence's size, non-zero inside; empty = none
  double min_confidence = 0;  ///< applies inside `region` where larger than the threshold everywhere
};

/// Sets `depth` (and `disparity`, when given) to NaN where belowConfidence(), and inside `stricter.region` where
/// the confidence is below `stricter.min_confidence`; the confidence stays as it is.
/// @return the number of pixels blanked
/// @throws std::invalid_argument when the maps are not CV_32FC1 (the region CV_8UC1) of the confidence's size
std::size_t blankBelowConfidence(const cv::Mat& confidence, double min_confidence, cv::Mat& depth,
                                 cv::Mat* disparity = nullptr, const RegionThreshold& stricter = {});

}  // namespace listereo
