// Ray–sphere intersection and the sphere's texture mapping, against analytic answers.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <inkmat/scene/geometry.h>

namespace inkmat {
namespace {

constexpr double kTol = 1e-12;

void expect_near_vec(const Vec3& a, const Vec3& b, double tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_orthonormal_frame(const SurfaceHit& h, double tol = 1e-12) {
  EXPECT_NEAR(length(h.normal), 1.0, tol);
  EXPECT_NEAR(length(h.tangent), 1.0, tol);
  EXPECT_NEAR(length(h.bitangent), 1.0, tol);
  EXPECT_NEAR(dot(h.normal, h.tangent), 0.0, tol);
  EXPECT_NEAR(dot(h.normal, h.bitangent), 0.0, tol);
  EXPECT_NEAR(dot(h.tangent, h.bitangent), 0.0, tol);
}

/// Inverse of the documented mapping: the point of the sphere at texture coordinates (u, v).
Vec3 sphere_point(const Sphere& s, double u, double v) {
  const double phi = (u - 0.5) * 2 * kPi;
  const double theta = (v - 0.5) * kPi;
  return s.center + Vec3{std::sin(phi) * std::cos(theta), std::sin(theta), std::cos(phi) * std::cos(theta)} * s.radius;
}

TEST(SphereIntersect, HitsPlusZAtTextureCentre) {
  const auto hit = intersect(Sphere{}, Ray{{0, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 4.0, kTol);
  expect_near_vec(hit->position, {0, 0, 1}, kTol);
  expect_near_vec(hit->normal, {0, 0, 1}, kTol);
  EXPECT_NEAR(hit->u, 0.5, kTol);
  EXPECT_NEAR(hit->v, 0.5, kTol);
  expect_near_vec(hit->tangent, {1, 0, 0}, kTol);    // +u: increasing longitude
  expect_near_vec(hit->bitangent, {0, 1, 0}, kTol);  // +v: north
}

TEST(SphereIntersect, LongitudeOfTheAxes) {
  const auto px = intersect(Sphere{}, Ray{{5, 0, 0}, {-1, 0, 0}});
  ASSERT_TRUE(px);
  expect_near_vec(px->position, {1, 0, 0}, kTol);
  EXPECT_NEAR(px->u, 0.75, kTol);
  EXPECT_NEAR(px->v, 0.5, kTol);
  expect_near_vec(px->tangent, {0, 0, -1}, kTol);

  const auto nx = intersect(Sphere{}, Ray{{-5, 0, 0}, {1, 0, 0}});
  ASSERT_TRUE(nx);
  EXPECT_NEAR(nx->u, 0.25, kTol);
  expect_near_vec(nx->tangent, {0, 0, 1}, kTol);

  // -z is the seam: u is 0 or 1 depending on the sign of zero.
  const auto nz = intersect(Sphere{}, Ray{{0, 0, -5}, {0, 0, 1}});
  ASSERT_TRUE(nz);
  EXPECT_NEAR(std::min(nz->u, 1.0 - nz->u), 0.0, kTol);
  expect_near_vec(nz->tangent, {-1, 0, 0}, kTol);
}

TEST(SphereIntersect, PolesHaveV0AndV1AndAFiniteFrame) {
  const auto north = intersect(Sphere{}, Ray{{0, 5, 0}, {0, -1, 0}});
  ASSERT_TRUE(north);
  expect_near_vec(north->normal, {0, 1, 0}, kTol);
  EXPECT_NEAR(north->v, 1.0, kTol);
  EXPECT_TRUE(std::isfinite(north->u));
  expect_orthonormal_frame(*north);

  const auto south = intersect(Sphere{}, Ray{{0, -5, 0}, {0, 1, 0}});
  ASSERT_TRUE(south);
  expect_near_vec(south->normal, {0, -1, 0}, kTol);
  EXPECT_NEAR(south->v, 0.0, kTol);
  expect_orthonormal_frame(*south);
}

TEST(SphereIntersect, OffsetSphereOfRadiusTwo) {
  const Sphere s{{1, 2, 3}, 2};
  const auto hit = intersect(s, Ray{{1, 2, 10}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0, kTol);
  expect_near_vec(hit->position, {1, 2, 5}, kTol);
  expect_near_vec(hit->normal, {0, 0, 1}, kTol);
  EXPECT_NEAR(hit->u, 0.5, kTol);
  EXPECT_NEAR(hit->v, 0.5, kTol);
}

TEST(SphereIntersect, Misses) {
  EXPECT_FALSE(intersect(Sphere{}, Ray{{0, 2, 5}, {0, 0, -1}}));      // passes above
  EXPECT_FALSE(intersect(Sphere{}, Ray{{0, 0, 5}, {0, 0, 1}}));       // points away
  EXPECT_FALSE(intersect(Sphere{{0, 0, 0}, 0}, Ray{{0, 0, 5}, {0, 0, -1}}));  // no sphere
  const double s = std::sqrt(0.5);
  EXPECT_FALSE(intersect(Sphere{}, Ray{{0, 0, 5}, {s, 0, -s}}));
}

TEST(SphereIntersect, OriginInsideGivesTheFarRootWithOutwardNormal) {
  const auto hit = intersect(Sphere{}, Ray{{0, 0, 0}, {0, 0, 1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1.0, kTol);
  expect_near_vec(hit->normal, {0, 0, 1}, kTol);

  const auto off = intersect(Sphere{}, Ray{{0.5, 0, 0}, {-1, 0, 0}});
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->t, 1.5, kTol);
  expect_near_vec(off->normal, {-1, 0, 0}, kTol);
}

TEST(SphereIntersect, TMinSkipsTheNearRoot) {
  const auto far = intersect(Sphere{}, Ray{{0, 0, 5}, {0, 0, -1}}, 4.5);
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->t, 6.0, kTol);
  expect_near_vec(far->normal, {0, 0, -1}, kTol);
  EXPECT_FALSE(intersect(Sphere{}, Ray{{0, 0, 5}, {0, 0, -1}}, 6.5));
  // A ray leaving the surface does not hit its own origin.
  const auto leave = intersect(Sphere{}, Ray{{0, 0, 1}, {0, 0, 1}});
  EXPECT_FALSE(leave);
}

TEST(SphereIntersect, GrazingRayTouchesTheSilhouette) {
  const auto hit = intersect(Sphere{}, Ray{{1, 0, 5}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 5.0, 1e-6);
  expect_near_vec(hit->normal, {1, 0, 0}, 1e-6);
}

TEST(SphereIntersect, StableForASmallSphereFarAway) {
  // The textbook b^2 - c form loses every digit of the radius here.
  const Sphere s{{0, 0, 0}, 1e-3};
  const auto hit = intersect(s, Ray{{0, 0, 1e6}, {0, 0, -1}});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 1e6 - 1e-3, 1e-9);
  expect_near_vec(hit->normal, {0, 0, 1}, 1e-9);
  const auto off = intersect(s, Ray{{0.5e-3, 0, 1e6}, {0, 0, -1}});
  ASSERT_TRUE(off);
  EXPECT_NEAR(off->t, 1e6 - std::sqrt(0.75) * 1e-3, 1e-9);
}

TEST(SphereIntersect, RandomHitsAgreeWithTheMappingAndItsDerivatives) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const auto random_unit = [&] {
    for (;;) {
      const Vec3 p{uni(rng), uni(rng), uni(rng)};
      const double l = length(p);
      if (l > 0.1 && l <= 1) return p / l;
    }
  };
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Sphere s{{uni(rng) * 3, uni(rng) * 3, uni(rng) * 3}, 0.2 + 2 * std::fabs(uni(rng))};
    // Aim at a random point of the sphere from outside.
    const Vec3 target = s.center + random_unit() * (s.radius * 0.99);
    const Vec3 origin = s.center + random_unit() * (s.radius * 4);
    const Ray ray{origin, normalize(target - origin)};
    const auto hit = intersect(s, ray);
    ASSERT_TRUE(hit);
    EXPECT_GT(hit->t, 0);
    expect_near_vec(hit->position, ray.origin + ray.direction * hit->t, 1e-9);
    EXPECT_NEAR(length(hit->position - s.center), s.radius, 1e-9);
    expect_near_vec(hit->normal, (hit->position - s.center) / s.radius, 1e-9);
    EXPECT_GE(hit->u, 0.0);
    EXPECT_LE(hit->u, 1.0);
    EXPECT_GE(hit->v, 0.0);
    EXPECT_LE(hit->v, 1.0);
    expect_near_vec(sphere_point(s, hit->u, hit->v), hit->position, 1e-9);
    expect_orthonormal_frame(*hit);
    // Right-handed (t, b, n), as the mesh's tangent sign convention assumes.
    EXPECT_GT(dot(cross(hit->tangent, hit->bitangent), hit->normal), 0.999);

    // Finite differences of the mapping, away from the poles where d/du vanishes.
    if (std::fabs(hit->normal.y) > 0.999) continue;
    const double h = 1e-6;
    const Vec3 dpdu = sphere_point(s, hit->u + h, hit->v) - sphere_point(s, hit->u - h, hit->v);
    const Vec3 dpdv = sphere_point(s, hit->u, hit->v + h) - sphere_point(s, hit->u, hit->v - h);
    expect_near_vec(hit->tangent, normalize(dpdu), 1e-6);
    expect_near_vec(hit->bitangent, normalize(dpdv), 1e-6);
    ++checked;
  }
  EXPECT_GT(checked, 1900);
}

TEST(SphereIntersect, FrameIsOrthonormalArbitrarilyCloseToThePoles) {
  for (const double eps : {1e-3, 1e-8, 1e-15, 0.0}) {
    for (const double sy : {1.0, -1.0}) {
      const Vec3 origin{eps, 5 * sy, -eps};
      const auto hit = intersect(Sphere{}, Ray{origin, {0, -sy, 0}});
      ASSERT_TRUE(hit);
      EXPECT_TRUE(all_finite(hit->tangent) && all_finite(hit->bitangent));
      expect_orthonormal_frame(*hit, 1e-9);
    }
  }
}

}  // namespace
}  // namespace inkmat
