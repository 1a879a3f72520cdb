#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "listereo/pipeline/latest_slot.h"

using listereo::pipeline::LatestSlot;

TEST(LatestSlot, NewerValueReplacesTheWaitingOneAndCountsADrop) {
  LatestSlot<int> slot;
  slot.put(1);
  slot.put(2);
  slot.put(3);
  EXPECT_EQ(slot.dropped(), 2u);
  EXPECT_EQ(slot.take().value(), 3);
  slot.put(4);
  EXPECT_EQ(slot.take().value(), 4);
  EXPECT_EQ(slot.dropped(), 2u);
}

TEST(LatestSlot, SlowConsumerSeesBoundedBacklog) {
  // Producer at ~1 kHz, consumer 10x slower: it never sees a value older than the newest put
  // before its take, and everything it misses is counted.
  LatestSlot<int> slot;
  std::atomic<int> last_put{-1};
  std::vector<int> seen;
  std::thread consumer([&] {
    while (auto v = slot.take()) {
      seen.push_back(*v);
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    slot.put(i);
    last_put = i;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  slot.close();
  consumer.join();
  ASSERT_FALSE(seen.empty());
  EXPECT_EQ(seen.back(), n - 1);                     // the newest value is always delivered
  EXPECT_LT(seen.size(), static_cast<std::size_t>(n / 3));  // most were dropped, not queued
  EXPECT_EQ(seen.size() + slot.dropped(), static_cast<std::size_t>(n));
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i], seen[i - 1]);
}

TEST(LatestSlot, CloseWakesAWaitingConsumer) {
  LatestSlot<int> slot;
  std::thread consumer([&] { EXPECT_FALSE(slot.take().has_value()); });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  slot.close();
  consumer.join();
}

TEST(LatestSlot, TryTakeDoesNotWait) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.tryTake().has_value());
  slot.put(1);
  slot.put(2);
  EXPECT_EQ(slot.tryTake().value(), 2);
  EXPECT_FALSE(slot.tryTake().has_value());
}
