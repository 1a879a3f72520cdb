#pragma once
// A seeded synthetic street (listereo_sim's library) and its first frames, rendered once per test binary.

#include <cstdint>
#include <vector>

#include "listereo/sim/generator.h"

namespace listereo::test {

struct SyntheticStreet {
  sim::Generator generator;
  std::vector<sim::SimFrame> frames;  ///< frames 0 .. n-1
};

/// The street of `seed` with `n` frames rendered; later calls return the first one's (one street per binary).
inline const SyntheticStreet& syntheticStreet(std::uint64_t seed, int n) {
  static const SyntheticStreet street = [&] {
    sim::SimConfig cfg;
    cfg.seed = seed;
    cfg.frames = n;
    SyntheticStreet s{sim::Generator(cfg), {}};
    for (int i = 0; i < n; ++i) s.frames.push_back(s.generator.frame(i));
    return s;
  }();
  return street;
}

}  // namespace listereo::test
