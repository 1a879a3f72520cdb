#include "listereo/sim/bvh.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace listereo::sim {
namespace {

constexpr int kLeafSize = 2;   // nodes with more primitives are split where the SAH says it pays
constexpr int kMaxDepth = 128;  // traversal stack (a SAH tree over a street is far shallower)
constexpr int kBins = 16;

typedef float V4 __attribute__((vector_size(16)));
inline V4 load(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline V4 vmax(V4 a, V4 b) { return a > b ? a : b; }
inline V4 vmin(V4 a, V4 b) { return a < b ? a : b; }

double area(const Vec3& lo, const Vec3& hi) {
  const Vec3 e = (hi - lo).cwiseMax(0.0);
  return 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x());
}

int binOf(double c, double lo, double scale) { return std::min(kBins - 1, static_cast<int>((c - lo) * scale)); }

// Float bounds that contain the double ones: float rounding plus a 1 mm pad.
constexpr double kPad = 1e-3;  // [m]
float floatBelow(double v) { return static_cast<float>(v - kPad - 1e-6 * std::abs(v)); }
float floatAbove(double v) { return static_cast<float>(v + kPad + 1e-6 * std::abs(v)); }

}  // namespace

Bvh::Bvh(std::vector<Primitive> primitives) : prims_(std::move(primitives)) {
  if (prims_.empty()) return;
  std::vector<Vec3> centres(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    Vec3 lo, hi;
    prims_[i].bounds(lo, hi);
    centres[i] = 0.5 * (lo + hi);
  }
  binary_.reserve(2 * prims_.size());
  build(0, static_cast<int>(prims_.size()), centres);
  root_is_leaf_ = binary_[0].count > 0;
  if (!root_is_leaf_) collapse(0, 0);
  binary_.clear();
  binary_.shrink_to_fit();
}

int Bvh::build(int begin, int end, std::vector<Vec3>& centres) {
  const int index = static_cast<int>(binary_.size());
  binary_.emplace_back();
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  Vec3 clo = lo, chi = hi;
  for (int i = begin; i < end; ++i) {
    Vec3 blo, bhi;
    prims_[i].bounds(blo, bhi);
    lo = lo.cwiseMin(blo);
    hi = hi.cwiseMax(bhi);
    clo = clo.cwiseMin(centres[i]);
    chi = chi.cwiseMax(centres[i]);
  }
  binary_[index].lo = lo;
  binary_[index].hi = hi;
  const int n = end - begin;
  int axis = -1, split_bin = 0;
  if (n > kLeafSize) chooseSplit(begin, end, centres, clo, chi, area(lo, hi), axis, split_bin);
  if (axis < 0) {
    binary_[index].first = begin;
    binary_[index].count = n;
    return index;
  }
  // Stable partition of primitives and their centres by bin, so that the build is deterministic.
  const double scale = kBins / (chi[axis] - clo[axis]);
  std::vector<Primitive> p;
  std::vector<Vec3> c;
  p.reserve(n);
  c.reserve(n);
  for (int pass = 0; pass < 2; ++pass)
    for (int i = begin; i < end; ++i) {
      const bool left = binOf(centres[i][axis], clo[axis], scale) < split_bin;
      if (left == (pass == 0)) {
        p.push_back(prims_[i]);
        c.push_back(centres[i]);
      }
    }
  int mid = begin;
  for (int i = begin; i < end; ++i) mid += binOf(centres[i][axis], clo[axis], scale) < split_bin ? 1 : 0;
  std::copy(p.begin(), p.end(), prims_.begin() + begin);
  std::copy(c.begin(), c.end(), centres.begin() + begin);
  build(begin, mid, centres);
  const int second = build(mid, end, centres);
  binary_[index].first = second;
  binary_[index].count = 0;
  return index;
}

