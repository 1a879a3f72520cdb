// Ray casting against primitives, the BVH against brute force, and the portable random numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "listereo/sim/bvh.h"
#include "listereo/sim/primitives.h"
#include "listereo/sim/random.h"

using namespace listereo::sim;

namespace {

Ray ray(const Vec3& o, const Vec3& d) {
  Ray r;
  r.origin = o;
  r.dir = d;
  return r;
}

bool cast(const Primitive& p, const Ray& r, Hit& hit, double t_max = 1e9) {
  hit.t = t_max;
  if (!intersect(p, r, r.dir.cwiseInverse(), 1e-9, hit)) return false;
  setSurfaceCoordinates(p, r, hit);
  return true;
}

}  // namespace

TEST(SimPrimitives, BoxHitFromOutsideGivesEntryFaceAndFaceCoordinates) {
  const Primitive b = Primitive::box({2, -1, 0}, {4, 1, 3}, 7, 9);
  Hit h;
  ASSERT_TRUE(cast(b, ray({0, 0.5, 1}, {1, 0, 0}), h));
  EXPECT_DOUBLE_EQ(h.t, 2.0);
  EXPECT_EQ(h.normal, Vec3(-1, 0, 0));
  EXPECT_EQ(h.face, 0);
  EXPECT_EQ(h.material, 7);
  EXPECT_EQ(h.object, 9u);
  EXPECT_DOUBLE_EQ(h.u, 1.5);  // along y from the box corner
  EXPECT_DOUBLE_EQ(h.v, 1.0);  // up from the box bottom
  // From above onto the roof, and a ray that passes beside the box.
  ASSERT_TRUE(cast(b, ray({3, 0, 10}, {0, 0, -2}), h));
  EXPECT_DOUBLE_EQ(h.t, 3.5);  // t in units of |dir|
  EXPECT_EQ(h.normal, Vec3(0, 0, 1));
  EXPECT_FALSE(cast(b, ray({0, 1.5, 1}, {1, 0, 0}), h));
  // From inside a solid nothing is visible; a hit beyond t_max does not count.
  EXPECT_FALSE(cast(b, ray({3, 0, 1}, {1, 0, 0}), h));
  EXPECT_FALSE(cast(b, ray({0, 0, 1}, {1, 0, 0}), h, 1.5));
}

