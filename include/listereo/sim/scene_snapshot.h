#pragma once
/// @file The street frozen at one instant: moving cars placed, a BVH built, rays cast.
/// Cameras and LiDAR of one frame share one snapshot (the scan does not model the motion
/// of the scene or of the vehicle during a revolution).

#include "listereo/sim/bvh.h"
#include "listereo/sim/street_scene.h"

namespace listereo::sim {

class SceneSnapshot {
 public:
  /// @param time [s] since the start of the sequence. Moving cars drive in and out of the
  ///        street through its end walls; parts behind a wall are left out.
  SceneSnapshot(const StreetScene& scene, double time);

  /// Nearest surface with t in (t_min, t_max): the road plane or a primitive. False: sky.
  /// `hint`: hit.primitive of a neighbouring ray (tested first, which only saves time), or -1.
  bool cast(const Ray& ray, double t_min, double t_max, Hit& hit, int hint = -1) const;

  const StreetScene& scene() const { return *scene_; }
  /// The pattern sample of a hit (see sampleSurface).
  SurfaceSample surface(const Hit& hit, double footprint, bool colour) const {
    return sampleSurface(scene_->materials[hit.material], hit, scene_->road, footprint, colour);
  }

 private:
  const StreetScene* scene_;
  Bvh bvh_;
};

}  // namespace listereo::sim