void Bvh::chooseSplit(int begin, int end, const std::vector<Vec3>& centres, const Vec3& clo, const Vec3& chi,
                      double parent_area, int& best_axis, int& best_bin) const {
  // Binned surface area heuristic: cost of a split = traversal + sum over children of
  // (area ratio * primitives); a leaf costs its primitive count.
  constexpr double kTraversalCost = 1.0;
  double best = end - begin;
  best_axis = -1;
  for (int a = 0; a < 3; ++a) {
    const double extent = chi[a] - clo[a];
    if (!(extent > 0)) continue;
    const double scale = kBins / extent;
    int count[kBins] = {};
    Vec3 blo[kBins], bhi[kBins];
    for (int k = 0; k < kBins; ++k) {
      blo[k] = Vec3::Constant(std::numeric_limits<double>::infinity());
      bhi[k] = -blo[k];
    }
    for (int i = begin; i < end; ++i) {
      const int k = binOf(centres[i][a], clo[a], scale);
      Vec3 plo, phi;
      prims_[i].bounds(plo, phi);
      ++count[k];
      blo[k] = blo[k].cwiseMin(plo);
      bhi[k] = bhi[k].cwiseMax(phi);
    }
    // Right-to-left sweep stores the right side's area and count for each split.
    double right_area[kBins] = {};
    int right_count[kBins] = {};
    Vec3 rlo = Vec3::Constant(std::numeric_limits<double>::infinity()), rhi = -rlo;
    int rc = 0;
    for (int k = kBins - 1; k > 0; --k) {
      rc += count[k];
      if (count[k]) {
        rlo = rlo.cwiseMin(blo[k]);
        rhi = rhi.cwiseMax(bhi[k]);
      }
      right_count[k] = rc;
      right_area[k] = rc ? area(rlo, rhi) : 0;
    }
    Vec3 llo = Vec3::Constant(std::numeric_limits<double>::infinity()), lhi = -llo;
    int lc = 0;
    for (int k = 1; k < kBins; ++k) {
      lc += count[k - 1];
      if (count[k - 1]) {
        llo = llo.cwiseMin(blo[k - 1]);
        lhi = lhi.cwiseMax(bhi[k - 1]);
      }
      if (lc == 0 || right_count[k] == 0) continue;
      const double cost = kTraversalCost + (area(llo, lhi) * lc + right_area[k] * right_count[k]) / parent_area;
      if (cost < best) {
        best = cost;
        best_axis = a;
        best_bin = k;
      }
    }
  }
}

int Bvh::collapse(int node, int depth) {
  // Each level can leave three entries on the traversal stack.
  if (depth >= kMaxDepth) throw std::runtime_error("Bvh: tree deeper than " + std::to_string(kMaxDepth) + " levels");
  // Open the largest inner child until four children are gathered.
  std::vector<int> kids = {node + 1, binary_[node].first};
  while (kids.size() < 4) {
    int best = -1;
    double best_area = -1;
    for (std::size_t k = 0; k < kids.size(); ++k) {
      const BinaryNode& n = binary_[kids[k]];
      if (n.count == 0 && area(n.lo, n.hi) > best_area) {
        best_area = area(n.lo, n.hi);
        best = static_cast<int>(k);
      }
    }
    if (best < 0) break;
    const int open = kids[best];
    kids[best] = open + 1;
    kids.insert(kids.begin() + best + 1, binary_[open].first);
  }
  const int index = static_cast<int>(wide_.size());
  wide_.emplace_back();
  for (int k = 0; k < 4; ++k) {
    WideNode& w = wide_[index];
    if (k >= static_cast<int>(kids.size())) {
      for (int a = 0; a < 3; ++a) {
        w.lo[a][k] = 1.f;  // an empty box: never entered
        w.hi[a][k] = -1.f;
      }
      w.child[k] = -1;
      w.count[k] = 0;
      continue;
    }
    const BinaryNode& n = binary_[kids[k]];
    for (int a = 0; a < 3; ++a) {
      w.lo[a][k] = floatBelow(n.lo[a]);
      w.hi[a][k] = floatAbove(n.hi[a]);
    }
    w.count[k] = n.count;
    w.child[k] = n.count > 0 ? ~n.first : 0;
  }
  for (int k = 0; k < static_cast<int>(kids.size()); ++k)
    if (binary_[kids[k]].count == 0) {
      const int c = collapse(kids[k], depth + 1);
      wide_[index].child[k] = c;  // wide_ may have grown: index again
    }
  return index;
}

