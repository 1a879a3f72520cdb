// Where things go on the street: the layout drawn from the seed. Shapes are in street_builder.cpp.
#include "listereo/sim/street_scene.h"

#include <cmath>
#include <stdexcept>

#include "listereo/sim/random.h"
#include "street_builder.h"

namespace listereo::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Rgb pick(Rng& rng, std::initializer_list<Rgb> palette) {
  const int k = rng.uniformInt(0, static_cast<int>(palette.size()) - 1);
  return *(palette.begin() + k);
}

Rgb jitter(Rng& rng, const Rgb& c, double amount) {
  return (c * static_cast<float>(1.0 + rng.uniform(-amount, amount))).cwiseMin(1.f);
}

// A façade material: brick, render, plain paint (texture-less), blank wall or glass.
Material facade(Rng& rng) {
  Material m;
  m.cell_w = static_cast<float>(rng.uniform(2.6, 3.6));
  m.cell_h = static_cast<float>(rng.uniform(3.0, 3.4));
  m.window_w = static_cast<float>(rng.uniform(1.0, 1.5));
  m.window_h = static_cast<float>(rng.uniform(1.3, 1.7));
  m.lidar_reflectivity = static_cast<float>(rng.uniform(0.25, 0.45));
  const double style = rng.uniform();
  if (style < 0.30) {
    m.pattern = Pattern::Brick;
    m.base = jitter(rng, pick(rng, {{0.55f, 0.26f, 0.18f}, {0.62f, 0.36f, 0.25f}, {0.45f, 0.21f, 0.16f}, {0.70f, 0.56f, 0.42f}}), 0.1);
    m.accent = {0.72f, 0.70f, 0.64f};
  } else if (style < 0.62) {
    m.pattern = Pattern::Plaster;
    m.base = jitter(rng, pick(rng, {{0.86f, 0.80f, 0.64f}, {0.90f, 0.86f, 0.55f}, {0.74f, 0.74f, 0.72f},
                                    {0.85f, 0.62f, 0.52f}, {0.66f, 0.76f, 0.84f}}), 0.08);
    m.accent = {0.93f, 0.93f, 0.90f};
  } else if (style < 0.75) {
    m.pattern = Pattern::Plain;  // smooth paint: texture-less between the windows
    m.base = jitter(rng, {0.90f, 0.90f, 0.87f}, 0.05);
    m.accent = {0.35f, 0.35f, 0.37f};
  } else if (style < 0.83) {
    m.pattern = Pattern::Plain;  // a blank wall: no windows, no texture
    m.base = jitter(rng, pick(rng, {{0.88f, 0.87f, 0.82f}, {0.70f, 0.70f, 0.70f}}), 0.05);
    m.cell_w = m.cell_h = m.window_w = m.window_h = 0;
  } else {
    m.pattern = Pattern::Glass;  // office block: glossy panes between mullions
    m.base = jitter(rng, pick(rng, {{0.18f, 0.26f, 0.30f}, {0.22f, 0.24f, 0.22f}, {0.25f, 0.22f, 0.18f}}), 0.1);
    m.accent = {0.28f, 0.28f, 0.30f};
    m.cell_w = static_cast<float>(rng.uniform(1.2, 1.8));
    m.specular = 0.55f;
    m.shininess = 150.f;
    m.lidar_dropout = 0.6f;
    m.lidar_reflectivity = 0.15f;
  }
  return m;
}

Material carPaint(Rng& rng) {
  Material m;
  m.pattern = Pattern::Paint;
  m.base = jitter(rng, pick(rng, {{0.85f, 0.85f, 0.85f}, {0.55f, 0.56f, 0.58f}, {0.05f, 0.05f, 0.06f},
                                  {0.60f, 0.06f, 0.05f}, {0.08f, 0.16f, 0.45f}, {0.10f, 0.28f, 0.15f},
                                  {0.30f, 0.30f, 0.32f}}), 0.05);
  m.specular = static_cast<float>(rng.uniform(0.12, 0.25));
  m.shininess = 80.f;
  m.lidar_reflectivity = 0.2f + 0.5f * m.base.mean();
  return m;
}

