#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "listereo/data/epoch_order.h"

using namespace listereo::data;

TEST(EpochOrder, PermutationDependsOnlyOnSeedAndEpoch) {
  const auto a = epochPermutation(100, 42, 3);
  std::vector<std::size_t> sorted = a;
  std::sort(sorted.begin(), sorted.end());
  std::vector<std::size_t> iota(100);
  std::iota(iota.begin(), iota.end(), std::size_t{0});
  EXPECT_EQ(sorted, iota);
  EXPECT_EQ(a, epochPermutation(100, 42, 3));
  EXPECT_NE(a, epochPermutation(100, 42, 4));
  EXPECT_NE(a, epochPermutation(100, 43, 3));
  EXPECT_NE(a, iota);
  EXPECT_TRUE(epochPermutation(0, 1, 0).empty());
}

TEST(EpochOrder, PermutationIsNotBiased) {
  // Where sample 0 lands over many epochs: roughly uniform over the 10 positions.
  std::vector<int> hits(10, 0);
  for (int e = 0; e < 5000; ++e) {
    const auto p = epochPermutation(10, 9, e);
    ++hits[std::find(p.begin(), p.end(), 0u) - p.begin()];
  }
  for (int h : hits) EXPECT_NEAR(h, 500, 90);
}

TEST(EpochOrder, RankShardsAreDisjointEqualAndFollowTheEpochOrder) {
  const std::size_t n = 23, batch = 3;
  const int world = 2;
  EpochPlan r0(n, batch, 0, world, 7, 1), r1(n, batch, 1, world, 7, 1);
  EXPECT_EQ(r0.steps(), 3u);  // 23 / 2 = 11 per rank -> 3 full batches of 3
  EXPECT_EQ(r1.steps(), r0.steps());
  std::set<std::size_t> seen;
  for (const EpochPlan* p : {&r0, &r1})
    for (std::size_t s = 0; s < p->steps(); ++s)
      for (std::size_t i : p->batch(s)) {
        EXPECT_LT(i, n);
        EXPECT_TRUE(seen.insert(i).second) << "sample " << i << " used twice in one epoch";
      }
  EXPECT_EQ(seen.size(), 18u);
  // Interleaved: rank r takes positions r, r + W, ... of the epoch's permutation.
  const auto order = epochPermutation(n, 7, 1);
  EXPECT_EQ(r0.batch(0), (std::vector<std::size_t>{order[0], order[2], order[4]}));
  EXPECT_EQ(r1.batch(1), (std::vector<std::size_t>{order[7], order[9], order[11]}));
  EXPECT_THROW(r0.batch(3), std::out_of_range);
  // One process sees the whole order.
  EpochPlan single(n, batch, 0, 1, 7, 1);
  EXPECT_EQ(single.steps(), 7u);
  EXPECT_EQ(single.batch(0), (std::vector<std::size_t>{order[0], order[1], order[2]}));
}

TEST(EpochOrder, ImpossiblePlansAreClearErrors) {
  EXPECT_THROW(EpochPlan(10, 0, 0, 1, 1, 0), std::invalid_argument);
  EXPECT_THROW(EpochPlan(10, 2, 2, 2, 1, 0), std::invalid_argument);
  EXPECT_THROW(EpochPlan(10, 2, -1, 2, 1, 0), std::invalid_argument);
  try {
    EpochPlan(5, 3, 0, 2, 1, 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos) << e.what();
  }
}

TEST(EpochOrder, MixSeedSeparatesItsArguments) {
  EXPECT_EQ(mixSeed(1, 2, 3), mixSeed(1, 2, 3));
  EXPECT_NE(mixSeed(1, 2, 3), mixSeed(1, 3, 2));
  EXPECT_NE(mixSeed(1, 2, 3), mixSeed(2, 2, 3));
  for (std::size_t n : {1u, 2u, 7u, 1000u})
    for (std::uint64_t h : {0ULL, ~0ULL, 0x8000000000000000ULL}) EXPECT_LT(uniformIndex(h, n), n);
}
