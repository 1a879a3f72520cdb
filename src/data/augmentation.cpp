#include "listereo/data/augmentation.h"

#include <stdexcept>

#include "listereo/data/epoch_order.h"
#include "listereo/data/sparsity.h"

namespace listereo::data {

void Augmentation::validate() const {
  if (!(flip >= 0 && flip <= 1)) throw std::invalid_argument("aug_flip must be a probability in [0, 1]");
  lidar.validate();
  image.validate();
}

TrainingSample augmentSample(const TrainingSample& sample, const Augmentation& o, std::uint64_t seed,
                             bool target_full_scan) {
  o.validate();
  if (!o.enabled()) return sample;
  TrainingSample s = o.flip > 0 && pixelHash(mixSeed(seed, 0xf1), 0, 0) < o.flip ? flipStereo(sample) : sample;
  s = augmentLidar(s, o.lidar, mixSeed(seed, 0x11da), target_full_scan);
  return augmentImages(s, o.image, mixSeed(seed, 0x1a6e));
}

}  // namespace listereo::data
