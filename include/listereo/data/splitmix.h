#pragma once
/// @file splitmix64 (Steele, Lea, Flood 2014): the 64-bit mixer behind the package's seeded,
/// platform-independent choices (held-out and LoS pixels in core, epoch orders in data).

#include <cstdint>

namespace listereo::data {

/// One splitmix64 step of `x`: a well-mixed 64-bit value, the same on every platform.
inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace listereo::data
