#pragma once
/// @file Stereo-only baseline: OpenCV's semi-global block matching (Hirschmüller 2008).

#include <opencv2/core.hpp>

#include "listereo/core/stereo_camera.h"

namespace listereo::eval {

/// Which of cv::StereoSGBM's modes aggregates the costs.
enum class SgbmMode {
  ThreeWay,  ///< MODE_SGBM_3WAY: 3 paths per pass, faster, about as accurate as the 5-path default
  FivePath,  ///< MODE_SGBM: 5 paths, one pass
  FullHH,    ///< MODE_HH: all 8 paths (Hirschmüller's full algorithm), the most memory
};

/// Parameters of cv::StereoSGBM; the defaults are the usual KITTI settings for colour input.
struct SgbmOptions {
  int num_disparities = 192;  ///< search range 0..191 [px] (multiple of 16), like the network's 192
  int block_size = 5;         ///< matching window [px], odd
  int p1_per_pixel = 8;       ///< P1 = p1_per_pixel * channels * block_size^2 (small disparity changes)
  int p2_per_pixel = 32;      ///< P2 = p2_per_pixel * channels * block_size^2 (large jumps)
  int uniqueness_ratio = 10;  ///< [%] margin the best cost must win by
  int speckle_window = 100;   ///< [px] speckle filter region size
  int speckle_range = 2;      ///< [px] disparity variation within a speckle region
  int disp12_max_diff = 1;    ///< [px] left-right consistency check
  SgbmMode mode = SgbmMode::ThreeWay;
  int pre_filter_cap = 0;     ///< clip of the x-derivative prefilter; 0 = OpenCV's default (15)
  /// [m] depth ceiling, as the network's d_max: sub-pixel disparities would otherwise become
  /// depths of hundreds of metres and dominate any RMSE
  double max_depth = 100.0;
};

/// The `sgbm_hh` configuration of #33: MODE_HH, 128 disparities, 5x5 blocks, P1 = 8*3*25, P2 = 32*3*25,
/// disp12MaxDiff 1, uniqueness 10 %, speckle 100 / 2, preFilterCap 63 (depth capped as the defaults).
SgbmOptions sgbmHhOptions();

struct StereoResult {
  cv::Mat disparity;  ///< CV_32FC1 [px], 0 = invalid (occluded, textureless, left border)
  cv::Mat depth;      ///< CV_32FC1 [m] = f*B / disparity, 0 = invalid
};

/// @param left, right rectified CV_8UC3 (or CV_8UC1) images of camera.size
StereoResult sgbmStereo(const cv::Mat& left, const cv::Mat& right, const StereoCamera& camera,
                        const SgbmOptions& options = {});

}  // namespace listereo::eval
