#include "listereo/sim/lighting.h"

#include <algorithm>
#include <cmath>

namespace listereo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCloudHeight = 1500.0;  // [m], a plane the clouds live on
constexpr int kSkylineBins = 96;         // buildings around the horizon in reflections

float clamp01(double x) { return static_cast<float>(std::min(1.0, std::max(0.0, x))); }

Rgb gradient(const Lighting& l, double z) {
  const double t = std::sqrt(std::max(0.0, std::min(1.0, z)));
  return l.sky_horizon + static_cast<float>(t) * (l.sky_zenith - l.sky_horizon);
}

}  // namespace

Rgb Lighting::sky(const Vec3& d, double pixel_angle) const {
  Rgb c = gradient(*this, d.z());
  if (d.z() <= 0.02 || cloud_cover <= 0) return c;
  // Clouds on a plane high above: perspective makes them shrink towards the horizon.
  const double s = kCloudHeight / d.z();
  const double footprint = pixel_angle * s / d.z();
  const float n = fractalNoise(d.x() * s, d.y() * s, key, 900.0, 5, footprint);
  const float density = clamp01((n + cloud_cover - 0.55) * 2.5) * clamp01((d.z() - 0.02) * 10.0);
  return c + density * 0.85f * (Rgb(0.95f, 0.95f, 0.96f) - c);
}

Rgb Lighting::environment(const Vec3& d) const {
  if (d.z() < -0.12) return Rgb(0.22f, 0.22f, 0.23f);  // the street below
  const double az = std::atan2(d.y(), d.x());
  const int bin = static_cast<int>(std::floor((az + kPi) / (2 * kPi) * kSkylineBins)) % kSkylineBins;
  const std::uint64_t h = (static_cast<std::uint64_t>(bin) + 1) * 0x9E3779B97F4A7C15ULL ^ key;
  const double height = 0.03 + 0.3 * static_cast<double>((h >> 11) & 0xFFFF) / 65535.0;  // tan(elevation)
  if (d.z() < height) {
    const float grey = 0.25f + 0.35f * static_cast<float>((h >> 40) & 0xFF) / 255.0f;
    return Rgb(grey, grey * 0.95f, grey * 0.9f);
  }
  return gradient(*this, d.z());
}

Rgb Lighting::shade(const SurfaceSample& s, const Vec3& n, const Vec3& view) const {
  const double ndl = std::max(0.0, n.dot(sun_dir));
  const Rgb light = ambient * static_cast<float>(0.75 + 0.25 * n.z()) + sun * static_cast<float>(ndl);
  Rgb c = s.albedo.cwiseProduct(light);
  if (s.specular <= 0) return c;
  const double cos_v = std::min(1.0, std::max(0.0, -n.dot(view)));
  const double grazing = std::pow(1.0 - cos_v, 5.0);
  const double fresnel = s.specular + (1.0 - s.specular) * 0.5 * grazing;  // Schlick, damped
  const Vec3 r = view - 2.0 * n.dot(view) * n;
  c += static_cast<float>(fresnel) * (environment(r) - c);
  if (s.shininess > 0) {
    const double rl = std::max(0.0, r.dot(sun_dir));
    c += sun * static_cast<float>(2.0 * s.specular * std::pow(rl, static_cast<double>(s.shininess)));
  }
  return c;
}

}  // namespace listereo::sim
