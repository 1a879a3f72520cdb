#include "listereo/sim/scene_snapshot.h"

namespace listereo::sim {
namespace {

std::vector<Primitive> placeAt(const StreetScene& scene, double time) {
  std::vector<Primitive> out;
  out.reserve(scene.primitives.size());
  for (Primitive p : scene.primitives) {
    const Vec3& v = scene.object_velocity.at(p.object);
    if (!v.isZero()) {
      p.translate(v * time);
      if (p.hi.x() < scene.x_begin - 3 || p.lo.x() > scene.x_end + 3) continue;  // behind an end wall
    }
    out.push_back(p);
  }
  return out;
}

}  // namespace

SceneSnapshot::SceneSnapshot(const StreetScene& scene, double time) : scene_(&scene), bvh_(placeAt(scene, time)) {}

bool SceneSnapshot::cast(const Ray& ray, double t_min, double t_max, Hit& hit, int hint) const {
  hit.t = t_max;
  bool found = intersectGround(0.0, scene_->road_material, ray, t_min, hit);
  found |= bvh_.intersect(ray, t_min, hit, hint);
  // Primitives report outward normals; a ray can only see the side that faces it.
  if (found && hit.normal.dot(ray.dir) > 0) hit.normal = -hit.normal;
  return found;
}

}  // namespace listereo::sim
