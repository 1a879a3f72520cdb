#include "listereo/data/sample_set.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace listereo::data {

void SampleSet::add(SampleCache cache) {
  starts_.push_back(total_);
  total_ += cache.size();
  caches_.push_back(std::move(cache));
}

TrainingSample SampleSet::read(std::size_t i) const {
  if (i >= total_)
    throw std::out_of_range("sample set: sample " + std::to_string(i) + " of " + std::to_string(total_));
  const auto it = std::upper_bound(starts_.begin(), starts_.end(), i) - 1;
  const auto k = static_cast<std::size_t>(it - starts_.begin());
  return caches_[k].read(i - *it);
}

}  // namespace listereo::data
