#include <cmath>

#include <inkmat/scene/scene.h>

namespace inkmat {

Vec3 Camera::back() const { return normalize(eye - target); }
Vec3 Camera::right() const { return normalize(cross(up, back())); }
Vec3 Camera::true_up() const { return cross(back(), right()); }

Vec3 Camera::to_camera(const Vec3& d) const { return {dot(d, right()), dot(d, true_up()), dot(d, back())}; }

Camera::Rays Camera::rays() const {
  Rays r;
  r.eye = eye;
  r.right = right();
  r.up = true_up();
  r.back = back();
  r.aspect = static_cast<double>(width) / height;
  r.half_extent = 0.5 * extent;
  r.tan_half_fov = std::tan(0.5 * fov_deg * kPi / 180);
  r.width = width;
  r.height = height;
  r.orthographic = projection == Projection::orthographic;
  return r;
}

Ray Camera::Rays::ray(double px, double py) const {
  // Image plane coordinates in [-aspect, aspect] x [-1, 1], y up.
  const double sx = (2 * px / width - 1) * aspect;
  const double sy = 1 - 2 * py / height;
  if (orthographic) return {eye + right * (sx * half_extent) + up * (sy * half_extent), -back};
  return {eye, normalize(right * (sx * tan_half_fov) + up * (sy * tan_half_fov) - back)};
}

Ray Camera::ray(double px, double py) const { return rays().ray(px, py); }

}  // namespace inkmat
