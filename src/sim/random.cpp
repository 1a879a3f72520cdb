#include "listereo/sim/random.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace listereo::sim {
namespace {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijection with good avalanche.
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr double kTwoPi = 6.283185307179586476925286766559;

double boxMuller(double u1, double u2) {
  // u1 in (0, 1]: log(0) must not happen.
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(kTwoPi * u2);
}

}  // namespace

int Rng::uniformInt(int lo, int hi) {
  if (hi < lo) throw std::invalid_argument("Rng::uniformInt: empty range [" + std::to_string(lo) + ", " +
                                           std::to_string(hi) + "]");
  const std::uint64_t span = static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo) + 1;
  // Modulo with rejection of the incomplete last block: exactly uniform.
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % span;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return static_cast<int>(lo + static_cast<std::int64_t>(x % span));
}

double Rng::normal(double mean, double sigma) {
  const double u1 = uniform(), u2 = uniform();
  return mean + sigma * boxMuller(u1, u2);
}

std::uint64_t hashMix(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  std::uint64_t h = mix64(a + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ (b + 0x632be59bd9b4e019ULL));
  h = mix64(h ^ (c + 0x85157af5ULL));
  return mix64(h ^ (d + 0x3c6ef372fe94f82bULL));
}

std::uint64_t hashStep(std::uint64_t h) { return mix64(h + 0x9e3779b97f4a7c15ULL); }

double hashToNormal(std::uint64_t h1, std::uint64_t h2) { return boxMuller(hashToUniform(h1), hashToUniform(h2)); }

}  // namespace listereo::sim
