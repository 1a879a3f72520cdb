#pragma once
/// @file Training samples from folders of real rectified stereo pairs without LiDAR or ground truth
/// (data/stereo_pair_folder.h): the second source of a mixed run (real_pairs, real_pair_share).
/// They give the photometric and smoothness terms only; they are never validated. Each folder is
/// decoded once into the decoded-sample cache, keyed by its calibration and every image file.

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "listereo/data/sample_set.h"
#include "listereo/data/stereo_pair_folder.h"
#include "listereo/train/train_config.h"

namespace listereo::train {

struct RealPairSamples {
  data::SampleSet samples;
  std::string description;  ///< "real pairs: kitti2015 (1 pair), karlsruhe (4 pairs)"
};

/// The cache key of one folder: its calibration, the identity of every image and the crop the
/// pairs were checked against (a new crop_width / crop_height checks them again).
std::string realPairCacheKey(const data::StereoPairFolder& folder, const cv::Size& crop);

/// Opens (or builds) the cache of each entry of config.real_pairs in config.cacheFolder(). The rows
/// of the first, middle and last pair of each folder are checked (one rig per folder).
/// @param stop_requested polled per pair while a folder is decoded: true aborts with an exception
/// @throws std::invalid_argument naming the file (data/stereo_pair_folder.h), or a pair smaller
///         than the crop (crop_width x crop_height)
RealPairSamples loadRealPairSamples(const TrainConfig& config, std::ostream& out,
                                    const std::function<bool()>& stop_requested);

}  // namespace listereo::train
