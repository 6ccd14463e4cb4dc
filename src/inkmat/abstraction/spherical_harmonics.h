#pragma once
// Real spherical harmonics for the specular-sharpness measure of paper §4.2 (the convolution
// of Ramamoorthi & Hanrahan 2001).
//
// Basis: orthonormal real SH on the unit sphere, direction d = (sin t cos p, sin t sin p, cos t)
// (t from +z, p counter-clockwise from +x):
//   Y_l0  = N_l0 P_l(cos t)
//   Y_lm  = sqrt(2) N_lm P_l^m(cos t) cos(m p)      m > 0
//   Y_l-m = sqrt(2) N_lm P_l^m(cos t) sin(m p)      m > 0
// with N_lm P_l^m evaluated as *fully normalised* associated Legendre functions by the
// standard three-term recurrences (no factorials, no Condon–Shortley phase), which stay stable
// to band 1000 and beyond; sin^m underflows to 0 near the poles, which is the true value to
// double precision. Coefficient (l, m) is stored at index l*l + l + m.
#include <cstddef>
#include <functional>
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

inline int sh_index(int l, int m) { return l * l + l + m; }
inline std::size_t sh_count(int band_limit) {
  return static_cast<std::size_t>(band_limit + 1) * static_cast<std::size_t>(band_limit + 1);
}

/// Coefficients of a function on the sphere up to band `band_limit` (inclusive).
struct ShCoefficients {
  int band_limit = 0;
  std::vector<double> c;  // sh_count(band_limit) values
  explicit ShCoefficients(int L = 0) : band_limit(L), c(sh_count(L), 0.0) {}
  double& at(int l, int m) { return c[static_cast<std::size_t>(sh_index(l, m))]; }
  double at(int l, int m) const { return c[static_cast<std::size_t>(sh_index(l, m))]; }
  bool operator==(const ShCoefficients&) const = default;
};

/// All (L+1)^2 basis values at unit direction d, into out[sh_index(l, m)].
void sh_eval(const Vec3& d, int band_limit, double* out);

/// One basis value Y_lm(d) (cost O(l)): for callers that need a single function, e.g. tests.
double sh_basis(int l, int m, const Vec3& d);

/// Sum of c_lm Y_lm(d).
double sh_reconstruct(const ShCoefficients& f, const Vec3& d);

/// Projection of a function given as a callable: Gauss–Legendre rings in cos t times uniform
/// samples in p, exact (to rounding) for functions band-limited to `band_limit`.
ShCoefficients sh_project_function(const std::function<double(const Vec3&)>& f, int band_limit);

/// Projection of a weighted point set (a sum of delta distributions): c_lm = sum_i w_i Y_lm(d_i).
/// Exact: evaluates the basis at every point (cost N (L+1)^2); for small sets and for tests.
ShCoefficients sh_project_points_exact(const std::vector<Vec3>& dirs, const std::vector<double>& weights,
                                       int band_limit);

/// The same for large sets (a whole normal map): points are splatted (cubic Lagrange weights)
/// onto a fine grid uniform in (t, p) (uniform in t, not cos t, so that rings stay dense near
/// the pole, where normals gather), each ring is Fourier-transformed in p (FFTW) and the rings are
/// summed with the Legendre recurrence. The grid is fine enough (rings and samples per ring
/// chosen from band_limit) that band energies agree with the exact projection to ~1e-3
/// relative; points exactly at a pole are projected exactly. Uses both cores.
ShCoefficients sh_project_points(const std::vector<Vec3>& dirs, const std::vector<double>& weights, int band_limit);

/// Zonal coefficients rho_l (l = 0..L) of the clamped cosine power lobe
///   rho(d) = (n+1)/(2 pi) max(0, d.z)^n,     (unit integral over the sphere)
/// rho_l = 2 pi sqrt((2l+1)/(4 pi)) (n+1)/(2 pi) int_0^1 t^n P_l(t) dt, with the integral by the
/// exact recurrence I_l = I_{l-2} (n - l + 2) / (n + l + 1), I_0 = 1/(n+1), I_1 = 1/(n+2),
/// valid for any real n >= 0 (every factor is a ratio, so n ~ 10^4 neither over- nor underflows).
std::vector<double> zonal_coefficients_cosine_power(double n, int band_limit);

/// Rotational convolution with a zonal kernel (Ramamoorthi & Hanrahan):
///   (P (x) rho)_lm = sqrt(4 pi / (2l+1)) rho_l P_lm.
ShCoefficients sh_convolve_zonal(const ShCoefficients& p, const std::vector<double>& zonal);

/// Band energies E_l = sum_m c_lm^2, l = 0..L.
std::vector<double> sh_band_energies(const ShCoefficients& f);

/// The band at which the cumulative energy sum_{k<=l} E_k first reaches `fraction` of the total,
/// interpolated linearly between the two bands around the crossing (the paper's "99% frequency
/// cutoff", 4.94 in its Fig. 6). 0 when all energy is in band 0; 0 for an all-zero input.
double sh_energy_cutoff(const std::vector<double>& band_energies, double fraction);

}  // namespace inkmat
