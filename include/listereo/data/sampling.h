#pragma once
/// @file How a stored sample becomes one training input: a random crop from the bottom of the
/// image (the paper's 256x1024; the sky at the top has no LiDAR returns) and level-of-sparsity
/// (LoS) subsampling of the LiDAR input. Randomness comes from one per-sample seed
/// (epoch_order.h: mixSeed), so a resumed run draws the same crops and pixels.

#include <cstdint>

#include <opencv2/core.hpp>

#include "listereo/data/training_sample.h"

namespace listereo::data {

struct SamplingOptions {
  cv::Size crop{1024, 256};  ///< width x height [px]; 0x0 = the whole image (all samples one size)
  double los = 1.0;          ///< fraction of the valid sparse pixels kept, in [0, 1] (1 = all)
  bool target_full_scan = false;  ///< the sample's sparse_target keeps the returns LoS dropped from its input
  double held_out_fraction = 0;   ///< withheld from input and target (holdOutSparse, sparsity.h); 0 = none
  std::uint64_t held_out_seed = 20181001;
};

/// A crop window of `crop` size whose bottom edge is the image's bottom edge, at a column drawn
/// uniformly from `seed`. A zero crop size means the whole image.
/// @throws std::invalid_argument when the crop is larger than the image (the message gives both).
cv::Rect randomBottomCrop(const cv::Size& image, const cv::Size& crop, std::uint64_t seed);

/// The sample restricted to `window` (views into the same pixels, nothing is copied).
TrainingSample cropSample(const TrainingSample& sample, const cv::Rect& window);

/// Held-out pixels removed (on the whole image: the split hashes full-image coordinates), crop,
/// then LoS subsampling with subsampleSparse (sparsity.h; pixel hash from `seed`); the images stay
/// views of `stored`, the sparse map is a new image when los < 1 or pixels are held out.
TrainingSample prepareTrainingInput(const TrainingSample& stored, const SamplingOptions& options,
                                    std::uint64_t seed);

}  // namespace listereo::data
