#pragma once
/// @file The listereo_bench harness: named benchmarks register themselves; each prints one
/// JSON object per line with at least name, median_ms, p90_ms, runs, threads.

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "listereo/core/statistics.h"

namespace listereo::bench {

struct Context {
  std::string data_dir;  ///< the bundled fixtures (test/fixtures)
  int runs = 50;         ///< timed repetitions (after warm-up)
};

/// One line of output. `extra` holds further "key": value pairs, values already JSON-encoded.
struct Result {
  std::string name;
  std::vector<double> times_ms;
  int threads = 1;
  std::vector<std::pair<std::string, std::string>> extra;

  void add(const std::string& key, double value);
  void add(const std::string& key, const std::string& text);  ///< stored as a JSON string
  std::string json() const;
};

/// Calls `body` `warmup` times untimed, then `runs` times, and returns the wall times [ms].
std::vector<double> timeRuns(int runs, const std::function<void()>& body, int warmup = 3);

using listereo::percentile;  // core/statistics.h

using BenchFn = std::function<Result(const Context&)>;

struct Benchmark {
  std::string name, description;
  BenchFn run;
};

std::vector<Benchmark>& registry();

/// Static registration: `static Registrar r{"name", "what it times", fn};` in a bench_*.cpp.
struct Registrar {
  Registrar(std::string name, std::string description, BenchFn fn);
};

}  // namespace listereo::bench
