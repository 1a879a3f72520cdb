#pragma once
/// @file Batches that mix two sources: the primary (the streets, with their epochs) and a
/// secondary stream (real stereo pairs) taking a fixed share of the batch slots. A function of
/// (seed, epoch, step, rank) alone, like EpochPlan, so a resumed run and every rank recompute it.
///
/// Step t of an epoch holds floor((t+1) s B) - floor(t s B) secondary samples of its B slots (the
/// share s over any run of steps is exact to one slot), the primary samples fill the rest in the
/// order of the epoch's EpochPlan shard; the epoch ends when that shard is used up. The secondary
/// set is small (a few pairs) next to the streets: it is cycled, each cycle in a new permutation,
/// and rank r takes stream positions r, r + W, ...

#include <cstddef>
#include <cstdint>
#include <vector>

namespace listereo::data {

struct MixedSlot {
  bool secondary = false;
  std::size_t index = 0;  ///< into its source
  std::size_t draw = 0;   ///< unique per slot of the epoch and rank: the seed of its crop and augmentation
};

class MixedEpochPlan {
 public:
  /// @param share of the batch slots from the secondary source, in [0, 1); 0 (or no secondary
  ///        samples) gives EpochPlan's batches exactly
  /// @throws std::invalid_argument as EpochPlan, for a share outside [0, 1), or a secondary share
  ///         without secondary samples
  MixedEpochPlan(std::size_t primary, std::size_t secondary, double share, std::size_t batch, int rank,
                 int world_size, std::uint64_t seed, int epoch);

  std::size_t steps() const { return steps_; }
  /// The slots of step `step`: primary samples first. @throws std::out_of_range past steps().
  std::vector<MixedSlot> batch(std::size_t step) const;
  /// Secondary slots in the first `steps` steps of an epoch: floor(steps s B).
  std::size_t secondaryBefore(std::size_t steps) const;

 private:
  std::size_t primary_ = 0, secondary_ = 0, batch_ = 0, steps_ = 0;
  double share_ = 0;
  int rank_ = 0, world_size_ = 1;
  std::uint64_t seed_ = 0;
  int epoch_ = 0;
  std::vector<std::size_t> shard_;  ///< this rank's primary samples of the epoch, in order
};

}  // namespace listereo::data
