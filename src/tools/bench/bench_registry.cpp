#include "bench_registry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace listereo::bench {
namespace {

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

}  // namespace

void Result::add(const std::string& key, double value) { extra.emplace_back(key, number(value)); }
void Result::add(const std::string& key, const std::string& text) { extra.emplace_back(key, quote(text)); }

std::string Result::json() const {
  std::ostringstream s;
  s << "{\"name\": " << quote(name) << ", \"median_ms\": " << number(percentile(times_ms, 0.5))
    << ", \"p90_ms\": " << number(percentile(times_ms, 0.9)) << ", \"runs\": " << times_ms.size()
    << ", \"threads\": " << threads;
  for (const auto& [k, v] : extra) s << ", " << quote(k) << ": " << v;
  s << "}";
  return s.str();
}

std::vector<double> timeRuns(int runs, const std::function<void()>& body, int warmup) {
  using clock = std::chrono::steady_clock;
  for (int i = 0; i < warmup; ++i) body();
  std::vector<double> ms;
  ms.reserve(runs);
  for (int i = 0; i < runs; ++i) {
    const auto t0 = clock::now();
    body();
    ms.push_back(std::chrono::duration<double, std::milli>(clock::now() - t0).count());
  }
  return ms;
}

std::vector<Benchmark>& registry() {
  static std::vector<Benchmark> r;
  return r;
}

Registrar::Registrar(std::string name, std::string description, BenchFn fn) {
  registry().push_back({std::move(name), std::move(description), std::move(fn)});
}

}  // namespace listereo::bench
