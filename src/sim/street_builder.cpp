#include "street_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace listereo::sim {
namespace {

Material make(Pattern p, const Rgb& base, const Rgb& accent, float refl, float specular = 0, float shininess = 0,
              float dropout = 0) {
  Material m;
  m.pattern = p;
  m.base = base;
  m.accent = accent;
  m.lidar_reflectivity = refl;
  m.specular = specular;
  m.shininess = shininess;
  m.lidar_dropout = dropout;
  return m;
}

}  // namespace

StreetBuilder::StreetBuilder(StreetScene& scene) : scene_(scene) {
  scene_.object_velocity.assign(1, Vec3::Zero());  // object 0: the road
  base_.asphalt = material(make(Pattern::Asphalt, {0.27f, 0.27f, 0.28f}, {0.88f, 0.88f, 0.85f}, 0.18f));
  base_.paving = material(make(Pattern::Paving, {0.62f, 0.60f, 0.57f}, {0.38f, 0.38f, 0.37f}, 0.30f));
  base_.concrete = material(make(Pattern::Concrete, {0.66f, 0.66f, 0.64f}, {0.5f, 0.5f, 0.5f}, 0.35f));
  base_.metal = material(make(Pattern::Metal, {0.45f, 0.47f, 0.50f}, {0.3f, 0.3f, 0.3f}, 0.50f, 0.12f, 30.f));
  base_.rubber = material(make(Pattern::Rubber, {0.06f, 0.06f, 0.06f}, {0.06f, 0.06f, 0.06f}, 0.05f));
  base_.bark = material(make(Pattern::Bark, {0.30f, 0.22f, 0.15f}, {0.2f, 0.15f, 0.1f}, 0.30f));
  base_.car_glass = material(make(Pattern::Glass, {0.08f, 0.09f, 0.10f}, {0.08f, 0.09f, 0.10f}, 0.10f, 0.40f, 200.f, 0.5f));
  base_.sign = material(make(Pattern::Sign, {0.9f, 0.9f, 0.9f}, {0.5f, 0.5f, 0.52f}, 0.90f));
  base_.lamp = material(make(Pattern::Plain, {0.80f, 0.80f, 0.75f}, {0.8f, 0.8f, 0.75f}, 0.60f, 0.10f, 40.f));
  const Rgb leaves[3][2] = {{{0.35f, 0.50f, 0.18f}, {0.08f, 0.18f, 0.05f}},
                            {{0.45f, 0.55f, 0.22f}, {0.12f, 0.22f, 0.08f}},
                            {{0.28f, 0.42f, 0.20f}, {0.06f, 0.14f, 0.07f}}};
  for (int k = 0; k < 3; ++k)
    base_.foliage[k] = material(make(Pattern::Foliage, leaves[k][0], leaves[k][1], 0.45f, 0, 0, 0.05f));
}

std::uint16_t StreetBuilder::material(const Material& m) {
  if (scene_.materials.size() >= std::numeric_limits<std::uint16_t>::max())
    throw std::length_error("StreetBuilder: more than 65535 materials (street too long)");
  scene_.materials.push_back(m);
  return static_cast<std::uint16_t>(scene_.materials.size() - 1);
}

std::uint32_t StreetBuilder::object(const Vec3& velocity) {
  scene_.object_velocity.push_back(velocity);
  return static_cast<std::uint32_t>(scene_.object_velocity.size() - 1);
}

void StreetBuilder::box(const Vec3& lo, const Vec3& hi, std::uint16_t m, std::uint32_t obj) {
  scene_.primitives.push_back(Primitive::box(lo, hi, m, obj));
}

void StreetBuilder::longBox(const Vec3& lo, const Vec3& hi, std::uint16_t m, double piece) {
  const std::uint32_t obj = object();
  const int n = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / piece)));
  for (int k = 0; k < n; ++k) {
    Vec3 a = lo, b = hi;
    a.x() = lo.x() + (hi.x() - lo.x()) * k / n;
    b.x() = lo.x() + (hi.x() - lo.x()) * (k + 1) / n;
    box(a, b, m, obj);
  }
}

void StreetBuilder::building(double x0, double x1, int side, double facade_y, double depth, double height,
                             std::uint16_t facade, bool awning) {
  const std::uint32_t obj = object();
  const double y_near = side * facade_y, y_far = side * (facade_y + depth);
  box({x0, std::min(y_near, y_far), 0}, {x1, std::max(y_near, y_far), height}, facade, obj);
  if (awning && x1 - x0 > 4) {
    const double y_out = side * (facade_y - 1.3);
    box({x0 + 1.0, std::min(y_near, y_out), 2.8}, {x1 - 1.0, std::max(y_near, y_out), 2.9}, base_.metal, obj);
  }
}

