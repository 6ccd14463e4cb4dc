#include <cmath>

#include <inkmat/scene/scene.h>

namespace inkmat {

Vec3 Camera::back() const { return normalize(eye - target); }
Vec3 Camera::right() const { return normalize(cross(up, back())); }
Vec3 Camera::true_up() const { return cross(back(), right()); }

Vec3 Camera::to_camera(const Vec3& d) const { return {dot(d, right()), dot(d, true_up()), dot(d, back())}; }

Ray Camera::ray(double px, double py) const {
  const Vec3 r = right(), u = true_up(), b = back();
  // Image plane coordinates in [-aspect, aspect] x [-1, 1], y up.
  const double aspect = static_cast<double>(width) / height;
  const double sx = (2 * px / width - 1) * aspect;
  const double sy = 1 - 2 * py / height;
  if (projection == Projection::orthographic) {
    const double half = 0.5 * extent;
    return {eye + r * (sx * half) + u * (sy * half), -b};
  }
  const double t = std::tan(0.5 * fov_deg * kPi / 180);
  return {eye, normalize(r * (sx * t) + u * (sy * t) - b)};
}

}  // namespace inkmat
