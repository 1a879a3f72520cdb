#pragma once
/// @file Seeded randomness that gives the same numbers on every standard library.
///
/// std::mt19937_64's output sequence is fixed by the C++ standard, but std::uniform_real_distribution
/// and friends are not: libstdc++ and libc++ turn the same engine into different numbers. The
/// distributions here are written out, so a seed always builds the same street.

#include <cstdint>
#include <random>

namespace listereo::sim {

/// Sequential generator for scene layout (one per street, consumed in a fixed order).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  std::uint64_t next() { return engine_(); }
  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (both included).
  int uniformInt(int lo, int hi);
  bool chance(double p) { return uniform() < p; }
  /// Gaussian by Box-Muller.
  double normal(double mean, double sigma);

 private:
  std::mt19937_64 engine_;
};

/// Stateless randomness for per-ray and per-pixel noise: a function of its inputs only, so the
/// result does not depend on which thread renders which row, or in what order.
std::uint64_t hashMix(std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0, std::uint64_t d = 0);
/// The next number of a stream seeded by a hash (a SplitMix64 step): several numbers per ray
/// for the price of one hashMix.
std::uint64_t hashStep(std::uint64_t h);
/// Uniform in [0, 1) from a hash.
inline double hashToUniform(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }
/// Standard normal from two hashes (Box-Muller).
double hashToNormal(std::uint64_t h1, std::uint64_t h2);

}  // namespace listereo::sim
