#pragma once
/// @file A bounding volume hierarchy over primitives: the acceleration structure that keeps a
/// street of thousands of objects at a few box tests per ray.

#include <vector>

#include "listereo/sim/primitives.h"

namespace listereo::sim {

/// Built top-down as a binary tree with a binned surface area heuristic (Wald 2007), then
/// collapsed into a 4-wide tree whose four child boxes are tested together (single precision
/// with GCC/Clang vector extensions, i.e. SSE or NEON; bounds are padded by 1 mm so that float
/// rounding never loses a hit).
class Bvh {
 public:
  Bvh() = default;
  explicit Bvh(std::vector<Primitive> primitives);

  /// Nearest intersection with t in (t_min, hit.t); `hit.t` is the initial t_max. On a hit,
  /// hit.primitive is the index into primitives(). `hint`: a primitive to test first (e.g. the
  /// one the neighbouring pixel hit), which only speeds things up; -1 for none.
  bool intersect(const Ray& ray, double t_min, Hit& hit, int hint = -1) const;

  const std::vector<Primitive>& primitives() const { return prims_; }

 private:
  struct BinaryNode {
    Vec3 lo, hi;
    int first = 0;  ///< leaf: first primitive; inner: index of the second child (the first is next)
    int count = 0;  ///< leaf: number of primitives; 0 for inner nodes
  };
  /// Four children: lo/hi[axis][child]. child >= 0: a wide node; child < 0: a leaf holding
  /// count primitives from ~child; count == 0 with child < 0: an empty slot.
  struct WideNode {
    float lo[3][4], hi[3][4];
    int child[4];
    int count[4];
  };
  int build(int begin, int end, std::vector<Vec3>& centres);
  /// Best split axis and bin of [begin, end), or axis -1 when a leaf is cheaper.
  void chooseSplit(int begin, int end, const std::vector<Vec3>& centres, const Vec3& clo, const Vec3& chi,
                   double parent_area, int& axis, int& bin) const;
  int collapse(int binary_node, int depth);

  std::vector<Primitive> prims_;
  std::vector<BinaryNode> binary_;
  std::vector<WideNode> wide_;
  bool root_is_leaf_ = false;
};

}  // namespace listereo::sim
