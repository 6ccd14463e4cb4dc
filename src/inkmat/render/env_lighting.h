#pragma once
// Integrating an environment map against the Lafortune BRDF (ARCHITECTURE: "Environment
// lighting"). The renderer asks two things at a surface point with unit normal n, seen from
// unit direction wo (both world space):
//
//   irradiance(n)          = ∫ L(w) max(0, w·n) dw                       (diffuse term)
//   lobe_radiance(n, wo)   = Σ_k ∫ L(w) f_k(w, wo) max(0, w·n) dw        (specular lobes)
//
// Methods, chosen per lobe by its exponent (errors measured in tests/env_lighting_test.cpp
// against brute-force Monte Carlo on the level-0 texels):
//  * irradiance: a 64x32 lat-long table of exact sums over a <=256-wide level of the map,
//    bilinear in between (the cosine kernel is smooth, so this is accurate to ~0.1%).
//  * wide lobes (n < kSharpExponent): filtered importance sampling (Colbert & Krivanek 2007):
//    a fixed stratified set of directions distributed as cos^n about the lobe axis, each
//    looked up in the mip level whose texel matches the sample's solid angle. It handles the
//    cosine and the horizon exactly. With an orthographic camera wo is the same at every
//    pixel, so the result depends on n alone and is tabulated once on an octahedral grid of
//    camera-space normals (bilinear), which makes it free per pixel.
//  * sharp lobes: a lat-long map of the environment pre-convolved with the lobe,
//    P(r) = ∫ L(w) max(0, w·r)^n dw, at the resolution the lobe width needs; then
//    lobe_radiance ≈ |D|^n e^{log_scale} P(D̂) (D̂·n)(n+1)/(n+2), where (n+1)/(n+2) is the
//    exact mean cosine over a cos^n lobe. Lobes narrower than half a texel use L itself.
#include <memory>
#include <optional>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/material/lafortune.h>
#include <inkmat/scene/environment.h>

namespace inkmat {

/// Lobes at or above this exponent take the pre-convolved path.
inline constexpr double kSharpExponent = 64;

class EnvironmentIntegrator {
 public:
  /// `camera_back` (unit, world): with an orthographic camera, the direction towards the
  /// camera, the same at every pixel; it enables the per-normal table for wide lobes.
  EnvironmentIntegrator(std::shared_ptr<const EnvironmentMap> env, const LafortuneBrdf& brdf,
                        std::optional<Vec3> camera_back, const Vec3& camera_right, const Vec3& camera_up);

  Vec3 irradiance(const Vec3& n) const;
  Vec3 lobe_radiance(const Vec3& n, const Vec3& wo) const;

 private:
  struct SharpLobe {
    SpecularLobe lobe;
    Image convolved;  // lat-long P(r), map space (no rotation)
    bool direct = false;  // narrower than a texel: P = L * 2pi/(n+1)
  };
  Vec3 wide_lobes_sampled(const Vec3& n, const Vec3& wo) const;
  Vec3 sharp_lobe(const SharpLobe& s, const Vec3& n, const Vec3& wo) const;

  std::shared_ptr<const EnvironmentMap> env_;
  Image irradiance_table_;  // lat-long 64x32, map space
  std::vector<SpecularLobe> wide_;
  std::vector<SharpLobe> sharp_;
  // Orthographic table of the wide lobes over camera-space normals (octahedral).
  bool has_table_ = false;
  Image wide_table_;
  Vec3 cam_right_, cam_up_, cam_back_;
};

/// Octahedral mapping of the unit sphere onto [0,1]^2 (centre = +z).
void octahedral_coords(const Vec3& n, double& s, double& t);
Vec3 octahedral_direction(double s, double t);

/// Brute-force Monte Carlo references (slow; tests and validation only). Radiance comes from
/// the level-0 texel that contains each direction.
Vec3 reference_irradiance(const EnvironmentMap& env, const Vec3& n, int samples, std::uint64_t seed);
Vec3 reference_lobe_radiance(const EnvironmentMap& env, const LafortuneBrdf& brdf, const Vec3& n, const Vec3& wo,
                             int samples, std::uint64_t seed);

}  // namespace inkmat
