#include "listereo/sim/materials.h"

#include <algorithm>
#include <cmath>

namespace listereo::sim {
namespace {

// A cheap lattice hash (one SplitMix-style round): noise needs millions of these per frame.
inline std::uint64_t lattice(std::int64_t ix, std::int64_t iy, std::uint64_t key) {
  std::uint64_t z = (static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL) ^
                    (static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL) ^ key;
  z = (z ^ (z >> 29)) * 0xBF58476D1CE4E5B9ULL;
  return z ^ (z >> 32);
}

inline float signedUnit(std::uint64_t h) { return static_cast<float>(h >> 40) * (2.0f / 16777216.0f) - 1.0f; }

inline double periodic(double x, double period) { return x - std::floor(x / period) * period; }

inline float clamp01(double x) { return static_cast<float>(std::min(1.0, std::max(0.0, x))); }

// Weight of a detail of size `scale` seen through a footprint: 1 at >= 3 footprints, 0 at <= 1.5.
inline double detail(double scale, double footprint) { return std::min(1.0, std::max(0.0, (scale / footprint - 1.5) / 1.5)); }

// Coverage of lines of `width` repeated every `period` (centred on multiples of it).
double lineCoverage(double x, double period, double width, double footprint) {
  const double mean = width / period;
  const double d = x - std::round(x / period) * period;
  const double exact = coverage(d, -0.5 * width, 0.5 * width, footprint);
  const double w = detail(period, footprint);  // neighbours enter the footprint: use the mean
  return w * exact + (1 - w) * mean;
}

Rgb mix(const Rgb& a, const Rgb& b, double t) { return a + static_cast<float>(t) * (b - a); }

struct WindowMask {
  double glass = 0, frame = 0;
  std::uint64_t cell = 0;
};

// Windows on a façade grid: a frame band around a pane, from a sill up; u along the wall, v up [m].
WindowMask windows(const Material& m, double u, double v, double footprint) {
  WindowMask w;
  if (m.cell_w <= 0 || m.cell_h <= 0 || v < 0) return w;
  constexpr double kFrame = 0.08;  // [m]
  const double cu = std::floor(u / m.cell_w), cv = std::floor(v / m.cell_h);
  const double lu = u - cu * m.cell_w, lv = v - cv * m.cell_h;
  const double a = 0.5 * (m.cell_w - m.window_w), b = a + m.window_w;
  const double sill = 0.35 * (m.cell_h - m.window_h), top = sill + m.window_h;
  const double inner = coverage(lu, a, b, footprint) * coverage(lv, sill, top, footprint);
  const double outer = coverage(lu, a - kFrame, b + kFrame, footprint) * coverage(lv, sill - kFrame, top + kFrame, footprint);
  // Far away a whole window is below the footprint: blend towards the grid's mean coverage.
  const double d = detail(std::min(m.cell_w, m.cell_h) * 0.5, footprint);
  const double mean_glass = m.window_w * m.window_h / (m.cell_w * m.cell_h);
  const double mean_frame = (m.window_w + 2 * kFrame) * (m.window_h + 2 * kFrame) / (m.cell_w * m.cell_h) - mean_glass;
  w.glass = d * inner + (1 - d) * mean_glass;
  w.frame = d * (outer - inner) + (1 - d) * mean_frame;
  w.cell = lattice(static_cast<std::int64_t>(cu), static_cast<std::int64_t>(cv), 0x5bd1e995ULL);
  return w;
}

void applyWindows(const Material& m, const Hit& hit, double footprint, bool colour, SurfaceSample& s) {
  if (hit.face >= 4) return;  // roofs and floors have none
  const WindowMask w = windows(m, hit.u, hit.v, footprint);
  if (w.glass <= 0 && w.frame <= 0) return;
  s.textured = s.textured || w.glass + w.frame > 0.05;  // window edges are texture on a plain wall
  if (colour) {
    // Panes differ (curtains, lit rooms): that variation is texture for the matcher.
    const float shade = 0.10f + 0.18f * (0.5f + 0.5f * signedUnit(w.cell));
    const Rgb pane(shade * 0.9f, shade, shade * 1.15f);
    s.albedo = mix(mix(s.albedo, m.accent, w.frame), pane, w.glass);
  }
  s.specular = static_cast<float>(s.specular + w.glass * (0.2 - s.specular));
  s.shininess = w.glass > 0.5 ? 200.f : s.shininess;
  s.lidar_dropout = static_cast<float>(s.lidar_dropout + w.glass * (0.5 - s.lidar_dropout));
  s.lidar_reflectivity = static_cast<float>(s.lidar_reflectivity * (1 - 0.7 * w.glass));
}

double roadMarking(const RoadMarkings& r, double x, double y, double footprint) {
  const double half = 0.5 * r.line_width;
  const double dashes = coverage(periodic(x, r.dash_length + r.dash_gap), 0, r.dash_length, footprint);
  double m = coverage(y, -half, half, footprint) * dashes;
  m = std::max(m, coverage(std::abs(y), r.lane_width - half, r.lane_width + half, footprint));
  for (const double c : r.crosswalks) {
    if (std::abs(x - c) > r.crosswalk_length) continue;
    // Zebra bars run along the street, 0.5 m wide every 1 m across it.
    const double bars = coverage(periodic(y + 0.25, 1.0), 0, 0.5, footprint) *
                        coverage(x, c - 0.5 * r.crosswalk_length, c + 0.5 * r.crosswalk_length, footprint) *
                        coverage(y, -r.lane_width, r.lane_width, footprint);
    m = std::max(m, bars);
  }
  return m;
}

}  // namespace

double coverage(double x, double a, double b, double footprint) {
  const double f = std::max(footprint, 1e-4);
  const double lo = std::max(x - 0.5 * f, a), hi = std::min(x + 0.5 * f, b);
  return hi > lo ? (hi - lo) / f : 0.0;
}

float valueNoise(double x, double y, std::uint64_t key) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  const float sx = tx * tx * (3 - 2 * tx), sy = ty * ty * (3 - 2 * ty);
  const float v00 = signedUnit(lattice(ix, iy, key)), v10 = signedUnit(lattice(ix + 1, iy, key));
  const float v01 = signedUnit(lattice(ix, iy + 1, key)), v11 = signedUnit(lattice(ix + 1, iy + 1, key));
  const float a = v00 + sx * (v10 - v00), b = v01 + sx * (v11 - v01);
  return a + sy * (b - a);
}

