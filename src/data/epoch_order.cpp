#include "listereo/data/epoch_order.h"

#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "listereo/data/splitmix.h"

namespace listereo::data {

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b);
}

std::size_t uniformIndex(std::uint64_t hash, std::size_t n) {
  // Multiply-shift on the top 32 bits: no modulo bias worth speaking of for n << 2^32.
  return static_cast<std::size_t>(((hash >> 32) * static_cast<std::uint64_t>(n)) >> 32);
}

std::vector<std::size_t> epochPermutation(std::size_t n, std::uint64_t seed, int epoch) {
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::uint64_t state = mixSeed(seed, static_cast<std::uint64_t>(epoch), 0x5eed);
  for (std::size_t i = n; i > 1; --i) {
    state = splitmix64(state);
    std::swap(order[i - 1], order[uniformIndex(state, i)]);
  }
  return order;
}

EpochPlan::EpochPlan(std::size_t samples, std::size_t batch, int rank, int world_size, std::uint64_t seed,
                     int epoch)
    : batch_(batch) {
  if (batch == 0) throw std::invalid_argument("EpochPlan: batch size must be at least 1");
  if (world_size < 1) throw std::invalid_argument("EpochPlan: world size must be at least 1");
  if (rank < 0 || rank >= world_size)
    throw std::invalid_argument("EpochPlan: rank " + std::to_string(rank) + " is outside [0, " +
                                std::to_string(world_size) + ")");
  const auto W = static_cast<std::size_t>(world_size);
  steps_ = samples / W / batch;
  if (steps_ == 0)
    throw std::invalid_argument("EpochPlan: " + std::to_string(samples) + " training samples are fewer than batch " +
                                std::to_string(batch) + " x world size " + std::to_string(world_size) +
                                ": lower batch_size or add data");
  const std::vector<std::size_t> order = epochPermutation(samples, seed, epoch);
  shard_.reserve(steps_ * batch);
  for (std::size_t i = static_cast<std::size_t>(rank); shard_.size() < steps_ * batch; i += W) shard_.push_back(order[i]);
}

std::vector<std::size_t> EpochPlan::batch(std::size_t step) const {
  if (step >= steps_)
    throw std::out_of_range("EpochPlan: step " + std::to_string(step) + " of " + std::to_string(steps_));
  return {shard_.begin() + static_cast<std::ptrdiff_t>(step * batch_),
          shard_.begin() + static_cast<std::ptrdiff_t>((step + 1) * batch_)};
}

}  // namespace listereo::data