CarShape carShape(Rng& rng, bool van) {
  CarShape s;
  s.van = van;
  if (van) {
    s.length = rng.uniform(4.9, 5.6);
    s.width = rng.uniform(1.9, 2.05);
    s.cabin_top = rng.uniform(2.0, 2.4);
  } else {
    s.length = rng.uniform(3.9, 4.8);
    s.width = rng.uniform(1.7, 1.9);
    s.body_top = rng.uniform(0.85, 1.0);
    s.cabin_top = s.body_top + rng.uniform(0.42, 0.55);
  }
  return s;
}

bool nearCrosswalk(const RoadMarkings& road, double x0, double x1) {
  for (const double c : road.crosswalks)
    if (x1 > c - road.crosswalk_length && x0 < c + road.crosswalk_length) return true;
  return false;
}

}  // namespace

StreetScene generateStreet(std::uint64_t seed, const StreetOptions& o) {
  if (!(o.x_end > o.x_begin + 50))
    throw std::invalid_argument("generateStreet: the street must be longer than 50 m (x_begin " +
                                std::to_string(o.x_begin) + ", x_end " + std::to_string(o.x_end) + ")");
  if (!(o.ego_speed > 0) || !(o.duration > 0))
    throw std::invalid_argument("generateStreet: ego_speed and duration must be positive");
  Rng rng(hashMix(seed, 0x57EE7));
  StreetScene scene;
  scene.x_begin = o.x_begin;
  scene.x_end = o.x_end;
  StreetBuilder b(scene);
  const BaseMaterials& base = b.base();

  // Cross-section [m]: two driving lanes, a parking lane each side, curbs, sidewalks.
  RoadMarkings& road = scene.road;
  road.lane_width = rng.uniform(3.0, 3.6);
  const double parking = rng.uniform(2.0, 2.4);
  scene.curb_y = road.lane_width + parking;
  scene.ego_lane_y = -0.5 * road.lane_width;
  scene.road_material = base.asphalt;
  for (double c = rng.uniform(30, 80); c < o.x_end - 10; c += rng.uniform(80, 160)) road.crosswalks.push_back(c);

  Lighting& light = scene.lighting;
  const double sun_az = rng.uniform(0, 2 * kPi), sun_el = rng.uniform(25, 60) * kPi / 180;
  light.sun_dir = Vec3(std::cos(sun_el) * std::cos(sun_az), std::cos(sun_el) * std::sin(sun_az), std::sin(sun_el));
  light.cloud_cover = static_cast<float>(rng.uniform(0.1, 0.7));
  light.key = rng.next();

  const double h_min = rng.uniform(6, 10), h_max = h_min + rng.uniform(4, 15);
  const double parked_density = rng.uniform(0.5, 0.9);
  const double x_lo = o.x_begin - 5, x_hi = o.x_end + 5;

  for (const int side : {-1, 1}) {
    const double walk = rng.uniform(2.5, 4.5);
    const double facade_y = scene.curb_y + walk;
    // Curb stone, then the sidewalk slab 12 cm above the road.
    const double c0 = side * scene.curb_y, c1 = side * (scene.curb_y + 0.25), c2 = side * facade_y;
    b.longBox({x_lo, std::min(c0, c1), 0}, {x_hi, std::max(c0, c1), 0.13}, base.concrete);
    b.longBox({x_lo, std::min(c1, c2), 0}, {x_hi, std::max(c1, c2), 0.12}, base.paving);

    for (double x = x_lo; x < x_hi;) {
      const double width = rng.uniform(8, 24);
      if (rng.chance(0.12)) {  // an alley: the backdrop row shows through
        x += rng.uniform(3, 6);
        continue;
      }
      const double setback = rng.chance(0.3) ? rng.uniform(0.8, 2.5) : 0.0;
      const double x1 = std::min(x + width, x_hi);
      b.building(x, x1, side, facade_y + setback, 12.0, rng.uniform(h_min, h_max), b.material(facade(rng)),
                 setback == 0 && rng.chance(0.2));
      ++scene.buildings;
      if (setback > 1.0 && rng.chance(0.4)) b.fence(x + 0.5, std::min(x1 - 0.5, x + 12.0), side * (facade_y + 0.2), 1.0);
      x = x1;
    }
    Material back = facade(rng);
    back.pattern = Pattern::Plaster;
    b.longBox({x_lo, side > 0 ? facade_y + 15 : -(facade_y + 21), 0},
              {x_hi, side > 0 ? facade_y + 21 : -(facade_y + 15), rng.uniform(12, 20)}, b.material(back), 25.0);

    // Parked cars face the traffic of their side: +x on the right (y < 0), -x on the left.
    for (double x = o.x_begin; x < o.x_end;) {
      if (!rng.chance(parked_density)) {
        x += rng.uniform(5, 15);
        continue;
      }
      const CarShape shape = carShape(rng, rng.chance(0.12));
      if (!nearCrosswalk(road, x, x + shape.length)) {
        b.car(x + 0.5 * shape.length, side * (road.lane_width + 0.5 * parking), -side, shape, b.material(carPaint(rng)));
        ++scene.parked_cars;
      }
      x += shape.length + rng.uniform(0.6, 2.5);
    }

    if (rng.chance(0.7)) {
      const double spacing = rng.uniform(8, 14);
      for (double x = o.x_begin + rng.uniform(0, spacing); x < o.x_end; x += spacing * rng.uniform(0.8, 1.2)) {
        const double trunk = rng.uniform(2.2, 3.5), crown = rng.uniform(1.4, 2.6);
        const bool second = rng.chance(0.6);
        const int leaves = rng.uniformInt(0, 2);
        if (nearCrosswalk(road, x - 3, x + 3)) continue;
        b.tree(x, side * (scene.curb_y + 1.0), trunk, rng.uniform(0.12, 0.25), crown, second, leaves);
        ++scene.trees;
      }
    }
    for (double x = o.x_begin + rng.uniform(0, 30); x < o.x_end; x += rng.uniform(25, 35))
      b.lamp(x, side * (scene.curb_y + 0.45), side, rng.uniform(6, 7.5), 1.5);
    for (double x = o.x_begin + rng.uniform(10, 60); x < o.x_end; x += rng.uniform(40, 90))
      b.sign(x + 2.0, side * (scene.curb_y + 0.3), side);  // faces the traffic coming towards it
    for (const double c : road.crosswalks)
      for (double x = c - 3.5; x <= c + 3.5; x += 1.4) b.bollard(x, side * (scene.curb_y + 0.35));
  }

  // Street ends: walls across the street just outside [x_begin, x_end] keep every ray bounded.
  const double y_wall = scene.curb_y + 30;
  Material end = facade(rng);
  end.pattern = Pattern::Brick;
  end.base = {0.55f, 0.30f, 0.22f};
  end.accent = {0.72f, 0.70f, 0.64f};
  const std::uint16_t end_material = b.material(end);
  b.box({o.x_begin - 4, -y_wall, 0}, {o.x_begin - 3, y_wall, 20}, end_material, b.object());
  b.box({o.x_end + 3, -y_wall, 0}, {o.x_end + 4, y_wall, 20}, end_material, b.object());

  // Oncoming traffic in the left lane, one speed so that cars never run into each other.
  const double oncoming = rng.uniform(8, 13);
  for (double x = o.x_begin + rng.uniform(0, 20); x < o.x_end + oncoming * o.duration; x += rng.uniform(25, 60)) {
    b.car(x, 0.5 * road.lane_width, -1, carShape(rng, rng.chance(0.1)), b.material(carPaint(rng)), Vec3(-oncoming, 0, 0));
    ++scene.moving_cars;
  }
  // Two cars ahead in the ego lane, slightly faster than the ego vehicle: they pull away slowly.
  const double lead_speed = o.ego_speed * rng.uniform(1.0, 1.08);
  for (double x = rng.uniform(15, 30), k = 0; k < 2; ++k, x += rng.uniform(20, 40)) {
    b.car(x, scene.ego_lane_y, 1, carShape(rng, false), b.material(carPaint(rng)), Vec3(lead_speed, 0, 0));
    ++scene.moving_cars;
  }
  return scene;
}

}  // namespace listereo::sim
