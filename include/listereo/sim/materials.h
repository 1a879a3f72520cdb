#pragma once
/// @file Surface materials and their procedural textures (noise, bricks, windows, tiles, road
/// markings). Textures are band-limited: detail finer than the pixel footprint fades to its
/// mean, so the left and right views of a far wall agree instead of aliasing differently.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "listereo/sim/primitives.h"

namespace listereo::sim {

using Rgb = Eigen::Vector3f;  ///< linear colour, each channel in [0, 1]

enum class Pattern : std::uint8_t {
  Asphalt,   ///< road: fine grain, lane markings and zebra crossings (u, v = world x, y)
  Paving,    ///< sidewalk tiles with joints
  Concrete,  ///< curbs: grey with mild noise
  Brick,     ///< brick courses with mortar, plus windows
  Plaster,   ///< noisy render, plus windows
  Plain,     ///< uniform paint, no texture at all (the texture-less case), optional windows
  Glass,     ///< glossy panes; mullions when a window grid is set (office façades, car windows)
  Paint,     ///< car paint: uniform and glossy (texture-less and view-dependent)
  Rubber,    ///< tyres
  Metal,     ///< poles, rails
  Bark,      ///< tree trunks
  Foliage,   ///< tree crowns
  Sign,      ///< traffic sign plate: white disc with a red ring
};

struct Material {
  Pattern pattern = Pattern::Plain;
  Rgb base = Rgb::Constant(0.5f);    ///< main albedo
  Rgb accent = Rgb::Constant(0.3f);  ///< second colour: mortar, joints, window frames
  float specular = 0;                ///< environment reflectance at normal incidence [0, 1]
  float shininess = 0;               ///< exponent of the sun highlight (0 = none)
  float lidar_reflectivity = 0.3f;   ///< [0, 1], the KITTI reflectance channel
  float lidar_dropout = 0;           ///< extra probability of no return (glass)
  /// Façade window grid [m]: cell size and window size inside a cell; 0 = no windows.
  float cell_w = 0, cell_h = 0, window_w = 0, window_h = 0;
};

/// The lane layout that the Asphalt texture draws [m].
struct RoadMarkings {
  double lane_width = 3.25;      ///< one driving lane; the centre line is at y = 0
  double line_width = 0.12;
  double dash_length = 3.0, dash_gap = 6.0;  ///< centre line
  double crosswalk_length = 4.0;             ///< along x
  std::vector<double> crosswalks;            ///< x of each zebra crossing's centre
};

/// What shading and the LiDAR need at one surface point.
struct SurfaceSample {
  Rgb albedo = Rgb::Constant(0.5f);
  float specular = 0;
  float shininess = 0;
  float lidar_reflectivity = 0.3f;
  float lidar_dropout = 0;
  bool textured = true;  ///< false on uniform paint, tyres and plain glass (nothing for a matcher)
};

/// The stereo difficulty of a pixel, as the paper names the hard cases (SimFrame::surface_class).
enum class SurfaceClass : std::uint8_t {
  Sky = 0,          ///< no surface (depth 0)
  Textured = 1,     ///< matte and textured: brightness constancy holds
  TextureLess = 2,  ///< matte and uniform
  Glossy = 3,       ///< specular >= kGlossySpecular: the views differ
};
inline constexpr float kGlossySpecular = 0.1f;
inline SurfaceClass classify(const SurfaceSample& s) {
  if (s.specular >= kGlossySpecular) return SurfaceClass::Glossy;
  return s.textured ? SurfaceClass::Textured : SurfaceClass::TextureLess;
}

/// Evaluates the material's pattern at the hit.
/// @param footprint  size of one pixel on the surface [m]; detail below about two footprints fades out
/// @param colour     false: only the LiDAR fields and the pattern masks (markings, glass), no noise
SurfaceSample sampleSurface(const Material& material, const Hit& hit, const RoadMarkings& road, double footprint,
                            bool colour = true);

/// Value noise in [-1, 1] on a unit lattice, smooth (C1) between lattice points.
float valueNoise(double x, double y, std::uint64_t key);

/// Fractal sum of `octaves` value-noise layers from `wavelength` [m] down, each half the size of
/// the one before and `gain` times its amplitude; layers shorter than ~2 footprints fade out (to
/// their mean, 0). Scaled to unit total power: about 0.4 standard deviation when all layers show.
float fractalNoise(double x, double y, std::uint64_t key, double wavelength, int octaves, double footprint,
                   float gain = 0.5f);

/// Fraction of the footprint [x - f/2, x + f/2] covered by the interval [a, b] (a box filter).
double coverage(double x, double a, double b, double footprint);

}  // namespace listereo::sim
