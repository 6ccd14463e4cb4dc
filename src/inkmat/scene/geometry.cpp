#include <inkmat/scene/geometry.h>

#include <cmath>
#include <utility>

namespace inkmat {

namespace {

/// Tangent frame of the sphere mapping at unit direction n from the centre. d(position)/du runs
/// along increasing longitude, (cos phi, 0, -sin phi), which is exactly orthogonal to +-y, so
/// it stays well defined at the poles too (atan2(0, 0) = 0 there picks one longitude).
void sphere_frame(const Vec3& n, Vec3& tangent, Vec3& bitangent) {
  // (cos phi, 0, -sin phi) with phi = atan2(n.x, n.z), without the trigonometry.
  const double r = std::sqrt(n.x * n.x + n.z * n.z);
  Vec3 t = r > 0 ? Vec3{n.z / r, 0.0, -n.x / r} : Vec3{1.0, 0.0, 0.0};
  // Remove the rounding residue so that the frame is orthonormal to the last bit we can.
  t = normalize(t - n * dot(n, t));
  if (!(length(t) > 0.5)) t = Frame::around(n).t;
  tangent = t;
  bitangent = cross(n, t);  // towards +y along the meridian (right-handed t, b, n)
}

}  // namespace

std::optional<SurfaceHit> intersect(const Sphere& sphere, const Ray& ray, double t_min) {
  if (!(sphere.radius > 0)) return std::nullopt;
  const Vec3& d = ray.direction;
  const double a = dot(d, d);
  if (!(a > 0)) return std::nullopt;

  // Half-b form with the discriminant computed from the perpendicular distance (Ray Tracing
  // Gems, ch. 7): b^2 - ac cancels catastrophically for small spheres far away.
  const Vec3 f = ray.origin - sphere.center;
  const double b = dot(f, d);
  const double c = dot(f, f) - sphere.radius * sphere.radius;
  const Vec3 l = f - d * (b / a);
  const double disc = a * (sphere.radius * sphere.radius - dot(l, l));
  if (!(disc >= 0)) return std::nullopt;

  // q has the sign of -b, so neither root is computed by subtracting nearly equal numbers.
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double t0, t1;
  if (q == 0) {
    t0 = t1 = 0;  // b = 0 and disc = 0: origin on the sphere, ray tangent to it
  } else {
    t0 = c / q;
    t1 = q / a;
  }
  if (t0 > t1) std::swap(t0, t1);

  double t;
  if (t0 > t_min) {
    t = t0;
  } else if (t1 > t_min) {
    t = t1;  // origin inside the sphere (or the near hit is behind t_min)
  } else {
    return std::nullopt;
  }
  if (!std::isfinite(t)) return std::nullopt;

  SurfaceHit hit;
  hit.t = t;
  Vec3 n = normalize(f + d * t);
  if (!(length(n) > 0.5)) n = {0, 1, 0};  // only for a ray from the centre with t ~ 0
  hit.normal = n;
  // Project onto the sphere: o + t d carries the rounding of t.
  hit.position = sphere.center + n * sphere.radius;
  hit.u = 0.5 + fast_atan2(n.x, n.z) / (2 * kPi);
  const double ny = std::clamp(n.y, -1.0, 1.0);
  hit.v = 0.5 + fast_atan2(ny, std::sqrt(std::max(0.0, 1 - ny * ny))) / kPi;
  sphere_frame(n, hit.tangent, hit.bitangent);
  return hit;
}

}  // namespace inkmat