bool Bvh::intersect(const Ray& ray, double t_min, Hit& hit, int hint) const {
  if (prims_.empty()) return false;
  // A zero direction component would make 0 * inf = NaN in the slab test.
  Vec3 dir = ray.dir;
  for (int a = 0; a < 3; ++a)
    if (std::abs(dir[a]) < 1e-30) dir[a] = 1e-30;
  const Vec3 inv_dir = dir.cwiseInverse();
  bool found = false;
  // The hint (usually the neighbouring pixel's primitive) gives a tight t_max before the descent.
  if (hint >= 0 && hint < static_cast<int>(prims_.size()) && sim::intersect(prims_[hint], ray, inv_dir, t_min, hit)) {
    hit.primitive = hint;
    found = true;
  }
  auto leaf = [&](int first, int count) {
    for (int i = first; i < first + count; ++i)
      if (i != hint && sim::intersect(prims_[i], ray, inv_dir, t_min, hit)) {
        hit.primitive = i;
        found = true;
      }
  };
  if (root_is_leaf_) {
    leaf(0, static_cast<int>(prims_.size()));
    if (found) setSurfaceCoordinates(prims_[hit.primitive], ray, hit);
    return found;
  }
  const float o[3] = {static_cast<float>(ray.origin.x()), static_cast<float>(ray.origin.y()),
                      static_cast<float>(ray.origin.z())};
  const float inv[3] = {static_cast<float>(inv_dir.x()), static_cast<float>(inv_dir.y()),
                        static_cast<float>(inv_dir.z())};
  const bool neg[3] = {inv[0] < 0, inv[1] < 0, inv[2] < 0};
  const auto tmin_f = static_cast<float>(t_min);
  const V4 ox = V4{} + o[0], oy = V4{} + o[1], oz = V4{} + o[2];
  const V4 ix = V4{} + inv[0], iy = V4{} + inv[1], iz = V4{} + inv[2];
  const V4 tminv = V4{} + tmin_f;
  // Stack entries: a wide node (>= 0) or a leaf (~first, with count), and the entry distance,
  // so that a nearer hit found after the push discards the entry untested.
  struct Entry {
    int node, count;
    float t_entry;
  };
  Entry stack[kMaxDepth * 3];
  int top = 0;
  stack[top++] = {0, 0, tmin_f};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.t_entry > hit.t) continue;
    if (e.node < 0) {
      leaf(~e.node, e.count);
      continue;
    }
    const WideNode& w = wide_[e.node];
    const auto tmax_f = static_cast<float>(hit.t);
    // Slab test of the four children together (GCC/Clang vector extensions: SSE, NEON, ...);
    // the near bound per axis follows the ray's sign.
    const V4 ax = (load(neg[0] ? w.hi[0] : w.lo[0]) - ox) * ix, bx = (load(neg[0] ? w.lo[0] : w.hi[0]) - ox) * ix;
    const V4 ay = (load(neg[1] ? w.hi[1] : w.lo[1]) - oy) * iy, by = (load(neg[1] ? w.lo[1] : w.hi[1]) - oy) * iy;
    const V4 az = (load(neg[2] ? w.hi[2] : w.lo[2]) - oz) * iz, bz = (load(neg[2] ? w.lo[2] : w.hi[2]) - oz) * iz;
    const V4 tmaxv = V4{} + tmax_f;
    const V4 t0v = vmax(vmax(ax, ay), vmax(az, tminv));
    const V4 t1v = vmin(vmin(bx, by), vmin(bz, tmaxv));
    float t0[4], t1[4];
    std::memcpy(t0, &t0v, sizeof(t0));
    std::memcpy(t1, &t1v, sizeof(t1));
    // Push the hit children farthest first, so that the nearest is visited next.
    int order[4], n = 0;
    for (int k = 0; k < 4; ++k) {
      if (t0[k] > t1[k] || (w.child[k] < 0 && w.count[k] == 0)) continue;
      int j = n++;
      for (; j > 0 && t0[order[j - 1]] < t0[k]; --j) order[j] = order[j - 1];
      order[j] = k;
    }
    for (int j = 0; j < n; ++j) stack[top++] = {w.child[order[j]], w.count[order[j]], t0[order[j]]};
  }
  if (found) setSurfaceCoordinates(prims_[hit.primitive], ray, hit);
  return found;
}

}  // namespace listereo::sim
