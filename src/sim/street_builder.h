#pragma once
// Shapes of the street's objects, each made of boxes, cylinders and spheres (internal to src/sim).

#include <cstdint>

#include "listereo/sim/street_scene.h"

namespace listereo::sim {

/// Dimensions of a car or van [m].
struct CarShape {
  double length = 4.4, width = 1.8;
  double body_top = 0.95, cabin_top = 1.45;  ///< heights above the road
  double wheel_radius = 0.31;
  bool van = false;  ///< one tall box with a windscreen (large texture-less sides)
};

/// The shared materials of a street (per-object colours are added on top).
struct BaseMaterials {
  std::uint16_t asphalt, paving, concrete, metal, rubber, bark, car_glass, sign, lamp;
  std::uint16_t foliage[3];
};

class StreetBuilder {
 public:
  explicit StreetBuilder(StreetScene& scene);

  std::uint16_t material(const Material& m);
  const BaseMaterials& base() const { return base_; }

  /// A new object id; `velocity` [m/s] moves all of its primitives.
  std::uint32_t object(const Vec3& velocity = Vec3::Zero());
  void box(const Vec3& lo, const Vec3& hi, std::uint16_t material, std::uint32_t object);
  /// A long box cut into pieces of at most `piece` along x, so that the BVH stays tight.
  void longBox(const Vec3& lo, const Vec3& hi, std::uint16_t material, double piece = 20.0);

  /// Building block between x0 and x1 whose façade faces the street at |y| = facade_y.
  /// `side` is +1 (left, y > 0) or -1 (right). An awning adds a thin overhang at shop height.
  void building(double x0, double x1, int side, double facade_y, double depth, double height,
                std::uint16_t facade, bool awning);
  /// A car centred at (x, y) facing +x (dir = +1) or -x (dir = -1).
  void car(double x, double y, int dir, const CarShape& shape, std::uint16_t paint,
           const Vec3& velocity = Vec3::Zero());
  void tree(double x, double y, double trunk_height, double trunk_radius, double crown_radius, bool second_crown,
            int foliage);
  /// Street lamp whose arm reaches `arm` metres towards the road (sign of `side` flipped).
  void lamp(double x, double y, int side, double height, double arm);
  /// Round sign on a thin post; the plate faces -x when facing = -1, +x when +1.
  void sign(double x, double y, int facing);
  /// Railing of thin vertical bars (2.4 cm) along x between x0 and x1.
  void fence(double x0, double x1, double y, double height);
  void bollard(double x, double y);

 private:
  StreetScene& scene_;
  BaseMaterials base_{};
};

}  // namespace listereo::sim
