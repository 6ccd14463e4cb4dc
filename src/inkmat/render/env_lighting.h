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
//  * small bright sources: texels brighter than 8x the mean luminance are cut off at that level
//    and handled as exact point lights (merged into clusters for wide lobes, splatted with
//    sub-texel samples into sharp lobes' maps); the filtered methods below see the residual.
//  * wide lobes (n < kSharpExponent): filtered importance sampling (Colbert & Krivanek 2007):
//    a fixed stratified set of directions distributed as cos^n about the lobe axis, each
//    looked up in the mip level whose texel matches the sample's solid angle. It handles the
//    cosine and the horizon exactly. With an orthographic camera wo is the same at every
//    pixel, so the result depends on n alone and is tabulated once on an octahedral grid of
//    camera-space normals (bilinear), which makes it free per pixel. With a perspective
//    camera the table is made at the camera's axis, less the sharp lobes' moment
//    approximation (below) there, and each pixel adds that approximation at its own view: a
//    control variate, exact at the axis, whose error grows slowly off it (<= 2% at 20 degrees).
//  * sharp lobes: a lat-long map of the environment pre-convolved with the lobe,
//    P(r) = ∫ L(w) max(0, w·r)^n dw, at the resolution the lobe width needs (two texels a
//    lobe width); away from the poles by a separable convolution of the map, along the
//    meridians then along each row (exact to second order in the lobe's width), near them by
//    filtered samples as for wide lobes; then
//    lobe_radiance ≈ |D|^n e^{log_scale} P(D̂) (D̂·n)(n+1)/(n+2), where (n+1)/(n+2) is the
//    exact mean cosine over a cos^n lobe. Lobes narrower than half a texel use L itself.
#include <memory>
#include <optional>
#include <vector>

#include <inkmat/core/cache.h>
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
  /// `view_axis` (unit, world), given instead of camera_back: a perspective camera's axis
  /// (towards the camera). Wide lobes then take the same table at the axis, corrected for each
  /// pixel's own view by the moment approximation's change from the axis (a control variate).
  EnvironmentIntegrator(std::shared_ptr<const EnvironmentMap> env, const LafortuneBrdf& brdf,
                        std::optional<Vec3> camera_back, const Vec3& camera_right, const Vec3& camera_up,
                        std::optional<Vec3> view_axis = std::nullopt);

  Vec3 irradiance(const Vec3& n) const;
  Vec3 lobe_radiance(const Vec3& n, const Vec3& wo) const;

 private:
  struct SharpLobe {
    SpecularLobe lobe;
    Image convolved;  // lat-long P(r) of the residual map, map space (no rotation)
    Image spike_map;  // the spikes' part of P(r), at twice the resolution (empty: no spikes)
    bool direct = false;  // narrower than a texel: P = L * 2pi/(n+1)
  };
  // A small bright source cut out of the map (a sun, a window): exact point lights instead of
  // filtered samples, whose wide footprints would smear it into lobes that miss it.
  struct Spike {
    Vec3 direction;  // map space, unit
    Vec3 power;      // radiance times solid angle (W/m^2 at normal incidence)
    int x = 0, y = 0;  // the level-0 texel (for sub-texel splatting), or -1 for a merged cluster
  };
  CacheKey env_key_;  // the environment's content, for the cache (core/cache.h)
  void extract_spikes();
  void splat_spikes(const SpecularLobe& lobe, Image& convolved) const;
  Vec3 wide_lobes_sampled(const Vec3& n, const Vec3& wo) const;
  Vec3 sharp_lobe(const SharpLobe& s, const Vec3& n, const Vec3& wo) const;
  Vec3 view_terms(const Vec3& n, const Vec3& wo) const;
  /// The lat-long map of the residual environment convolved with the lobe (moments), at the
  /// resolution its width needs.
  Image convolved_moments(const SpecularLobe& l, double texels_per_sigma) const;
  /// The rows of `convolved` (a moment map) that a separable convolution gets right, filled;
  /// returns which rows they are (the others are left for filtered samples).
  std::vector<bool> convolve_separably(const SpecularLobe& l, Image& convolved) const;

  std::shared_ptr<const EnvironmentMap> env_;
  std::shared_ptr<const EnvironmentMap> residual_;  // env_ with the spikes clipped off
  std::vector<Spike> spikes_;    // level-0 texels above the threshold
  std::vector<Spike> clusters_;  // the same merged on a coarse grid (for wide lobes)
  Image irradiance_table_;  // lat-long 64x32, map space
  std::vector<SpecularLobe> wide_;
  std::vector<SharpLobe> sharp_;
  // Orthographic table of the wide lobes over camera-space normals (octahedral).
  bool has_table_ = false;
  Image wide_table_;
  // Perspective: the wide lobes' moment maps for view_correction.
  bool corrected_ = false;
  std::vector<SharpLobe> wide_moments_;
  Vec3 cam_right_, cam_up_, cam_back_;
};

/// Octahedral mapping of the unit sphere onto [0,1]^2 (centre = +z).
void octahedral_coords(const Vec3& n, double& s, double& t);
Vec3 octahedral_direction(double s, double t);

/// Brute-force Monte Carlo references (slow; tests and validation only): unbiased estimates of
/// the same integrals over the piecewise-constant level-0 map (the texel that contains each
/// direction), by multiple importance sampling of the map's luminance and the integrand's own
/// shape, so that small bright sources (a sun, a window) converge.
class MonteCarloReference {
 public:
  explicit MonteCarloReference(std::shared_ptr<const EnvironmentMap> env);
  Vec3 irradiance(const Vec3& n, int samples, std::uint64_t seed) const;
  Vec3 lobe_radiance(const LafortuneBrdf& brdf, const Vec3& n, const Vec3& wo, int samples, std::uint64_t seed) const;

 private:
  double env_pdf(const Vec3& world_dir) const;
  Vec3 sample_env(double u1, double u2, double u3) const;
  std::shared_ptr<const EnvironmentMap> env_;
  int width_ = 0, height_ = 0;
  std::vector<double> cdf_;                // over texels, row-major
  std::vector<double> texel_solid_angle_;  // per row
};

}  // namespace inkmat
