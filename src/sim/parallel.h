#pragma once
// Rows (or LiDAR azimuth blocks) spread over threads. Each item writes only its own output, so
// the result is the same for any thread count and any scheduling.

#include <algorithm>
#include <atomic>
#include <thread>
#include <vector>

namespace listereo::sim {

/// 0 = all hardware threads.
inline int resolveThreads(int requested) {
  if (requested > 0) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

/// Calls body(i) for i in [0, n), items handed out one at a time from a shared counter.
template <class Body>
void parallelFor(int n, int threads, const Body& body) {
  const int workers = std::min(resolveThreads(threads), std::max(n, 1));
  std::atomic<int> next{0};
  auto run = [&] {
    for (int i = next++; i < n; i = next++) body(i);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < workers; ++k) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
}

}  // namespace listereo::sim
