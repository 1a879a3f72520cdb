#pragma once
/// @file How much a fusion stage relies on each of its candidates, over a set of pixels (a distance band):
/// the mean weight per image, averaged over the images that have pixels in the set, as the metrics' bins.

#include <cstddef>
#include <vector>

#include <opencv2/core.hpp>

#include "listereo/eval/depth_method.h"

namespace listereo::eval {

class CandidateWeightMeans {
 public:
  /// Adds one image's weights at the non-zero pixels of `pixels` (CV_8UC1); an image without such pixels or
  /// without weights is skipped. @throws std::invalid_argument when the candidates change between images
  void add(const CandidateWeights& weights, const cv::Mat& pixels);
  /// Mean weight per candidate (in the order of names()); empty when no image was added.
  std::vector<double> mean() const;
  const std::vector<std::string>& names() const { return names_; }
  std::size_t images() const { return images_; }

 private:
  std::vector<std::string> names_;
  std::vector<double> sum_;  // of the per-image means
  std::size_t images_ = 0;
};

}  // namespace listereo::eval
