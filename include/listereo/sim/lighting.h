#pragma once
/// @file Sun, sky and the cheap shading model: Lambert under a sun and a sky term, plus a
/// Fresnel-weighted reflection of the surroundings on glossy surfaces. The reflection depends
/// on the viewing direction, so a glossy surface looks different in the left and right views.

#include <cstdint>

#include "listereo/sim/materials.h"

namespace listereo::sim {

struct Lighting {
  Vec3 sun_dir = Vec3(0.35, -0.45, 0.82).normalized();  ///< unit vector towards the sun (world)
  Rgb sun = Rgb(0.72f, 0.70f, 0.64f);                    ///< sun irradiance on a facing surface
  Rgb ambient = Rgb(0.40f, 0.42f, 0.47f);                ///< sky light on an upward surface
  Rgb sky_zenith = Rgb(0.26f, 0.46f, 0.84f);
  Rgb sky_horizon = Rgb(0.76f, 0.82f, 0.90f);
  float cloud_cover = 0.4f;  ///< [0, 1]
  std::uint64_t key = 0;     ///< varies the clouds and the reflected skyline

  /// Colour of the sky in a direction (at infinity: the same in both views).
  /// @param pixel_angle angular size of one pixel [rad], to band-limit the clouds
  Rgb sky(const Vec3& unit_dir, double pixel_angle) const;
  /// What a glossy surface reflects: the sky above, a skyline of buildings around the horizon,
  /// the ground below.
  Rgb environment(const Vec3& unit_dir) const;
  /// Outgoing colour of a surface point seen along `unit_view` (from the eye to the point).
  Rgb shade(const SurfaceSample& surface, const Vec3& normal, const Vec3& unit_view) const;
};

}  // namespace listereo::sim
