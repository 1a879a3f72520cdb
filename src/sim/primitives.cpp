#include "listereo/sim/primitives.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace listereo::sim {
namespace {

// Cylinder cross-section axes: for axis a, the two other axes in a fixed order.
constexpr int kOther[3][2] = {{1, 2}, {0, 2}, {0, 1}};

bool intersectBox(const Primitive& p, const Ray& ray, const Vec3& inv_dir, double t_min, Hit& hit) {
  double t0 = t_min, t1 = hit.t;
  int enter_axis = -1;
  bool enter_hi = false;
  for (int a = 0; a < 3; ++a) {
    double tn = (p.lo[a] - ray.origin[a]) * inv_dir[a];
    double tf = (p.hi[a] - ray.origin[a]) * inv_dir[a];
    bool hi_side = false;
    if (tn > tf) {
      std::swap(tn, tf);
      hi_side = true;
    }
    if (tn > t0) {
      t0 = tn;
      enter_axis = a;
      enter_hi = hi_side;
    }
    t1 = std::min(t1, tf);
    if (t0 > t1) return false;
  }
  if (enter_axis < 0) return false;  // origin inside the box (or entry before t_min): not visible
  hit.t = t0;
  hit.normal = Vec3::Zero();
  hit.normal[enter_axis] = enter_hi ? 1.0 : -1.0;
  hit.face = static_cast<std::uint8_t>(2 * enter_axis + (enter_hi ? 1 : 0));
  hit.material = p.material;
  hit.object = p.object;
  return true;
}

bool intersectCylinder(const Primitive& p, const Ray& ray, double t_min, Hit& hit) {
  const int a = p.axis, i = kOther[a][0], j = kOther[a][1];
  const double lo = p.lo[a], hi = p.hi[a];
  const double ox = ray.origin[i] - p.lo[i], oy = ray.origin[j] - p.lo[j];
  const double dx = ray.dir[i], dy = ray.dir[j];
  const double r2 = p.radius * p.radius;
  bool found = false;
  // Side: |o + t d|^2 = r^2 in the cross-section plane, nearer root first.
  const double qa = dx * dx + dy * dy;
  if (qa > 1e-18) {
    const double qb = ox * dx + oy * dy, qc = ox * ox + oy * oy - r2;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0) {
      const double t = (-qb - std::sqrt(disc)) / qa;
      const double h = ray.origin[a] + t * ray.dir[a];
      if (t > t_min && t < hit.t && h >= lo && h <= hi) {
        hit.t = t;
        hit.normal = Vec3::Zero();
        hit.normal[i] = (ox + t * dx) / p.radius;
        hit.normal[j] = (oy + t * dy) / p.radius;
        hit.face = 0;
        found = true;
      }
    }
  }
  // Caps: the disc at either end.
  if (std::abs(ray.dir[a]) > 1e-18) {
    for (const double plane : {lo, hi}) {
      const double t = (plane - ray.origin[a]) / ray.dir[a];
      if (t <= t_min || t >= hit.t) continue;
      const double cx = ox + t * dx, cy = oy + t * dy;
      if (cx * cx + cy * cy > r2) continue;
      hit.t = t;
      hit.normal = Vec3::Zero();
      hit.normal[a] = ray.dir[a] > 0 ? -1.0 : 1.0;
      hit.face = 1;
      found = true;
    }
  }
  if (found) {
    hit.material = p.material;
    hit.object = p.object;
  }
  return found;
}

bool intersectSphere(const Primitive& p, const Ray& ray, double t_min, Hit& hit) {
  const Vec3 oc = ray.origin - p.lo;
  const double qa = ray.dir.squaredNorm(), qb = oc.dot(ray.dir), qc = oc.squaredNorm() - p.radius * p.radius;
  const double disc = qb * qb - qa * qc;
  if (disc < 0) return false;
  const double t = (-qb - std::sqrt(disc)) / qa;
  if (t <= t_min || t >= hit.t) return false;
  hit.t = t;
  hit.normal = (oc + t * ray.dir) / p.radius;
  hit.face = 0;
  hit.material = p.material;
  hit.object = p.object;
  return true;
}

}  // namespace

Primitive Primitive::box(const Vec3& lo, const Vec3& hi, std::uint16_t material, std::uint32_t object) {
  if (!((lo.array() < hi.array()).all())) throw std::invalid_argument("Primitive::box: lo must be below hi on every axis");
  Primitive p;
  p.shape = Shape::Box;
  p.lo = lo;
  p.hi = hi;
  p.material = material;
  p.object = object;
  return p;
}

