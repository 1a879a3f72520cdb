#pragma once
/// @file Analytic ray casting against the primitives that streets are built from: axis-aligned
/// boxes, axis-aligned capped cylinders, spheres and one infinite plane (the road).
/// World frame: x along the street, y to the left, z up [m].

#include <cstdint>

#include <Eigen/Core>

namespace listereo::sim {

using Vec3 = Eigen::Vector3d;

/// A ray origin + t * dir. `dir` need not be unit length: t is then in units of |dir|, which
/// lets a camera ray with dir.z_cam = 1 return the depth itself.
struct Ray {
  Vec3 origin = Vec3::Zero();
  Vec3 dir = Vec3::UnitX();
};

enum class Shape : std::uint8_t { Box, Cylinder, Sphere };

/// One solid. Box: corners `lo` < `hi`. Cylinder: axis from `lo` to `hi` (they differ along
/// `axis` only) with `radius`, capped at both ends. Sphere: centre `lo`, `radius`.
struct Primitive {
  Shape shape = Shape::Box;
  std::uint8_t axis = 2;        ///< cylinder axis: 0 = x, 1 = y, 2 = z
  std::uint16_t material = 0;   ///< index into StreetScene::materials
  std::uint32_t object = 0;     ///< which object it belongs to (texture variation, moving cars)
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  double radius = 0;            ///< [m]

  static Primitive box(const Vec3& lo, const Vec3& hi, std::uint16_t material, std::uint32_t object);
  static Primitive cylinder(const Vec3& base, int axis, double length, double radius, std::uint16_t material,
                            std::uint32_t object);
  static Primitive sphere(const Vec3& centre, double radius, std::uint16_t material, std::uint32_t object);

  void bounds(Vec3& bmin, Vec3& bmax) const;
  void translate(const Vec3& offset);
};

/// The nearest intersection found so far.
struct Hit {
  double t = 0;                     ///< ray parameter (depth for camera rays)
  Vec3 normal = Vec3::UnitZ();      ///< unit, facing the ray origin
  double u = 0, v = 0;              ///< surface coordinates [m] (texture space, relative to the primitive)
  std::uint16_t material = 0;
  std::uint32_t object = 0;
  std::uint8_t face = 0;            ///< box: 0..5 = -x,+x,-y,+y,-z,+z; cylinder: 0 side, 1 cap; sphere: 0
  std::int32_t primitive = -1;      ///< index in the BVH that found it; -1 for the road plane
};

/// Intersects `p` with the ray for t in (t_min, hit.t); on success overwrites `hit` (all but
/// u, v) and returns true. `inv_dir` is 1/ray.dir per component (shared by many tests).
bool intersect(const Primitive& p, const Ray& ray, const Vec3& inv_dir, double t_min, Hit& hit);

/// Fills hit.u, hit.v for the final hit on `p` (deferred: most candidate hits lose to nearer ones).
void setSurfaceCoordinates(const Primitive& p, const Ray& ray, Hit& hit);

/// The horizontal plane z = height, seen from either side (the road surface).
bool intersectGround(double height, std::uint16_t material, const Ray& ray, double t_min, Hit& hit);

}  // namespace listereo::sim
