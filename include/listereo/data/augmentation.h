#pragma once
/// @file Training-time augmentation of a prepared sample (after crop and LoS, before the batch):
/// the stereo flip, the LiDAR pattern and the photometric changes, each off by default
/// (config/train.yaml, aug_* keys). A function of (options, seed) only, so a resumed run and every
/// rank draw the same changes.

#include <cstdint>

#include "listereo/data/image_augmentation.h"
#include "listereo/data/lidar_augmentation.h"
#include "listereo/data/stereo_flip.h"
#include "listereo/data/training_sample.h"

namespace listereo::data {

struct Augmentation {
  double flip = 0;  ///< probability of flipStereo per sample; 0 = off
  LidarAugmentation lidar;
  ImageAugmentation image;

  bool enabled() const { return flip > 0 || lidar.enabled() || image.enabled(); }
  /// @throws std::invalid_argument naming the bad setting
  void validate() const;
};

/// Flip (with probability `flip`), then the LiDAR pattern, then the images.
/// @param target_full_scan as SamplingOptions::target_full_scan (depth_target: scan)
TrainingSample augmentSample(const TrainingSample& sample, const Augmentation& options, std::uint64_t seed,
                             bool target_full_scan);

}  // namespace listereo::data
