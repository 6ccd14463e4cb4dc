#pragma once
// The Lafortune BRDF (Lafortune et al. 1997), in the two forms a scene may give (SCENE.md):
//
//  classic: f(wi, wo) = rho_d/pi + sum_k [Cxy_k (wi.x wo.x + wi.y wo.y) + Cz_k wi.z wo.z]^n_k
//           coefficients per RGB channel (pbrt-v1's form; no normalisation);
//  ngan:    f(wi, wo) = rho_d/pi + sum_k rho_s_k (n_k+2)/(2 pi)
//                       [(Cxy_k (wi.x wo.x + wi.y wo.y) + Cz_k wi.z wo.z) / max(|Cxy_k|,|Cz_k|)]^n_k
//           one shape per lobe, strength rho_s per channel (Ngan, Durand & Matusik 2005 fits).
//
// Directions are unit vectors in the local shading frame (z = normal). A negative base
// clamps to 0. Both forms are compiled into the same SpecularLobe list, evaluated in log
// space: exponents reach ~10^4, where C^n under- or overflows a double.
#include <string>
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

enum class LafortuneForm { classic, ngan };

/// One lobe as written in a scene (per-channel coefficients; rho_s used by the ngan form only).
struct LafortuneLobeParams {
  Vec3 cxy{-1, -1, -1};
  Vec3 cz{1, 1, 1};
  double n = 10;
  Vec3 rho_s{0, 0, 0};
};

struct LafortuneParams {
  LafortuneForm form = LafortuneForm::ngan;
  Vec3 rho_d{0.5, 0.5, 0.5};
  std::vector<LafortuneLobeParams> lobes;
};

/// A lobe ready to evaluate: value_c = exp(log_scale_c) * max(0, wi . D(wo))^n with the lobe
/// axis D(wo) = (cxy wo.x, cxy wo.y, cz wo.z) and max(|cxy|,|cz|) = 1, so |D| <= 1.
struct SpecularLobe {
  double cxy = -1, cz = 1;
  double n = 1;
  Vec3 log_scale;  // natural log per channel; -infinity switches a channel off
  Vec3 axis(const Vec3& wo) const { return {cxy * wo.x, cxy * wo.y, cz * wo.z}; }
  /// The same axis for world-space unit vectors, with n the shading normal (isotropic lobes
  /// need no tangent: D = cxy (wo - (wo.n) n) + cz (wo.n) n).
  Vec3 axis_world(const Vec3& normal, const Vec3& wo) const {
    const double c = dot(wo, normal);
    return (wo - normal * c) * cxy + normal * (c * cz);
  }
  /// Per-channel lobe value for unit wi, wo (local frame).
  Vec3 eval(const Vec3& wi, const Vec3& wo) const;
  /// exp(log_scale_c + n log s) for a base s > 0, per channel.
  Vec3 scaled_power(double base) const;
};

class LafortuneBrdf {
 public:
  LafortuneBrdf() = default;
  /// Throws std::invalid_argument on non-finite or negative exponents (the scene reader
  /// validates first and names the JSON path).
  explicit LafortuneBrdf(const LafortuneParams& params);

  const LafortuneParams& params() const { return params_; }
  const Vec3& rho_d() const { return params_.rho_d; }
  const std::vector<SpecularLobe>& lobes() const { return lobes_; }
  bool has_lobes() const { return !lobes_.empty(); }
  double max_exponent() const;

  /// Full BRDF (diffuse + lobes), per channel, 1/sr.
  Vec3 eval(const Vec3& wi, const Vec3& wo) const;
  /// Lobes only.
  Vec3 eval_lobes(const Vec3& wi, const Vec3& wo) const;

  /// Directional albedo of the lobes, integral of f_lobes(wi, wo) cos(theta_i) over the upper
  /// hemisphere, by deterministic quadrature in each lobe's own frame (exact for the lobe's
  /// shape up to the quadrature order; accurate for n from 0 to 10^5).
  Vec3 lobe_albedo(const Vec3& wo) const;
  /// rho_d + lobe_albedo(wo): the fraction of light reflected for incidence wo.
  Vec3 albedo(const Vec3& wo) const;

  /// A one-line description ("ngan, rho_d=(..), 1 lobe n=630").
  std::string summary() const;

 private:
  LafortuneParams params_;
  std::vector<SpecularLobe> lobes_;
};

}  // namespace inkmat
