#pragma once
/// @file The training (or validation) set: the caches of several sources behind one index.

#include <cstddef>
#include <vector>

#include "listereo/data/sample_cache.h"

namespace listereo::data {

class SampleSet {
 public:
  void add(SampleCache cache);
  std::size_t size() const { return total_; }
  std::size_t sources() const { return caches_.size(); }
  /// Sample i over all sources in the order they were added. @throws std::out_of_range.
  TrainingSample read(std::size_t i) const;

 private:
  std::vector<SampleCache> caches_;
  std::vector<std::size_t> starts_;  ///< global index of each cache's first sample
  std::size_t total_ = 0;
};

}  // namespace listereo::data