float fractalNoise(double x, double y, std::uint64_t key, double wavelength, int octaves, double footprint,
                   float gain) {
  // No division in the loop: lattice coordinates and the octave's size in footprints are
  // doubled and halved per octave.
  const double inv_w = 1.0 / wavelength;
  double lx = x * inv_w, ly = y * inv_w, in_footprints = wavelength / std::max(footprint, 1e-9);
  float sum = 0, amp = 1, power = 0;
  for (int k = 0; k < octaves; ++k, amp *= gain, lx *= 2, ly *= 2, in_footprints *= 0.5) {
    power += amp * amp;
    const double fade = std::min(1.0, (in_footprints - 1.5) / 1.5);  // as detail()
    if (fade <= 0) continue;  // finer octaves fade too: only their share of the power still counts
    sum += amp * static_cast<float>(fade) * valueNoise(lx, ly, key + 0x632BE59BD9B4E019ULL * (k + 1));
  }
  return power > 0 ? sum / std::sqrt(power) : 0.f;
}

SurfaceSample sampleSurface(const Material& m, const Hit& hit, const RoadMarkings& road, double footprint,
                            bool colour) {
  SurfaceSample s;
  s.albedo = m.base;
  s.specular = m.specular;
  s.shininess = m.shininess;
  s.lidar_reflectivity = m.lidar_reflectivity;
  s.lidar_dropout = m.lidar_dropout;
  const std::uint64_t key = (hit.object + 1) * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(m.pattern);
  const double u = hit.u, v = hit.v, f = footprint;
  switch (m.pattern) {
    case Pattern::Asphalt: {
      const double marking = roadMarking(road, u, v, f);
      if (colour) {
        const float grain = fractalNoise(u, v, key, 0.25, 6, f, 0.85f);
        s.albedo = mix(m.base * (1.0f + 0.5f * grain), m.accent, marking);
      }
      s.lidar_reflectivity = static_cast<float>(m.lidar_reflectivity + marking * (0.75 - m.lidar_reflectivity));
      break;
    }
    case Pattern::Paving: {
      if (!colour) break;
      constexpr double kTile = 0.4, kJoint = 0.012;
      const double joint = std::max(lineCoverage(u, kTile, kJoint, f), lineCoverage(v, kTile, kJoint, f));
      const float tile = signedUnit(lattice(static_cast<std::int64_t>(std::floor(u / kTile)),
                                            static_cast<std::int64_t>(std::floor(v / kTile)), key));
      const double tile_w = detail(kTile, f);
      const float grain = fractalNoise(u, v, key, 0.2, 5, f, 0.85f);
      s.albedo = mix(m.base * (1.0f + 0.10f * static_cast<float>(tile_w) * tile + 0.3f * grain), m.accent, joint);
      break;
    }
    case Pattern::Brick: {
      if (colour) {
        constexpr double kCourse = 0.075, kBrick = 0.25, kMortar = 0.012;
        const double row = std::floor(v / kCourse);
        const double ub = u + (static_cast<std::int64_t>(row) % 2 != 0 ? 0.5 * kBrick : 0.0);
        const double mortar = std::max(lineCoverage(v, kCourse, kMortar, f), lineCoverage(ub, kBrick, kMortar, f));
        const float brick = signedUnit(lattice(static_cast<std::int64_t>(std::floor(ub / kBrick)),
                                               static_cast<std::int64_t>(row), key));
        const float grain = fractalNoise(u, v, key, 0.1, 4, f, 0.75f);
        const float vary = static_cast<float>(detail(kCourse, f)) * 0.18f * brick + 0.2f * grain;
        s.albedo = mix(m.base * (1.0f + vary), m.accent, mortar);
      }
      applyWindows(m, hit, f, colour, s);
      break;
    }
    case Pattern::Plaster:
      if (colour) s.albedo = m.base * (1.0f + 0.35f * fractalNoise(u, v, key, 1.6, 8, f, 0.85f));
      applyWindows(m, hit, f, colour, s);
      break;
    case Pattern::Plain:
      s.textured = false;
      applyWindows(m, hit, f, colour, s);
      break;
    case Pattern::Glass: {
      if (m.cell_w <= 0) {
        s.textured = false;  // a car window: one dark pane
        break;
      }
      // Mullions: the accent colour everywhere outside the panes.
      const double lu = periodic(u, m.cell_w), lv = periodic(v, m.cell_h);
      const double pane = coverage(lu, 0.05, m.cell_w - 0.05, f) * coverage(lv, 0.05, m.cell_h - 0.05, f);
      const double d = detail(0.1, f);
      const double mean = (m.cell_w - 0.1) * (m.cell_h - 0.1) / (m.cell_w * m.cell_h);
      const double glass = d * pane + (1 - d) * mean;
      if (colour) {
        const float tint = 0.06f * signedUnit(lattice(static_cast<std::int64_t>(std::floor(u / m.cell_w)),
                                                      static_cast<std::int64_t>(std::floor(v / m.cell_h)), key));
        s.albedo = mix(m.accent, m.base * (1.0f + tint), glass);
      }
      s.specular = static_cast<float>(m.specular * glass);
      s.lidar_dropout = static_cast<float>(m.lidar_dropout * glass);
      break;
    }
    case Pattern::Concrete:
    case Pattern::Metal:
      if (colour) s.albedo = m.base * (1.0f + 0.25f * fractalNoise(u, v, key, 0.4, 6, f, 0.75f));
      break;
    case Pattern::Bark:
      // Furrows run up the trunk: stretch the noise along v.
      if (colour) s.albedo = m.base * (1.0f + 0.5f * fractalNoise(u * 4.0, v * 0.5, key, 0.4, 5, f * 4.0, 0.75f));
      break;
    case Pattern::Foliage:
      if (colour) {
        const float n = fractalNoise(u, v, key, 0.8, 7, f, 0.75f);
        s.albedo = mix(m.accent, m.base, clamp01(0.5 + 0.9 * n));
      }
      break;
    case Pattern::Sign: {
      if (!colour) break;
      const double r = std::hypot(u - 0.3, v - 0.3);
      const double ring = coverage(r, 0.22, 0.29, f), inside = coverage(r, 0.0, 0.22, f);
      s.albedo = mix(mix(m.accent, Rgb(0.8f, 0.1f, 0.1f), ring), Rgb(0.9f, 0.9f, 0.9f), inside);
      break;
    }
    case Pattern::Paint:
    case Pattern::Rubber:
      s.textured = false;
      break;
  }
  s.albedo = s.albedo.cwiseMax(0.f).cwiseMin(1.f);
  return s;
}

}  // namespace listereo::sim
