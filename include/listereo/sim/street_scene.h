#pragma once
/// @file A procedural street drawn from a seed: road with markings, curbs and sidewalks,
/// building façades on both sides, parked and moving cars, trees, lamp posts, signs, fences,
/// bollards, sky. World frame: x along the street, y to the left, z up [m]; road at z = 0.

#include <cstdint>
#include <vector>

#include "listereo/sim/lighting.h"
#include "listereo/sim/materials.h"
#include "listereo/sim/primitives.h"

namespace listereo::sim {

struct StreetScene {
  std::vector<Material> materials;
  std::vector<Primitive> primitives;   ///< everything, moving cars at their time-0 place
  std::vector<Vec3> object_velocity;   ///< per object id [m/s]; zero for static objects
  RoadMarkings road;
  Lighting lighting;
  std::uint16_t road_material = 0;
  double x_begin = 0, x_end = 0;  ///< the street runs between two end walls just outside [m]
  double curb_y = 0;              ///< |y| of both curbs [m]
  double ego_lane_y = 0;          ///< centre of the lane the ego vehicle drives in [m]
  int parked_cars = 0, moving_cars = 0, buildings = 0, trees = 0;  ///< what was placed (docs, tests)
};

struct StreetOptions {
  double x_begin = -60;   ///< [m] street start (the ego vehicle starts at x = 0)
  double x_end = 300;     ///< [m] street end
  double ego_speed = 9;   ///< [m/s]: the cars ahead in the ego lane drive a little faster
  double duration = 10;   ///< [s]: oncoming traffic is spawned to keep coming for this long
};

/// Same seed and options: the same street, primitive for primitive.
/// @throws std::invalid_argument when x_end <= x_begin + 50 or a speed or duration is not positive.
StreetScene generateStreet(std::uint64_t seed, const StreetOptions& options);

}  // namespace listereo::sim
