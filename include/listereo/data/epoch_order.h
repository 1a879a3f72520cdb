#pragma once
/// @file Which samples each step of an epoch uses, on each rank: a permutation drawn from
/// (seed, epoch) alone, so that a resumed run (or any rank) recomputes exactly the same order
/// without storing random-number state, split into equal shards, one per rank.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace listereo::data {

/// splitmix64 of the combined values: the seed of everything random about one sample in one
/// epoch (its crop, its LoS pixels). Platform-independent, unlike std::uniform_int_distribution.
std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b = 0);

/// Uniform integer in [0, n) from a 64-bit hash (n >= 1).
std::size_t uniformIndex(std::uint64_t hash, std::size_t n);

/// A permutation of 0..n-1 (Fisher-Yates driven by splitmix64), the same for the same (seed, epoch).
std::vector<std::size_t> epochPermutation(std::size_t n, std::uint64_t seed, int epoch);

/// The steps of one epoch on one rank of a data-parallel run.
///
/// The epoch's permutation is cut into world_size interleaved shards (rank r takes positions
/// r, r + W, r + 2W, ...), each truncated to the same multiple of the per-rank batch size: every
/// rank runs the same number of full steps, which the gradient all-reduce needs, and the few
/// samples left over change from epoch to epoch.
class EpochPlan {
 public:
  /// @throws std::invalid_argument for batch 0, world_size < 1, rank outside [0, world_size), or
  ///         fewer samples than one batch on every rank (the message gives the numbers).
  EpochPlan(std::size_t samples, std::size_t batch, int rank, int world_size, std::uint64_t seed, int epoch);

  std::size_t steps() const { return steps_; }
  std::size_t batchSize() const { return batch_; }
  /// Sample indices of step `step` (0-based) on this rank. @throws std::out_of_range past steps().
  std::vector<std::size_t> batch(std::size_t step) const;
  /// This rank's whole shard in step order (steps() * batchSize() indices).
  const std::vector<std::size_t>& shard() const { return shard_; }

 private:
  std::size_t batch_ = 0, steps_ = 0;
  std::vector<std::size_t> shard_;
};

}  // namespace listereo::data
