#pragma once
/// @file Whether a stereo pair is rectified, from its pixels: textured patches of the left image are
/// matched in the right one over a window of disparities and vertical offsets; in a rectified pair
/// the matches lie on the same row. The photometric loss warps along rows only, so a pair whose
/// rows are off by a few pixels teaches the network wrong disparities.

#include <cstddef>

#include <opencv2/core.hpp>

namespace listereo::data {

struct RowAlignment {
  std::size_t matches = 0;      ///< confident patch matches found
  double vertical_offset = 0;   ///< median (y_right - y_left) of those matches [px]
};

/// Matches up to 96 textured 15x15 patches of `left` in `right` (normalised SSD, disparities 0 to a
/// quarter of the width, vertical offsets up to +-8 px) and reports the median vertical offset.
/// @param left, right images of one size (any channel count; compared as grey)
RowAlignment measureRowAlignment(const cv::Mat& left, const cv::Mat& right);

}  // namespace listereo::data
