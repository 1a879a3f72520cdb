#pragma once
/// @file When a depth counts as right (#34): |depth - truth| < max(1 m, 5 % of the truth). One definition for the
/// validity head's label (net/validity_loss.h), the reliability diagram (eval/reliability.h) and the docs.

#include <algorithm>

namespace listereo {

inline constexpr float kToleranceFloor = 1.f;       ///< [m] the tolerance never falls below this (near the car)
inline constexpr float kToleranceFraction = 0.05f;  ///< of the true depth, beyond 20 m

/// [m] the largest error that still counts as right at a true depth `truth` [m].
inline float depthTolerance(float truth) { return std::max(kToleranceFloor, kToleranceFraction * truth); }

/// Whether `depth` [m] is right for `truth` [m] (both > 0 and finite; the caller checks).
inline bool withinTolerance(float depth, float truth) {
  const float e = depth > truth ? depth - truth : truth - depth;
  return e < depthTolerance(truth);
}

}  // namespace listereo
