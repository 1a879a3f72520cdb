#include "listereo/data/sampling.h"

#include <stdexcept>
#include <string>

#include "listereo/data/epoch_order.h"
#include "listereo/data/sparsity.h"

namespace listereo::data {

cv::Rect randomBottomCrop(const cv::Size& image, const cv::Size& crop, std::uint64_t seed) {
  if (crop.width == 0 && crop.height == 0) return {0, 0, image.width, image.height};
  if (crop.width <= 0 || crop.height <= 0 || crop.width > image.width || crop.height > image.height)
    throw std::invalid_argument("random bottom crop " + std::to_string(crop.width) + "x" +
                                std::to_string(crop.height) + " does not fit the image " +
                                std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " (set crop_width / crop_height, 0 for the whole image)");
  const int x = static_cast<int>(uniformIndex(mixSeed(seed, 0xc409), static_cast<std::size_t>(image.width - crop.width + 1)));
  return {x, image.height - crop.height, crop.width, crop.height};
}

TrainingSample cropSample(const TrainingSample& sample, const cv::Rect& window) {
  TrainingSample out;
  out.stamp_ns = sample.stamp_ns;
  // A crop keeps f and B (disparities are unchanged) and moves the principal point.
  out.camera = sample.camera;
  out.camera.cx -= window.x;
  out.camera.cy -= window.y;
  out.camera.size = window.size();
  out.left = sample.left(window);
  out.right = sample.right(window);
  out.sparse = sample.sparse(window);
  if (sample.hasGroundTruth()) out.gt = sample.gt(window);
  if (!sample.sparse_target.empty()) out.sparse_target = sample.sparse_target(window);
  if (!sample.rings.empty()) out.rings = sample.rings(window);
  return out;
}

TrainingSample prepareTrainingInput(const TrainingSample& stored, const SamplingOptions& options,
                                    std::uint64_t seed) {
  if (!(options.los >= 0 && options.los <= 1))
    throw std::invalid_argument("LoS (los) must be in [0, 1], got " + std::to_string(options.los));
  if (!(options.held_out_fraction >= 0 && options.held_out_fraction < 1))
    throw std::invalid_argument("held_out_fraction must be in [0, 1), got " + std::to_string(options.held_out_fraction));
  TrainingSample visible = stored;  // shallow: only the sparse map is replaced
  if (options.held_out_fraction > 0)
    visible.sparse = holdOutSparse(stored.sparse, options.held_out_fraction, options.held_out_seed).input;
  TrainingSample s = cropSample(visible, randomBottomCrop(stored.size(), options.crop, seed));
  if (options.los < 1) {
    if (options.target_full_scan) s.sparse_target = s.sparse;
    s.sparse = subsampleSparse(s.sparse, options.los, mixSeed(seed, 0x105));
  }
  return s;
}

}  // namespace listereo::data
