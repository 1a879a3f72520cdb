#pragma once
/// @file Photometric augmentation of a training pair: brightness, contrast, gamma, colour balance,
/// noise and blur, drawn per sample, with small independent differences between the left and the
/// right image (as two real cameras' exposures and white balances differ), so that the network
/// does not learn one camera's (or the generator's) look. Geometry is untouched.

#include <cstdint>

#include <opencv2/core.hpp>

#include "listereo/data/training_sample.h"

namespace listereo::data {

/// Ranges of the random changes, on [0, 1] intensities; 0 switches a change off.
struct ImageAugmentation {
  double brightness = 0;  ///< added offset, uniform in +-this
  double contrast = 0;    ///< factor about mid-grey, uniform in [1 - this, 1 + this]
  double gamma = 0;       ///< exponent, uniform in [1 - this, 1 + this]
  double colour = 0;      ///< per-channel gain, uniform in [1 - this, 1 + this]
  double noise = 0;       ///< Gaussian noise of a standard deviation uniform in [0, this]
  double blur = 0;        ///< Gaussian blur of a sigma uniform in [0, this] [px] (below 0.3 px: none)
  /// How much the right image's changes differ from the left's: each of its values is
  /// (1 - this) * left's + this * an independent draw. 0 = the same change on both, 1 = independent.
  double stereo_difference = 0;

  bool enabled() const { return brightness > 0 || contrast > 0 || gamma > 0 || colour > 0 || noise > 0 || blur > 0; }
  /// @throws std::invalid_argument naming the bad setting
  void validate() const;
};

/// The sample with new (augmented) left and right images; everything else shared with `sample`.
TrainingSample augmentImages(const TrainingSample& sample, const ImageAugmentation& options, std::uint64_t seed);

}  // namespace listereo::data