void StreetBuilder::car(double x, double y, int dir, const CarShape& s, std::uint16_t paint, const Vec3& velocity) {
  const std::uint32_t obj = object(velocity);
  const double hl = 0.5 * s.length, hw = 0.5 * s.width, r = s.wheel_radius;
  const double front = x + dir * hl;
  if (s.van) {
    box({x - hl, y - hw, 0.30}, {x + hl, y + hw, s.cabin_top}, paint, obj);
    // Windscreen and the cab's side windows stand 1 cm proud of the body.
    const double f0 = std::min(front, front + dir * 0.01), f1 = std::max(front, front + dir * 0.01);
    box({f0, y - hw + 0.1, 1.2}, {f1, y + hw - 0.1, s.cabin_top - 0.2}, base_.car_glass, obj);
    const double c0 = std::min(front - dir * 1.2, front - dir * 0.2), c1 = std::max(front - dir * 1.2, front - dir * 0.2);
    box({c0, y - hw - 0.01, 1.2}, {c1, y + hw + 0.01, s.cabin_top - 0.3}, base_.car_glass, obj);
  } else {
    box({x - hl, y - hw, 0.28}, {x + hl, y + hw, s.body_top}, paint, obj);
    // Glass cabin, set back from the bonnet, under a painted roof.
    const double cabin = 0.5 * s.length, cx = x - dir * 0.08 * s.length;
    box({cx - 0.5 * cabin, y - hw + 0.06, s.body_top}, {cx + 0.5 * cabin, y + hw - 0.06, s.cabin_top}, base_.car_glass, obj);
    box({cx - 0.5 * cabin + 0.15, y - hw + 0.10, s.cabin_top - 0.02}, {cx + 0.5 * cabin - 0.15, y + hw - 0.10, s.cabin_top + 0.04},
        paint, obj);
  }
  for (const double ax : {x - hl + 0.8, x + hl - 0.8})
    for (const double wy : {y - hw - 0.02, y + hw - 0.22})
      scene_.primitives.push_back(Primitive::cylinder({ax, wy, r}, 1, 0.24, r, base_.rubber, obj));
}

void StreetBuilder::tree(double x, double y, double trunk_height, double trunk_radius, double crown_radius,
                         bool second_crown, int foliage) {
  const std::uint32_t obj = object();
  const std::uint16_t leaves = base_.foliage[std::clamp(foliage, 0, 2)];
  scene_.primitives.push_back(Primitive::cylinder({x, y, 0}, 2, trunk_height + 0.5 * crown_radius, trunk_radius, base_.bark, obj));
  scene_.primitives.push_back(Primitive::sphere({x, y, trunk_height + 0.6 * crown_radius}, crown_radius, leaves, obj));
  if (second_crown)
    scene_.primitives.push_back(
        Primitive::sphere({x + 0.5 * crown_radius, y, trunk_height + 1.0 * crown_radius}, 0.7 * crown_radius, leaves, obj));
}

void StreetBuilder::lamp(double x, double y, int side, double height, double arm) {
  const std::uint32_t obj = object();
  scene_.primitives.push_back(Primitive::cylinder({x, y, 0}, 2, height, 0.07, base_.metal, obj));
  const double y_end = y - side * arm;
  box({x - 0.03, std::min(y, y_end), height - 0.08}, {x + 0.03, std::max(y, y_end), height - 0.02}, base_.metal, obj);
  box({x - 0.25, y_end - 0.15, height - 0.2}, {x + 0.25, y_end + 0.15, height - 0.06}, base_.lamp, obj);
}

void StreetBuilder::sign(double x, double y, int facing) {
  const std::uint32_t obj = object();
  scene_.primitives.push_back(Primitive::cylinder({x, y, 0}, 2, 2.3, 0.035, base_.metal, obj));
  const double px = x + facing * 0.05;
  box({std::min(px, px + facing * 0.03), y - 0.3, 2.0}, {std::max(px, px + facing * 0.03), y + 0.3, 2.6}, base_.sign, obj);
}

void StreetBuilder::fence(double x0, double x1, double y, double height) {
  const std::uint32_t obj = object();
  for (double x = x0; x <= x1; x += 0.12)
    scene_.primitives.push_back(Primitive::cylinder({x, y, 0}, 2, height, 0.012, base_.metal, obj));
  box({x0 - 0.02, y - 0.02, height - 0.04}, {x1 + 0.02, y + 0.02, height}, base_.metal, obj);
  box({x0 - 0.02, y - 0.02, 0.10}, {x1 + 0.02, y + 0.02, 0.14}, base_.metal, obj);
}

void StreetBuilder::bollard(double x, double y) {
  scene_.primitives.push_back(Primitive::cylinder({x, y, 0}, 2, 0.9, 0.06, base_.metal, object()));
}

}  // namespace listereo::sim
