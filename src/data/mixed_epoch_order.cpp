#include "listereo/data/mixed_epoch_order.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "listereo/data/epoch_order.h"

namespace listereo::data {

MixedEpochPlan::MixedEpochPlan(std::size_t primary, std::size_t secondary, double share, std::size_t batch, int rank,
                               int world_size, std::uint64_t seed, int epoch)
    : primary_(primary), secondary_(secondary), batch_(batch), share_(secondary > 0 ? share : 0), rank_(rank),
      world_size_(world_size), seed_(seed), epoch_(epoch) {
  if (!(share >= 0 && share < 1))
    throw std::invalid_argument("mixed batches: the secondary share must be in [0, 1), got " + std::to_string(share));
  if (share > 0 && secondary == 0)
    throw std::invalid_argument("mixed batches: a share of " + std::to_string(share) + " but no secondary samples");
  if (share_ == 0) {  // EpochPlan's epoch exactly (its errors too): runs without a secondary source are unchanged
    const EpochPlan plan(primary, batch, rank, world_size, seed, epoch);
    shard_ = plan.shard();
    steps_ = plan.steps();
    return;
  }
  // The primary order is EpochPlan's: one sample per step, so its shard is the rank's whole share.
  shard_ = EpochPlan(primary, 1, rank, world_size, seed, epoch).shard();
  // The longest run of steps whose primary slots fit the shard (every rank the same: the shards are equal).
  std::size_t t = 0;
  while ((t + 1) * batch_ - secondaryBefore(t + 1) <= shard_.size()) ++t;
  steps_ = t;
  if (steps_ == 0)
    throw std::invalid_argument("mixed batches: " + std::to_string(primary) + " primary samples are fewer than the " +
                                std::to_string(batch - secondaryBefore(1)) + " of one batch x world size " +
                                std::to_string(world_size) + ": lower batch_size or add data");
}

std::size_t MixedEpochPlan::secondaryBefore(std::size_t steps) const {
  // The small epsilon keeps exact products (0.25 x 4 x 3) from rounding down.
  return static_cast<std::size_t>(std::floor(static_cast<double>(steps * batch_) * share_ + 1e-9));
}

std::vector<MixedSlot> MixedEpochPlan::batch(std::size_t step) const {
  if (step >= steps_)
    throw std::out_of_range("mixed batches: step " + std::to_string(step) + " of " + std::to_string(steps_));
  const std::size_t s0 = secondaryBefore(step), s1 = secondaryBefore(step + 1);
  const std::size_t p0 = step * batch_ - s0, p1 = (step + 1) * batch_ - s1;
  std::vector<MixedSlot> slots;
  for (std::size_t p = p0; p < p1; ++p) slots.push_back({false, shard_[p], shard_[p]});
  const auto W = static_cast<std::size_t>(world_size_);
  for (std::size_t q = s0; q < s1; ++q) {
    const std::size_t position = q * W + static_cast<std::size_t>(rank_);  // in the epoch's secondary stream
    const std::size_t cycle = position / secondary_;
    const std::vector<std::size_t> order = epochPermutation(secondary_, mixSeed(seed_, 0x9a125, cycle), epoch_);
    // Draws above the primary indices: a pair's crop never shares a street sample's seed.
    slots.push_back({true, order[position % secondary_], primary_ + position});
  }
  return slots;
}

}  // namespace listereo::data