Primitive Primitive::cylinder(const Vec3& base, int axis, double length, double radius, std::uint16_t material,
                              std::uint32_t object) {
  if (axis < 0 || axis > 2 || !(length > 0) || !(radius > 0))
    throw std::invalid_argument("Primitive::cylinder: axis must be 0..2, length and radius positive");
  Primitive p;
  p.shape = Shape::Cylinder;
  p.axis = static_cast<std::uint8_t>(axis);
  p.lo = base;
  p.hi = base;
  p.hi[axis] += length;
  p.radius = radius;
  p.material = material;
  p.object = object;
  return p;
}

Primitive Primitive::sphere(const Vec3& centre, double radius, std::uint16_t material, std::uint32_t object) {
  if (!(radius > 0)) throw std::invalid_argument("Primitive::sphere: radius must be positive");
  Primitive p;
  p.shape = Shape::Sphere;
  p.lo = centre;
  p.hi = centre;
  p.radius = radius;
  p.material = material;
  p.object = object;
  return p;
}

void Primitive::bounds(Vec3& bmin, Vec3& bmax) const {
  switch (shape) {
    case Shape::Box:
      bmin = lo;
      bmax = hi;
      return;
    case Shape::Cylinder:
      bmin = lo;
      bmax = hi;
      for (const int k : kOther[axis]) {
        bmin[k] -= radius;
        bmax[k] += radius;
      }
      return;
    case Shape::Sphere:
      bmin = lo.array() - radius;
      bmax = lo.array() + radius;
      return;
  }
}

void Primitive::translate(const Vec3& offset) {
  lo += offset;
  hi += offset;
}

bool intersect(const Primitive& p, const Ray& ray, const Vec3& inv_dir, double t_min, Hit& hit) {
  switch (p.shape) {
    case Shape::Box: return intersectBox(p, ray, inv_dir, t_min, hit);
    case Shape::Cylinder: return intersectCylinder(p, ray, t_min, hit);
    case Shape::Sphere: return intersectSphere(p, ray, t_min, hit);
  }
  return false;
}

void setSurfaceCoordinates(const Primitive& p, const Ray& ray, Hit& hit) {
  const Vec3 local = ray.origin + hit.t * ray.dir - p.lo;
  switch (p.shape) {
    case Shape::Box:
      // Along the face horizontally, then up (z) where the face is vertical.
      if (hit.face >= 4) {
        hit.u = local.x();
        hit.v = local.y();
      } else {
        hit.u = hit.face < 2 ? local.y() : local.x();
        hit.v = local.z();
      }
      return;
    case Shape::Cylinder: {
      const int i = kOther[p.axis][0], j = kOther[p.axis][1];
      if (hit.face == 1) {  // cap: the disc's own coordinates
        hit.u = local[i];
        hit.v = local[j];
      } else {  // side: arc length around the axis, height along it
        hit.u = std::atan2(local[j], local[i]) * p.radius;
        hit.v = local[p.axis];
      }
      return;
    }
    case Shape::Sphere: {
      // Cube-map style: project along the dominant normal axis. Unlike longitude/latitude this
      // keeps the texture's scale everywhere (no pinching at the poles, no stretching at the limb).
      const Vec3 n = local.cwiseAbs();
      if (n.z() >= n.x() && n.z() >= n.y()) {
        hit.u = local.x();
        hit.v = local.y();
      } else {
        hit.u = n.x() >= n.y() ? local.y() : local.x();
        hit.v = local.z();
      }
      return;
    }
  }
}

bool intersectGround(double height, std::uint16_t material, const Ray& ray, double t_min, Hit& hit) {
  if (std::abs(ray.dir.z()) < 1e-18) return false;
  const double t = (height - ray.origin.z()) / ray.dir.z();
  if (t <= t_min || t >= hit.t) return false;
  hit.t = t;
  hit.normal = Vec3(0, 0, ray.dir.z() < 0 ? 1.0 : -1.0);
  hit.u = ray.origin.x() + t * ray.dir.x();
  hit.v = ray.origin.y() + t * ray.dir.y();
  hit.face = 5;
  hit.material = material;
  hit.object = 0;
  hit.primitive = -1;
  return true;
}

}  // namespace listereo::sim
