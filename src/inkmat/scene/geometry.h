#pragma once
// Rays, hits and the analytic sphere. World space is right-handed with +y up (the
// environment maps' up axis).
#include <cstdint>
#include <optional>

#include <inkmat/core/vec.h>

namespace inkmat {

struct Ray {
  Vec3 origin;
  Vec3 direction;  // unit length
};

/// What the renderer needs at a visible surface point.
struct SurfaceHit {
  double t = 0;          // ray parameter
  Vec3 position;         // world space
  Vec3 normal;           // unit, smooth surface normal (interpolated for meshes), outward
  double u = 0, v = 0;   // texture coordinates (v upwards, see Image::sample_rgb_wrap)
  Vec3 tangent;          // unit, along +u, orthogonal to `normal`
  Vec3 bitangent;        // unit, along +v (handedness from the UV layout)
  std::uint32_t part = 0;  // the object's part hit (Scene::part): a mesh triangle's material
};

struct Sphere {
  Vec3 center{0, 0, 0};
  double radius = 1;
};

/// Nearest hit with t > t_min. Texture mapping: u = 0.5 + atan2(p.x, p.z) / (2 pi) around
/// the +y axis, v = 0.5 + asin(p.y) / pi (south pole v = 0); tangent along +u, bitangent +v.
std::optional<SurfaceHit> intersect(const Sphere& sphere, const Ray& ray, double t_min = 1e-9);

}  // namespace inkmat