TEST(SimPrimitives, CylinderSideCapAndThinPole) {
  const Primitive pole = Primitive::cylinder({5, 0, 0}, 2, 4.0, 0.5, 1, 1);
  Hit h;
  ASSERT_TRUE(cast(pole, ray({0, 0, 2}, {1, 0, 0}), h));
  EXPECT_NEAR(h.t, 4.5, 1e-12);
  EXPECT_NEAR((h.normal - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_EQ(h.face, 0);
  EXPECT_NEAR(h.v, 2.0, 1e-12);
  ASSERT_TRUE(cast(pole, ray({5.2, 0.1, 10}, {0, 0, -1}), h));  // onto the top cap
  EXPECT_NEAR(h.t, 6.0, 1e-12);
  EXPECT_EQ(h.face, 1);
  EXPECT_EQ(h.normal, Vec3(0, 0, 1));
  EXPECT_FALSE(cast(pole, ray({0, 0, 4.5}, {1, 0, 0}), h));  // above it
  // A fence bar (1.2 cm radius) is still hit by a ray through its axis, missed 2 cm beside it.
  const Primitive bar = Primitive::cylinder({10, 3, 0}, 2, 1.0, 0.012, 1, 1);
  EXPECT_TRUE(cast(bar, ray({0, 3, 0.5}, {1, 0, 0}), h));
  EXPECT_FALSE(cast(bar, ray({0, 3.02, 0.5}, {1, 0, 0}), h));
  // A wheel: axis along y, seen from the side it shows its cap.
  const Primitive wheel = Primitive::cylinder({0, 1, 0.3}, 1, 0.2, 0.3, 1, 1);
  ASSERT_TRUE(cast(wheel, ray({0, -5, 0.3}, {0, 1, 0}), h));
  EXPECT_NEAR(h.t, 6.0, 1e-12);
  EXPECT_EQ(h.face, 1);
}

TEST(SimPrimitives, SphereAndGround) {
  const Primitive crown = Primitive::sphere({10, 0, 5}, 2.0, 3, 4);
  Hit h;
  ASSERT_TRUE(cast(crown, ray({0, 0, 5}, {1, 0, 0}), h));
  EXPECT_NEAR(h.t, 8.0, 1e-12);
  EXPECT_NEAR((h.normal - Vec3(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_FALSE(cast(crown, ray({0, 2.01, 5}, {1, 0, 0}), h));
  h.t = 1e9;
  ASSERT_TRUE(intersectGround(0.0, 5, ray({1, 2, 1.65}, {1, 0, -0.1}), 0, h));
  EXPECT_NEAR(h.t, 16.5, 1e-12);
  EXPECT_NEAR(h.u, 17.5, 1e-12);  // world x, y
  EXPECT_NEAR(h.v, 2.0, 1e-12);
  EXPECT_EQ(h.primitive, -1);
  h.t = 1e9;
  EXPECT_FALSE(intersectGround(0.0, 5, ray({0, 0, 1.65}, {1, 0, 0.1}), 0, h));  // looking up
}

TEST(SimPrimitives, RejectsDegenerateShapes) {
  EXPECT_THROW(Primitive::box({0, 0, 0}, {1, 0, 1}, 0, 0), std::invalid_argument);
  EXPECT_THROW(Primitive::cylinder({0, 0, 0}, 3, 1, 1, 0, 0), std::invalid_argument);
  EXPECT_THROW(Primitive::sphere({0, 0, 0}, 0, 0, 0), std::invalid_argument);
}

TEST(SimBvh, FindsTheSameNearestHitAsBruteForce) {
  // A street-like jumble: long thin boxes, poles, spheres, overlapping and nested.
  std::mt19937_64 gen(3);
  auto u = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1.0p-53; };
  std::vector<Primitive> prims;
  for (int i = 0; i < 600; ++i) {
    const Vec3 c(u(-100, 100), u(-15, 15), u(0, 8));
    switch (i % 3) {
      case 0: prims.push_back(Primitive::box(c, c + Vec3(u(0.05, 20), u(0.05, 5), u(0.05, 10)), 0, i)); break;
      case 1: prims.push_back(Primitive::cylinder(c, i % 2 ? 2 : 1, u(0.1, 6), u(0.01, 0.4), 0, i)); break;
      default: prims.push_back(Primitive::sphere(c, u(0.2, 3), 0, i)); break;
    }
  }
  const Bvh bvh(prims);
  int hits = 0;
  for (int k = 0; k < 4000; ++k) {
    const Ray r = ray({u(-60, 60), u(-4, 4), u(0.5, 3)}, {u(-1, 1), u(-1, 1), u(-0.5, 0.5)});
    Hit brute;
    brute.t = 500;
    bool any = false;
    for (const Primitive& p : prims) any |= intersect(p, r, r.dir.cwiseInverse(), 1e-6, brute);
    Hit fast;
    fast.t = 500;
    ASSERT_EQ(bvh.intersect(r, 1e-6, fast), any) << "ray " << k;
    if (!any) continue;
    ++hits;
    EXPECT_NEAR(fast.t, brute.t, 1e-9) << "ray " << k;
    EXPECT_EQ(fast.object, brute.object) << "ray " << k;
    // A hint (right or wrong) changes nothing but the speed.
    Hit hinted;
    hinted.t = 500;
    ASSERT_TRUE(bvh.intersect(r, 1e-6, hinted, k % static_cast<int>(prims.size())));
    EXPECT_EQ(hinted.object, fast.object);
    EXPECT_EQ(hinted.t, fast.t);
  }
  EXPECT_GT(hits, 1000);  // the comparison covered many hits
}

TEST(SimRandom, SameNumbersOnEveryStandardLibrary) {
  // mt19937_64 is fixed by the standard (its 10000th output is 9981545732273789042 for the
  // default seed); the conversions are ours, so these values hold everywhere.
  std::mt19937_64 reference;
  reference.discard(9999);
  EXPECT_EQ(reference(), 9981545732273789042ULL);
  Rng rng(5489);
  std::mt19937_64 engine(5489);
  EXPECT_EQ(rng.uniform(), static_cast<double>(engine() >> 11) * 0x1.0p-53);
  EXPECT_DOUBLE_EQ(rng.uniform(2.0, 4.0), 2.0 + 2.0 * (static_cast<double>(engine() >> 11) * 0x1.0p-53));
  // Stateless hashes: fixed functions of their inputs.
  EXPECT_EQ(hashMix(1, 2, 3, 4), hashMix(1, 2, 3, 4));
  EXPECT_NE(hashMix(1, 2, 3, 4), hashMix(1, 2, 4, 3));
}

TEST(SimRandom, DistributionsHaveTheirMoments) {
  Rng rng(11);
  double sum = 0, sum2 = 0;
  int lo = 0, hi = 0;
  constexpr int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal(1.0, 2.0);
    sum += x;
    sum2 += x * x;
    const int k = rng.uniformInt(-2, 2);
    ASSERT_GE(k, -2);
    ASSERT_LE(k, 2);
    lo += k == -2;
    hi += k == 2;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(var), 2.0, 0.02);
  EXPECT_NEAR(lo / double(n), 0.2, 0.01);  // both ends are reachable and as likely as the rest
  EXPECT_NEAR(hi / double(n), 0.2, 0.01);
  EXPECT_THROW(rng.uniformInt(3, 2), std::invalid_argument);
  double hsum = 0, hsum2 = 0;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const double z = hashToNormal(hashMix(7, i, 1), hashMix(7, i, 2));
    hsum += z;
    hsum2 += z * z;
  }
  EXPECT_NEAR(hsum / 1e5, 0.0, 0.02);
  EXPECT_NEAR(hsum2 / 1e5, 1.0, 0.02);
}
