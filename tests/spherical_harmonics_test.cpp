// Real spherical harmonics (spherical_harmonics.h): the basis against closed forms and the
// addition theorem (to band 500), projection of band-limited functions exactly, the fast point
// projection against the exact one, the cosine-power zonal coefficients against independent
// quadrature (n up to 7700), rotational convolution of deltas, and the energy cutoff.
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/spherical_harmonics.h>

#include "test_support.h"

namespace inkmat {
namespace {

using ::inkmat::testing::sanitized;

constexpr long double kPiL = 3.141592653589793238462643383279502884L;

using ::inkmat::testing::Rng;

Vec3 from_angles(double t, double p) { return {std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)}; }
Vec3 uniform_sphere(Rng& rng) { return from_angles(std::acos(1 - 2 * rng.uniform()), 2 * kPi * rng.uniform()); }
/// Uniform in solid angle within `radius` rad of +z.
Vec3 near_pole(Rng& rng, double radius) {
  const double z = 1 - rng.uniform() * (1 - std::cos(radius));
  return from_angles(std::acos(z), 2 * kPi * rng.uniform());
}

/// Legendre polynomial P_l(x) by Bonnet's recurrence in long double (independent of the code).
long double legendre(int l, long double x) {
  long double p0 = 1, p1 = x;
  if (l == 0) return p0;
  for (int k = 2; k <= l; ++k) {
    const long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// ------------------------------------------------------------------------------------------
// Basis

TEST(ShBasis, MatchesClosedFormsToBandTwo) {
  // Real SH without the Condon–Shortley phase (the header's convention).
  const double c0 = std::sqrt(1 / (4 * kPi)), c1 = std::sqrt(3 / (4 * kPi));
  const double c2 = 0.5 * std::sqrt(15 / kPi), c20 = 0.25 * std::sqrt(5 / kPi), c22 = 0.25 * std::sqrt(15 / kPi);
  Rng rng(11);
  for (int i = 0; i < 20; ++i) {
    const Vec3 d = uniform_sphere(rng);
    const double x = d.x, y = d.y, z = d.z;
    const std::vector<std::pair<std::pair<int, int>, double>> expected = {
        {{0, 0}, c0},           {{1, -1}, c1 * y},      {{1, 0}, c1 * z},
        {{1, 1}, c1 * x},       {{2, -2}, c2 * x * y},  {{2, -1}, c2 * y * z},
        {{2, 0}, c20 * (3 * z * z - 1)}, {{2, 1}, c2 * x * z}, {{2, 2}, c22 * (x * x - y * y)}};
    std::vector<double> y_all(sh_count(2));
    sh_eval(d, 2, y_all.data());
    for (const auto& [lm, v] : expected) {
      EXPECT_NEAR(sh_basis(lm.first, lm.second, d), v, 1e-14) << lm.first << "," << lm.second;
      EXPECT_NEAR(y_all[static_cast<std::size_t>(sh_index(lm.first, lm.second))], v, 1e-14) << lm.first << "," << lm.second;
    }
  }
}

TEST(ShBasis, EvalAgreesWithSingleBasisValues) {
  Rng rng(12);
  const int L = 60;
  std::vector<double> y(sh_count(L));
  for (int i = 0; i < 5; ++i) {
    const Vec3 d = i == 0 ? Vec3{0, 0, 1} : (i == 1 ? from_angles(1e-3, 0.4) : uniform_sphere(rng));
    sh_eval(d, L, y.data());
    for (int l = 0; l <= L; l += 7)
      for (int m = -l; m <= l; m += 3)
        EXPECT_NEAR(y[static_cast<std::size_t>(sh_index(l, m))], sh_basis(l, m, d), 1e-12) << l << "," << m;
  }
}

TEST(ShBasis, AdditionTheoremHoldsToBand500) {
  // sum_m Y_lm(a) Y_lm(b) = (2l+1)/(4 pi) P_l(a.b): a check of every m at once, where an
  // unstable recurrence would blow up first (high l, high m, near the poles).
  const int L = 500;
  Rng rng(13);
  std::vector<std::pair<Vec3, Vec3>> pairs = {
      {from_angles(1e-3, 0.3), from_angles(2e-3, 2.0)},       // both near the pole
      {from_angles(kPi / 2, 0.1), from_angles(kPi / 2, 1.7)},  // equator
      {from_angles(0.4, 0.2), from_angles(0.4, 0.2)},          // a == b: unit norm per band
      {from_angles(kPi - 0.01, 1.0), from_angles(0.7, 4.0)}};
  for (int i = 0; i < 3; ++i) pairs.push_back({uniform_sphere(rng), uniform_sphere(rng)});
  std::vector<double> ya(sh_count(L)), yb(sh_count(L));
  for (const auto& [a, b] : pairs) {
    sh_eval(a, L, ya.data());
    sh_eval(b, L, yb.data());
    const long double c = static_cast<long double>(dot(a, b));
    for (int l : {0, 1, 2, 3, 10, 57, 100, 250, 400, 499, 500}) {
      double sum = 0;
      for (int m = -l; m <= l; ++m) {
        const std::size_t k = static_cast<std::size_t>(sh_index(l, m));
        ASSERT_TRUE(std::isfinite(ya[k]) && std::isfinite(yb[k]));
        sum += ya[k] * yb[k];
      }
      const double scale = (2.0 * l + 1) / (4 * kPi);
      const double expected = static_cast<double>((2 * l + 1) / (4 * kPiL) * legendre(l, c));
      EXPECT_NEAR(sum, expected, 1e-11 * scale) << "l=" << l;
    }
  }
}

TEST(ShBasis, StaysFiniteAtBand1000) {
  const int L = 1000;
  std::vector<double> y(sh_count(L));
  for (const Vec3& d : {from_angles(1e-6, 0.5), from_angles(kPi / 2, 0.5), Vec3{0, 0, -1}}) {
    sh_eval(d, L, y.data());
    double norm = 0;
    for (int m = -L; m <= L; ++m) norm += y[static_cast<std::size_t>(sh_index(L, m))] * y[static_cast<std::size_t>(sh_index(L, m))];
    EXPECT_NEAR(norm, (2.0 * L + 1) / (4 * kPi), 1e-10 * (2.0 * L + 1));
  }
}

// ------------------------------------------------------------------------------------------
// Projection of functions

void expect_one_hot(const ShCoefficients& c, int l, int m, double tol) {
  for (int ll = 0; ll <= c.band_limit; ++ll)
    for (int mm = -ll; mm <= ll; ++mm)
      EXPECT_NEAR(c.at(ll, mm), (ll == l && mm == m) ? 1.0 : 0.0, tol) << "projecting Y(" << l << "," << m << "): (" << ll << "," << mm << ")";
}

TEST(ShProjection, BasisIsOrthonormalAtBand8) {
  const int L = 8;
  for (int l = 0; l <= L; ++l)
    for (int m = -l; m <= l; ++m)
      expect_one_hot(sh_project_function([&](const Vec3& d) { return sh_basis(l, m, d); }, L), l, m, 1e-10);
}

TEST(ShProjection, BasisIsOrthonormalAtBand200) {
  const int L = 200;
  const std::vector<std::pair<int, int>> picks = sanitized() ? std::vector<std::pair<int, int>>{{200, -137}}
                                                             : std::vector<std::pair<int, int>>{{0, 0}, {137, -51}, {199, 0}, {200, 200}, {200, -3}};
  for (const auto& [l, m] : picks) {
    const ShCoefficients c = sh_project_function([&](const Vec3& d) { return sh_basis(l, m, d); }, L);
    double worst = 0;
    for (int ll = 0; ll <= L; ++ll)
      for (int mm = -ll; mm <= ll; ++mm) worst = std::max(worst, std::abs(c.at(ll, mm) - ((ll == l && mm == m) ? 1.0 : 0.0)));
    EXPECT_LT(worst, 1e-10) << "Y(" << l << "," << m << ")";
  }
}

TEST(ShProjection, RecoversARandomBandLimitedCombination) {
  Rng rng(21);
  ShCoefficients f(10);
  for (double& v : f.c) v = 2 * rng.uniform() - 1;
  const ShCoefficients g = sh_project_function([&](const Vec3& d) { return sh_reconstruct(f, d); }, 10);
  for (std::size_t i = 0; i < f.c.size(); ++i) EXPECT_NEAR(g.c[i], f.c[i], 1e-9) << i;
  // Projected with more bands, the extra ones are empty.
  const ShCoefficients h = sh_project_function([&](const Vec3& d) { return sh_reconstruct(f, d); }, 14);
  for (int l = 0; l <= 14; ++l)
    for (int m = -l; m <= l; ++m) EXPECT_NEAR(h.at(l, m), l <= 10 ? f.at(l, m) : 0.0, 1e-9) << l << "," << m;
}

TEST(ShProjection, PolynomialOfDegreeSixIsBandLimitedToSix) {
  // A polynomial of degree 6 in x, y, z lies in bands 0..6: projected at L = 6 it reconstructs
  // exactly, and projected at L = 9 its bands 7..9 are empty.
  auto f = [](const Vec3& d) {
    const double x = d.x, y = d.y, z = d.z;
    return 0.7 * x * x * x * y * z * z - 1.3 * z * z * z * z * z * z + 0.4 * x * y + 0.9 * y * y * y * y * z - 0.2 * x + 0.35;
  };
  const ShCoefficients c6 = sh_project_function(f, 6), c9 = sh_project_function(f, 9);
  Rng rng(22);
  for (int i = 0; i < 50; ++i) {
    const Vec3 d = uniform_sphere(rng);
    EXPECT_NEAR(sh_reconstruct(c6, d), f(d), 1e-12);
  }
  for (int l = 0; l <= 9; ++l)
    for (int m = -l; m <= l; ++m) EXPECT_NEAR(c9.at(l, m), l <= 6 ? c6.at(l, m) : 0.0, 1e-12) << l << "," << m;
  // c_00 is the mean times sqrt(4 pi): mean of the constant term 0.35 and of -1.3 z^6 (= -1.3/7);
  // the odd and the mixed terms average to zero, y^4 z is odd in z.
  EXPECT_NEAR(c6.at(0, 0), std::sqrt(4 * kPi) * (0.35 - 1.3 / 7), 1e-12);
}

// ------------------------------------------------------------------------------------------
// Projection of point sets

std::vector<double> relative_band_errors(const ShCoefficients& a, const ShCoefficients& b) {
  const std::vector<double> ea = sh_band_energies(a), eb = sh_band_energies(b);
  std::vector<double> r(ea.size());
  for (std::size_t l = 0; l < ea.size(); ++l) r[l] = std::abs(ea[l] - eb[l]) / ea[l];
  return r;
}

TEST(ShProjection, FastPointsMatchExactBandEnergies) {
  const int n = sanitized() ? 1500 : 20000;
  struct Case {
    const char* name;
    double radius;  // 0: whole sphere
  };
  for (const Case& cs : {Case{"near the pole (0.05 rad)", 0.05}, Case{"near the pole (0.4 rad)", 0.4}, Case{"whole sphere", 0}}) {
    Rng rng(31);
    std::vector<Vec3> dirs(static_cast<std::size_t>(n));
    std::vector<double> w(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      dirs[static_cast<std::size_t>(i)] = cs.radius > 0 ? near_pole(rng, cs.radius) : uniform_sphere(rng);
      w[static_cast<std::size_t>(i)] = 0.5 + rng.uniform();
    }
    for (int L : {16, 64}) {
      const ShCoefficients exact = sh_project_points_exact(dirs, w, L), fast = sh_project_points(dirs, w, L);
      const std::vector<double> err = relative_band_errors(exact, fast);
      for (int l = 0; l <= L; ++l) EXPECT_LT(err[static_cast<std::size_t>(l)], 1e-3) << cs.name << ", L=" << L << ", band " << l;
    }
  }
}

TEST(ShProjection, FastPointsMatchExactForSparseSets) {
  // A few points: most rings and buckets are empty, with gaps between the touched ones.
  Rng rng(35);
  for (int n : {1, 2, 7, 40}) {
    std::vector<Vec3> dirs(static_cast<std::size_t>(n));
    for (auto& d : dirs) d = uniform_sphere(rng);
    const std::vector<double> w(dirs.size(), 1.0);
    for (int L : {3, 64}) {
      const std::vector<double> err = relative_band_errors(sh_project_points_exact(dirs, w, L), sh_project_points(dirs, w, L));
      for (int l = 0; l <= L; ++l) EXPECT_LT(err[static_cast<std::size_t>(l)], 1e-3) << n << " points, L=" << L << ", band " << l;
    }
  }
}

TEST(ShProjection, FastPointsAtHighBandNearThePole) {
  // The use of a normal map at a MERL-like lobe: L = 350, normals within 0.3 rad.
  const int n = sanitized() ? 200 : 1500;
  Rng rng(32);
  std::vector<Vec3> dirs(static_cast<std::size_t>(n));
  for (auto& d : dirs) d = near_pole(rng, 0.3);
  const std::vector<double> w(dirs.size(), 1.0 / n);
  const int L = 350;
  const std::vector<double> err = relative_band_errors(sh_project_points_exact(dirs, w, L), sh_project_points(dirs, w, L));
  for (int l = 0; l <= L; ++l) EXPECT_LT(err[static_cast<std::size_t>(l)], 1e-3) << "band " << l;
}

TEST(ShProjection, FastPointsAtThePolesAreExact) {
  for (int L : {0, 5, 64, 350}) {
    const std::vector<Vec3> north(7, Vec3{0, 0, 1}), south(3, Vec3{0, 0, -2.5});  // any length
    const std::vector<double> wn(7, 0.25), ws(3, 0.5);
    const ShCoefficients cn = sh_project_points(north, wn, L), cs = sh_project_points(south, ws, L);
    // Exact up to the rounding of the Legendre recurrence (~l ulp), not of any splat.
    for (int l = 0; l <= L; ++l) {
      const double y = std::sqrt((2.0 * l + 1) / (4 * kPi));
      for (int m = -l; m <= l; ++m) {
        EXPECT_NEAR(cn.at(l, m), m == 0 ? 1.75 * y : 0.0, 1e-12 * y) << "north L=" << L << " (" << l << "," << m << ")";
        EXPECT_NEAR(cs.at(l, m), m == 0 ? (l % 2 ? -1.5 : 1.5) * y : 0.0, 1e-12 * y) << "south L=" << L << " (" << l << "," << m << ")";
      }
    }
  }
}

TEST(ShProjection, FastPointsAreDeterministicAndLinear) {
  Rng rng(33);
  std::vector<Vec3> dirs(5000);
  for (auto& d : dirs) d = near_pole(rng, 0.6);
  const std::vector<double> w(dirs.size(), 0.3), w2(dirs.size(), 0.6);
  const ShCoefficients a = sh_project_points(dirs, w, 40), b = sh_project_points(dirs, w, 40);
  EXPECT_EQ(a, b);
  const ShCoefficients c = sh_project_points(dirs, w2, 40);
  for (std::size_t i = 0; i < a.c.size(); ++i) EXPECT_NEAR(c.c[i], 2 * a.c[i], 1e-12);
  // An empty set projects to zero.
  EXPECT_EQ(sh_project_points({}, {}, 8), ShCoefficients(8));
}

TEST(ShProjection, ExactPointsAreTheBasisSums) {
  Rng rng(34);
  std::vector<Vec3> dirs(700);
  std::vector<double> w(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    dirs[i] = uniform_sphere(rng);
    w[i] = rng.uniform();
  }
  const ShCoefficients c = sh_project_points_exact(dirs, w, 6);
  for (const auto& [l, m] : std::vector<std::pair<int, int>>{{0, 0}, {3, -2}, {6, 6}}) {
    double s = 0;
    for (std::size_t i = 0; i < dirs.size(); ++i) s += w[i] * sh_basis(l, m, dirs[i]);
    EXPECT_NEAR(c.at(l, m), s, 1e-12);
  }
}

// ------------------------------------------------------------------------------------------
// Zonal coefficients of the cosine power lobe

/// sum over a composite 10-point Gauss–Legendre rule on [a, b] of weight x g(s) x P_l(t(s)),
/// l = 0..L, in long double: acc[l] += ... (P_l by Bonnet's recurrence).
template <class T, class G>
void gauss_panels(long double a, long double b, int panels, int L, T t_of, G g_of, std::vector<long double>& acc) {
  static const long double gx[5] = {0.1488743389816312108848260L, 0.4333953941292471907992659L, 0.6794095682990244062343274L,
                                    0.8650633666889845107320967L, 0.9739065285171717200779640L};
  static const long double gw[5] = {0.2955242247147528701738930L, 0.2692667193099963550912269L, 0.2190863625159820439955349L,
                                    0.1494513491505805931457763L, 0.0666713443086881375935688L};
  acc.assign(static_cast<std::size_t>(L) + 1, 0);
  const long double h = (b - a) / panels;
  for (int p = 0; p < panels; ++p)
    for (int k = 0; k < 10; ++k) {
      const long double s = a + h * (p + (1 + (k < 5 ? -gx[k] : gx[k - 5])) / 2), wt = h / 2 * gw[k < 5 ? k : k - 5] * g_of(s);
      const long double t = t_of(s);
      long double p0 = 1, p1 = t;
      for (int l = 0; l <= L; ++l) {
        acc[static_cast<std::size_t>(l)] += wt * (l == 0 ? p0 : p1);
        if (l >= 1) {
          const long double p2 = ((2 * l + 1) * t * p1 - l * p0) / (l + 1);
          p0 = p1;
          p1 = p2;
        }
      }
    }
}

double zonal_from_integral(int l, long double n_plus_1_times_integral) {
  return static_cast<double>(std::sqrt((2 * l + 1) / (4 * kPiL)) * n_plus_1_times_integral);
}

TEST(ShZonal, CosinePowerMatchesQuadrature) {
  // rho_l = sqrt((2l+1)/(4 pi)) (n+1) int_0^1 t^n P_l(t) dt, integrated directly.
  for (double n : {0.0, 1.0, 2.5, 10.0, 100.0}) {
    const int L = 60;
    const std::vector<double> rho = zonal_coefficients_cosine_power(n, L);
    ASSERT_EQ(rho.size(), static_cast<std::size_t>(L) + 1);
    std::vector<long double> acc;
    gauss_panels(0, 1, 400, L, [](long double s) { return s; },
                 [n](long double s) { return (n + 1) * std::pow(s, static_cast<long double>(n)); }, acc);
    for (int l = 0; l <= L; ++l)
      EXPECT_NEAR(rho[static_cast<std::size_t>(l)], zonal_from_integral(l, acc[static_cast<std::size_t>(l)]), 1e-12) << "n=" << n << " l=" << l;
  }
}

TEST(ShZonal, SharpLobeMatchesQuadratureNearTheTop) {
  // n = 7700 (the sharpest MERL fits): the lobe lives within ~0.05 rad of its axis. With
  // t = exp(-z/(n+1)) the integral becomes (n+1) I_l = int_0^inf e^-z P_l(e^(-z/(n+1))) dz,
  // smooth on the scale of z; e^-90 ends it.
  const double n = 7700;
  const int L = 400;
  std::vector<long double> acc;
  gauss_panels(0, 90, sanitized() ? 300 : 3000, L, [n](long double z) { return std::exp(-z / (n + 1)); },
               [](long double z) { return std::exp(-z); }, acc);
  const std::vector<double> rho = zonal_coefficients_cosine_power(n, L);
  for (int l = 0; l <= L; ++l)
    EXPECT_NEAR(rho[static_cast<std::size_t>(l)], zonal_from_integral(l, acc[static_cast<std::size_t>(l)]), 1e-11) << "l=" << l;
  // The large-n limit (n+1) I_l ~ exp(-l(l+1)/(2n)), to within 1% at band 350.
  EXPECT_NEAR(rho[350] / rho[0] / std::sqrt(701.0), std::exp(-350.0 * 351 / (2 * n)), 1e-2 * std::exp(-350.0 * 351 / (2 * n)));
}

TEST(ShZonal, UnitIntegralLobeHasBandZeroOfTheMean) {
  for (double n : {0.0, 1.0, 10.0, 7700.0, 1e5}) EXPECT_NEAR(zonal_coefficients_cosine_power(n, 3)[0], std::sqrt(1 / (4 * kPi)), 1e-15) << n;
}

// ------------------------------------------------------------------------------------------
// Convolution

TEST(ShConvolution, DeltaAtThePoleGivesTheLobe) {
  const int L = 40;
  const std::vector<double> rho = zonal_coefficients_cosine_power(30, L);
  const ShCoefficients delta = sh_project_points_exact({Vec3{0, 0, 1}}, {1.0}, L);
  const ShCoefficients c = sh_convolve_zonal(delta, rho);
  for (int l = 0; l <= L; ++l)
    for (int m = -l; m <= l; ++m) EXPECT_NEAR(c.at(l, m), m == 0 ? rho[static_cast<std::size_t>(l)] : 0.0, 1e-14) << l << "," << m;
}

TEST(ShConvolution, TiltedDeltaGivesTheRotatedLobe) {
  const int L = 80;
  const double n = 10;
  const std::vector<double> rho = zonal_coefficients_cosine_power(n, L);
  const Vec3 d = normalize(Vec3{0.3, -0.5, 0.8});
  const ShCoefficients c = sh_convolve_zonal(sh_project_points_exact({d}, {1.0}, L), rho);
  for (int l = 0; l <= L; l += 3)
    for (int m = -l; m <= l; ++m)
      EXPECT_NEAR(c.at(l, m), std::sqrt(4 * kPi / (2 * l + 1)) * rho[static_cast<std::size_t>(l)] * sh_basis(l, m, d), 1e-13);
  // As a function: the lobe (n+1)/(2 pi) max(0, d.w)^n turned to d (band-limited to 80: the
  // neglected bands of a cos^10 lobe are ~1e-8 of it).
  Rng rng(41);
  for (int i = 0; i < 30; ++i) {
    const Vec3 w = uniform_sphere(rng);
    EXPECT_NEAR(sh_reconstruct(c, w), (n + 1) / (2 * kPi) * std::pow(std::max(0.0, dot(d, w)), n), 1e-6);
  }
}

// ------------------------------------------------------------------------------------------
// Energies and cutoff

TEST(ShEnergy, BandEnergiesSumSquaresPerBand) {
  ShCoefficients f(2);
  f.at(0, 0) = 2;
  f.at(1, -1) = 1;
  f.at(1, 1) = -2;
  f.at(2, 0) = 3;
  f.at(2, -2) = 4;
  EXPECT_EQ(sh_band_energies(f), (std::vector<double>{4, 5, 25}));
}

TEST(ShEnergy, CutoffInterpolatesBetweenBands) {
  // Cumulative 4, 7, 9, 10 of total 10.
  const std::vector<double> e = {4, 3, 2, 1};
  EXPECT_DOUBLE_EQ(sh_energy_cutoff(e, 0.8), 1.5);   // 8 between 7 (band 1) and 9 (band 2)
  EXPECT_DOUBLE_EQ(sh_energy_cutoff(e, 0.99), 2.9);  // 9.9 between 9 and 10
  EXPECT_DOUBLE_EQ(sh_energy_cutoff(e, 0.7), 1.0);   // exactly at band 1
  EXPECT_DOUBLE_EQ(sh_energy_cutoff(e, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(sh_energy_cutoff(e, 0.4), 0.0);   // reached in band 0
  EXPECT_DOUBLE_EQ(sh_energy_cutoff({5, 0, 0}, 0.99), 0.0);
  EXPECT_DOUBLE_EQ(sh_energy_cutoff({99.5, 0.5}, 0.99), 0.0);
  EXPECT_DOUBLE_EQ(sh_energy_cutoff({0, 0, 0}, 0.99), 0.0);
  EXPECT_DOUBLE_EQ(sh_energy_cutoff({}, 0.99), 0.0);
  // A gap of empty bands: 99% of {1, 0, 0, 99} is crossed in band 3.
  EXPECT_DOUBLE_EQ(sh_energy_cutoff({1, 0, 0, 99}, 0.99), 2.0 + 98.0 / 99.0);
}

}  // namespace
}  // namespace inkmat
