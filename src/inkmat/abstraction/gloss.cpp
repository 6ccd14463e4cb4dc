#include <inkmat/abstraction/gloss.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <inkmat/abstraction/spherical_harmonics.h>
#include <inkmat/core/error.h>

namespace inkmat {

namespace {

// One lobe of the mixture: a unit-integral cosine power (n+1)/(2 pi) max(0, t)^n times `weight`.
struct LobeTerm {
  double weight = 0, n = 0;
};

// Each lobe as written in the scene, weighted by its own albedo at normal incidence (a BRDF with
// that lobe alone: lobe_albedo integrates the lobe's true shape and strength, whatever its form).
std::vector<LobeTerm> lobe_terms(const LafortuneBrdf& brdf) {
  std::vector<LobeTerm> terms;
  for (const LafortuneLobeParams& lp : brdf.params().lobes) {
    LafortuneParams one;
    one.form = brdf.params().form;
    one.rho_d = {0, 0, 0};
    one.lobes = {lp};
    const LafortuneBrdf single(one);
    if (!single.has_lobes()) continue;
    const double w = luminance(single.lobe_albedo({0, 0, 1}));
    if (w > 0) terms.push_back({w, lp.n});
  }
  return terms;
}

std::vector<double> mixture_zonal(const std::vector<LobeTerm>& terms, int band_limit) {
  std::vector<double> rho(static_cast<std::size_t>(band_limit) + 1, 0.0);
  for (const LobeTerm& t : terms) {
    const std::vector<double> r = zonal_coefficients_cosine_power(t.n, band_limit);
    for (std::size_t l = 0; l < rho.size(); ++l) rho[l] += t.weight * r[l];
  }
  return rho;
}

// Total energy sum_l rho_l^2 of the mixture over all bands, by Parseval: the integral of rho^2,
//   sum_jk w_j w_k (n_j+1)(n_k+1)/(4 pi^2) 2 pi int_0^1 t^(n_j+n_k) dt.
double mixture_total_energy(const std::vector<LobeTerm>& terms) {
  double total = 0;
  for (const LobeTerm& a : terms)
    for (const LobeTerm& b : terms) total += a.weight * b.weight * (a.n + 1) * (b.n + 1) / (2 * kPi * (a.n + b.n + 1));
  return total;
}

}  // namespace

double pellacini_contrast(double rho_s, double rho_d) { return std::cbrt(rho_s + rho_d / 2) - std::cbrt(rho_d / 2); }

LobeAlbedoPeak peak_lobe_albedo(const LafortuneBrdf& brdf) {
  LobeAlbedoPeak best;
  if (!brdf.has_lobes()) return best;
  // Lobes are isotropic (one cxy), so the azimuth of the view does not matter.
  auto albedo_at = [&](double theta) { return luminance(brdf.lobe_albedo({std::sin(theta), 0, std::cos(theta)})); };
  // One lobe's albedo has one hump in theta (the search below would do); the 2.8-degree grid
  // finds the right hump when several lobes peak at different angles.
  constexpr int kGrid = 32;
  const double step = 0.5 * kPi / kGrid;
  int best_i = 0;
  for (int i = 0; i <= kGrid; ++i) {
    const double a = albedo_at(i * step);
    if (a > best.albedo) {
      best = {a, i * step};
      best_i = i;
    }
  }
  // Golden-section search between the best grid point's neighbours; a refined value only
  // replaces the grid's when larger, so a mirror-axis lobe keeps its value at exactly 0.
  double lo = std::max(0, best_i - 1) * step, hi = std::min(kGrid, best_i + 1) * step;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = albedo_at(x1), f2 = albedo_at(x2);
  for (int it = 0; it < 24; ++it) {
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = albedo_at(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = albedo_at(x2);
    }
  }
  const double x = f1 >= f2 ? x1 : x2, f = std::max(f1, f2);
  if (f > best.albedo) best = {f, x};
  return best;
}

SpecularContrast specular_contrast(const LafortuneBrdf& brdf, double diffuse_map_mean_luminance) {
  SpecularContrast c;
  // Paper §4.2 (after Pellacini et al.) compares the specular energy with the diffuse albedo:
  // the peak over incidence, not normal incidence alone, where many MERL fits reflect ~nothing
  // (see peak_lobe_albedo).
  c.rho_s = peak_lobe_albedo(brdf).albedo;
  c.rho_d = luminance(brdf.rho_d()) * diffuse_map_mean_luminance;
  c.contrast = pellacini_contrast(c.rho_s, c.rho_d);
  return c;
}

std::string to_string(NormalDistribution d) { return d == NormalDistribution::normals ? "normals" : "mirrored"; }

NormalDistribution normal_distribution_from_string(const std::string& s) {
  if (s == "normals") return NormalDistribution::normals;
  if (s == "mirrored") return NormalDistribution::mirrored;
  throw std::invalid_argument("normal distribution must be \"normals\" or \"mirrored\", got \"" + s + "\"");
}

std::vector<double> lobe_zonal_coefficients(const LafortuneBrdf& brdf, int band_limit) {
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  return mixture_zonal(lobe_terms(brdf), band_limit);
}

SpecularSharpness specular_sharpness(const LafortuneBrdf& brdf, const Image* normal_map, const SharpnessOptions& options) {
  INKMAT_CHECK(options.energy_fraction > 0 && options.energy_fraction <= 1,
               "energy fraction must be in (0, 1], got " << options.energy_fraction);
  INKMAT_CHECK(options.truncation_tolerance >= 0, "truncation tolerance must be >= 0, got " << options.truncation_tolerance);
  INKMAT_CHECK(options.band_cap >= 0, "band cap must be >= 0, got " << options.band_cap);
  SpecularSharpness out;
  const std::vector<LobeTerm> terms = lobe_terms(brdf);
  if (terms.empty()) return out;  // no lobe (or none reflecting): nothing is sharp

  // (a) Band limit from the flat lobe. Its band energies bound those of any distribution P of
  // unit mass: E_l(P (x) rho) = rho_l^2 (4 pi/(2l+1)) sum_m P_lm^2 <= rho_l^2 (addition theorem:
  // sum_m P_lm^2 = (2l+1)/(4 pi) E[P_l(a.b)] <= (2l+1)/(4 pi)), with equality at l = 0. So the
  // energy neglected beyond L, over the convolved total, is at most
  //   bound = sum_{l>L} rho_l^2 / rho_0^2,
  // for every normal distribution (the flat map's own fraction is smaller: it divides by the
  // whole sum). The tail comes from the exact total (Parseval) minus the bands kept.
  const int cap = options.band_cap;
  const std::vector<double> flat = mixture_zonal(terms, cap);
  const double total = mixture_total_energy(terms);
  const double e0 = flat[0] * flat[0];
  int L = cap;
  double kept = 0, tail = 0;
  out.band_capped = true;
  for (int l = 0; l <= cap; ++l) {
    kept += flat[static_cast<std::size_t>(l)] * flat[static_cast<std::size_t>(l)];
    tail = std::max(0.0, total - kept);
    if (tail <= options.truncation_tolerance * e0) {
      L = l;
      out.band_capped = false;
      break;
    }
  }
  out.band_limit = L;
  out.truncation_bound = tail / e0;
  out.lobe_zonal.assign(flat.begin(), flat.begin() + L + 1);

  // (b) The distribution P, of unit mass: one normal per pixel, equal weights.
  ShCoefficients p(L);
  std::vector<Vec3> dirs;
  if (normal_map != nullptr && !normal_map->empty()) {
    INKMAT_CHECK(normal_map->channels() >= 3, "a normal map needs 3 channels, got " << normal_map->channels());
    dirs.reserve(normal_map->pixel_count());
    const float* nx = normal_map->plane(0);
    const float* ny = normal_map->plane(1);
    const float* nz = normal_map->plane(2);
    for (std::size_t i = 0; i < normal_map->pixel_count(); ++i) {
      const Vec3 n{static_cast<double>(nx[i]), static_cast<double>(ny[i]), static_cast<double>(nz[i])};
      const double len = length(n);
      if (!(len > 0) || !std::isfinite(len)) continue;  // no direction: the pixel carries no normal
      const Vec3 u = n / len;
      // Mirror direction of the view along +z: r = 2 (n.z) n - z.
      dirs.push_back(options.distribution == NormalDistribution::normals ? u : Vec3{2 * u.z * u.x, 2 * u.z * u.y, 2 * u.z * u.z - 1});
    }
  }
  if (!dirs.empty()) {
    const std::vector<double> weights(dirs.size(), 1.0 / static_cast<double>(dirs.size()));
    p = sh_project_points(dirs, weights, L);
  } else {  // flat: a delta at +z, Y_l0(+z) = sqrt((2l+1)/(4 pi))
    for (int l = 0; l <= L; ++l) p.at(l, 0) = std::sqrt((2.0 * l + 1) / (4 * kPi));
  }

  // (c) Convolve (paper §4.2, Ramamoorthi & Hanrahan) and take the 99% cutoffs.
  out.normal_band_energy = sh_band_energies(p);
  out.convolved_band_energy = sh_band_energies(sh_convolve_zonal(p, out.lobe_zonal));
  out.sharpness = sh_energy_cutoff(out.convolved_band_energy, options.energy_fraction);
  std::vector<double> flat_energy(out.lobe_zonal.size());
  for (std::size_t l = 0; l < flat_energy.size(); ++l) flat_energy[l] = out.lobe_zonal[l] * out.lobe_zonal[l];
  out.lobe_cutoff = sh_energy_cutoff(flat_energy, options.energy_fraction);
  return out;
}

}  // namespace inkmat
