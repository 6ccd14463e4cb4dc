// Gloss parameters of paper §4.2 (gloss.h): Pellacini's contrast on hand-computed values and a
// lobe albedo against Monte Carlo; its peak over incidence (the contrast's rho_s) against a scan,
// for MERL shapes whose lobe is weak at normal incidence; the specular sharpness of a flat map against the lobe's own
// cutoff and its large-n closed form, its monotonicity in bump amplitude and exponent, the band
// limit against its truncation rule, and normals against mirror directions.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/gloss.h>
#include <inkmat/abstraction/spherical_harmonics.h>
#include <inkmat/material/procedural.h>

#include "test_support.h"

namespace inkmat {
namespace {

using ::inkmat::testing::sanitized;

using ::inkmat::testing::Rng;

/// One mirror-axis ngan lobe (cxy = -1, cz = 1): at normal incidence its albedo is rho_s exactly.
LafortuneBrdf ngan(double n, double rho_s = 0.2, double rho_d = 0.3) {
  LafortuneParams p;
  p.form = LafortuneForm::ngan;
  p.rho_d = {rho_d, rho_d, rho_d};
  LafortuneLobeParams l;
  l.n = n;
  l.rho_s = {rho_s, rho_s, rho_s};
  p.lobes = {l};
  return LafortuneBrdf(p);
}

LafortuneBrdf lambertian(double rho_d) {
  LafortuneParams p;
  p.rho_d = {rho_d, rho_d, rho_d};
  return LafortuneBrdf(p);
}

Image bumpy(double amplitude, int size = 96) { return normals_from_height(fbm_noise(size, 6, 4, 0.5, 1234), amplitude); }

std::vector<double> squares(const std::vector<double>& v) {
  std::vector<double> s(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) s[i] = v[i] * v[i];
  return s;
}

// ------------------------------------------------------------------------------------------
// Contrast

TEST(GlossContrast, PellaciniOnHandComputedValues) {
  EXPECT_DOUBLE_EQ(pellacini_contrast(0, 0), 0);
  EXPECT_DOUBLE_EQ(pellacini_contrast(0, 0.37), 0);           // no specular: no contrast
  EXPECT_DOUBLE_EQ(pellacini_contrast(0.125, 0), 0.5);        // cbrt(1/8)
  EXPECT_DOUBLE_EQ(pellacini_contrast(0.064, 0), 0.4);        // cbrt(0.064)
  // rho_s = 0.1, rho_d = 0.4: cbrt(0.3) - cbrt(0.2) = 0.66943295 - 0.58480355
  EXPECT_NEAR(pellacini_contrast(0.1, 0.4), 0.08462940, 1e-8);
  // rho_s = 0.875, rho_d = 0.25: cbrt(1) - cbrt(0.125) = 0.5
  EXPECT_NEAR(pellacini_contrast(0.875, 0.25), 0.5, 1e-15);
}

TEST(GlossContrast, LambertianHasNone) {
  const SpecularContrast c = specular_contrast(lambertian(0.6), 0.5);
  EXPECT_EQ(c.rho_s, 0);
  EXPECT_DOUBLE_EQ(c.rho_d, 0.3);  // luminance(rho_d) x mean diffuse-map luminance
  EXPECT_EQ(c.contrast, 0);
}

TEST(GlossContrast, LobeAlbedoMatchesMonteCarlo) {
  // rho_s of the contrast is the lobes' peak directional albedo, at normal incidence for this
  // mirror-axis lobe, against a seeded Monte Carlo estimate by uniform hemisphere samples (jittered on a 1000 x 1000 grid
  // in (cos theta, phi), 10^6 samples): integral of f(wi, z) cos(theta_i) d wi.
  const LafortuneBrdf brdf = ngan(50, 0.3, 0.1);
  const SpecularContrast c = specular_contrast(brdf);
  const int side = sanitized() ? 300 : 1000;
  Rng rng(51);
  double sum = 0;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const double z = (i + rng.uniform()) / side, phi = 2 * kPi * (j + rng.uniform()) / side;
      const double r = std::sqrt(std::max(0.0, 1 - z * z));
      const Vec3 wi{r * std::cos(phi), r * std::sin(phi), z};
      sum += luminance(brdf.eval_lobes(wi, {0, 0, 1})) * z;
    }
  const double mc = sum * 2 * kPi / (static_cast<double>(side) * side);  // pdf 1/(2 pi)
  EXPECT_NEAR(c.rho_s, mc, 0.01 * mc);
  EXPECT_NEAR(c.rho_s, 0.3, 1e-3);  // the ngan normalisation makes it rho_s itself
  EXPECT_NEAR(c.rho_d, 0.1, 1e-15);
  EXPECT_NEAR(c.contrast, std::cbrt(c.rho_s + 0.05) - std::cbrt(0.05), 1e-15);
}

/// A one-lobe ngan BRDF of the given shape (the MERL fits' form).
LafortuneBrdf ngan_shape(double cxy, double cz, double n, double rho_s, double rho_d = 0.1) {
  LafortuneParams p;
  p.form = LafortuneForm::ngan;
  p.rho_d = {rho_d, rho_d, rho_d};
  LafortuneLobeParams l;
  l.cxy = {cxy, cxy, cxy};
  l.cz = {cz, cz, cz};
  l.n = n;
  l.rho_s = {rho_s, rho_s, rho_s};
  p.lobes = {l};
  return LafortuneBrdf(p);
}

// Shapes of MERL one-lobe fits (Ngan et al. 2005): C_xy, C_z, n.
struct Shape {
  const char* name;
  double cxy, cz, n;
};
constexpr Shape kGrayPlastic{"gray-plastic", -0.579, 0.573, 978};
constexpr Shape kMerlShapes[] = {kGrayPlastic,
                                 {"pure-rubber", -0.638, 0.432, 29.9},
                                 {"special-walnut-224", -0.629, 0.456, 27.9},
                                 {"beige-fabric", -0.707, 5.09e-8, 2.29},
                                 {"chrome", -0.577, 0.577, 6630}};

TEST(GlossContrast, AnNganLobeWithCzBelowCxyIsWeakAtNormalIncidence) {
  // The defect the peak albedo fixes: at normal incidence the lobe's axis is (0, 0, C_z /
  // max(|C_xy|, C_z)), so its albedo there is exactly rho_s (C_z/|C_xy|)^n: 4e-5 rho_s for
  // gray-plastic, whose fit then had a contrast of 0.0000.
  for (const Shape& s : kMerlShapes) {
    const double ratio = std::min(1.0, s.cz / std::fabs(s.cxy));
    const LafortuneBrdf brdf = ngan_shape(s.cxy, s.cz, s.n, 0.3);
    EXPECT_NEAR(luminance(brdf.lobe_albedo({0, 0, 1})), 0.3 * std::pow(ratio, s.n), 1e-3 * 0.3 * std::pow(ratio, s.n))
        << s.name;
  }
  const LafortuneBrdf gray = ngan_shape(kGrayPlastic.cxy, kGrayPlastic.cz, kGrayPlastic.n, 0.3);
  EXPECT_LT(luminance(gray.lobe_albedo({0, 0, 1})), 1e-4 * 0.3);
}

TEST(GlossContrast, PeakAlbedoIsTheMaximumOverIncidence) {
  // Against a plain scan of the incidence angle; the search must find at least the scan's
  // maximum and not much more (the scan's step bounds how far it can miss the top).
  const int steps = sanitized() ? 45 : 180;
  const double slack = sanitized() ? 1e-2 : 1e-3;  // gray-plastic's hump is the narrowest: 0.35% at 45
  for (const Shape& s : kMerlShapes) {
    const LafortuneBrdf brdf = ngan_shape(s.cxy, s.cz, s.n, 0.3);
    double scan = 0, at = 0;
    for (int i = 0; i <= steps; ++i) {
      const double t = 0.5 * kPi * i / steps;
      const double a = luminance(brdf.lobe_albedo({std::sin(t), 0, std::cos(t)}));
      if (a > scan) {
        scan = a;
        at = t;
      }
    }
    const LobeAlbedoPeak peak = peak_lobe_albedo(brdf);
    std::cout << "[ report ] " << s.name << ": albedo at normal incidence " << luminance(brdf.lobe_albedo({0, 0, 1}))
              << ", peak " << peak.albedo << " at " << peak.incidence_rad * 180 / kPi << " deg (rho_s 0.3)\n";
    EXPECT_GE(peak.albedo, scan * (1 - 1e-12)) << s.name;
    EXPECT_LE(peak.albedo, scan * (1 + slack)) << s.name;
    EXPECT_NEAR(peak.incidence_rad, at, 0.5 * kPi / steps + 1e-6) << s.name;
    EXPECT_EQ(specular_contrast(brdf).rho_s, peak.albedo) << s.name;
  }
  EXPECT_EQ(peak_lobe_albedo(lambertian(0.5)).albedo, 0);
}

TEST(GlossContrast, MirrorAxisLobeKeepsItsNormalIncidenceValue) {
  // |C_xy| = C_z: the lobe has its full strength at every incidence and its albedo falls with
  // the cosine and the horizon, so the peak is normal incidence's, exactly as before.
  for (double n : {4.0, 50.0, 1000.0, 7700.0}) {
    const LafortuneBrdf brdf = ngan(n, 0.2);
    const LobeAlbedoPeak peak = peak_lobe_albedo(brdf);
    EXPECT_EQ(peak.albedo, luminance(brdf.lobe_albedo({0, 0, 1}))) << n;
    EXPECT_EQ(peak.incidence_rad, 0) << n;
    EXPECT_NEAR(peak.albedo, 0.2, 1e-3) << n;
  }
}

TEST(GlossContrast, GrayPlasticStandsOutAndContrastRisesWithRhoS) {
  // MERL gray-plastic's fit (rho_d, rho_s as luminance): 0.0000 at normal incidence; the peak
  // albedo (0.040 at 77 degrees) gives 0.083.
  const LafortuneBrdf gray = ngan_shape(kGrayPlastic.cxy, kGrayPlastic.cz, kGrayPlastic.n, 0.3003, 0.0931);
  const SpecularContrast c = specular_contrast(gray);
  EXPECT_GT(c.contrast, 0.05);
  EXPECT_LT(c.contrast, 0.15);
  // A controlled series: one shape, rho_d fixed, rho_s doubled in steps. The albedo is linear
  // in rho_s, so its peak keeps its angle and scales with it, and the contrast rises.
  for (const Shape& s : {kGrayPlastic, kMerlShapes[1], kMerlShapes[4]}) {
    double previous = 0;
    const double unit = peak_lobe_albedo(ngan_shape(s.cxy, s.cz, s.n, 1.0)).albedo;
    for (double rho_s : {0.025, 0.05, 0.1, 0.2, 0.4, 0.8}) {
      const SpecularContrast ci = specular_contrast(ngan_shape(s.cxy, s.cz, s.n, rho_s, 0.2));
      EXPECT_NEAR(ci.rho_s, rho_s * unit, 1e-9 * unit) << s.name << " " << rho_s;
      EXPECT_GT(ci.contrast, previous + 1e-3) << s.name << " " << rho_s;
      previous = ci.contrast;
    }
  }
}

// ------------------------------------------------------------------------------------------
// Names

TEST(GlossNames, DistributionRoundTripsAndRejectsOthers) {
  for (NormalDistribution d : {NormalDistribution::normals, NormalDistribution::mirrored})
    EXPECT_EQ(normal_distribution_from_string(to_string(d)), d);
  EXPECT_EQ(to_string(NormalDistribution::normals), "normals");
  EXPECT_EQ(to_string(NormalDistribution::mirrored), "mirrored");
  EXPECT_THROW(normal_distribution_from_string("Normals"), std::invalid_argument);
  EXPECT_THROW(normal_distribution_from_string(""), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// Lobe mixture

TEST(GlossLobes, MixtureIsWeightedByEachLobesAlbedo) {
  LafortuneParams p;
  p.form = LafortuneForm::ngan;
  LafortuneLobeParams a, b;
  a.n = 20;
  a.rho_s = {0.2, 0.2, 0.2};
  b.n = 500;
  b.rho_s = {0.05, 0.05, 0.05};
  p.lobes = {a, b};
  const std::vector<double> mix = lobe_zonal_coefficients(LafortuneBrdf(p), 30);
  const std::vector<double> ra = zonal_coefficients_cosine_power(20, 30), rb = zonal_coefficients_cosine_power(500, 30);
  ASSERT_EQ(mix.size(), 31u);
  for (std::size_t l = 0; l <= 30; ++l) EXPECT_NEAR(mix[l], 0.2 * ra[l] + 0.05 * rb[l], 1e-4 * ra[0]) << l;
  EXPECT_EQ(lobe_zonal_coefficients(lambertian(0.5), 4), std::vector<double>(5, 0.0));
}

// ------------------------------------------------------------------------------------------
// Sharpness

TEST(GlossSharpness, WithoutLobesEverythingIsZero) {
  const Image n = bumpy(8, 32);
  EXPECT_EQ(specular_sharpness(lambertian(0.5), &n), SpecularSharpness{});
  EXPECT_EQ(specular_sharpness(ngan(100, 0.0), nullptr), SpecularSharpness{});  // a lobe that reflects nothing
}

TEST(GlossSharpness, FlatMapGivesTheLobesOwnCutoff) {
  const Image flat = flat_normals(48, 40);
  for (double n : {10.0, 180.0, 1000.0}) {
    const SpecularSharpness s = specular_sharpness(ngan(n), &flat), none = specular_sharpness(ngan(n), nullptr);
    const std::vector<double> rho = zonal_coefficients_cosine_power(n, s.band_limit);
    const double own = sh_energy_cutoff(squares(rho), 0.99);
    EXPECT_NEAR(s.sharpness, own, 1e-9 * own) << n;
    EXPECT_NEAR(s.lobe_cutoff, own, 1e-9 * own) << n;
    EXPECT_NEAR(none.sharpness, own, 1e-9 * own) << n;
    EXPECT_EQ(none.lobe_cutoff, s.lobe_cutoff);
    ASSERT_EQ(s.normal_band_energy.size(), static_cast<std::size_t>(s.band_limit) + 1);
    for (int l = 0; l <= s.band_limit; ++l)  // a delta at +z: E_l = (2l+1)/(4 pi)
      EXPECT_NEAR(s.normal_band_energy[static_cast<std::size_t>(l)], (2.0 * l + 1) / (4 * kPi), 1e-12 * (2.0 * l + 1));
  }
  const SpecularSharpness phong10 = specular_sharpness(ngan(10), nullptr);
  std::cout << "[ report ] flat Phong-10 lobe: 99% cutoff " << phong10.lobe_cutoff << " (band limit " << phong10.band_limit << ")\n";
}

TEST(GlossSharpness, SharpLobeCutoffFollowsItsClosedForm) {
  // For large n, (n+1) I_l -> exp(-l(l+1)/(2n)) (each ratio (n-l+2)/(n+l+1) ~ exp(-(2l-1)/n),
  // summed over l, l-2, ...), so E_l ~ (2l+1)/(4 pi) exp(-l(l+1)/n) and the energy up to band l
  // is ~ n/(4 pi) (1 - exp(-(l+1)^2/n)) (sum of (2k+1) e^(-k(k+1)/n) as an integral in
  // u = k(k+1), from -1/4 to (l+1)^2 - 1/4). 99% of it: (l+1)^2 = n ln 100, l = sqrt(n ln 100) - 1.
  for (double n : {1000.0, 7700.0}) {
    const SpecularSharpness s = specular_sharpness(ngan(n), nullptr);
    const double x = std::sqrt(n * std::log(100.0));
    EXPECT_NEAR(s.lobe_cutoff, x, 0.03 * x) << n;         // the brief form, within a few %
    EXPECT_NEAR(s.lobe_cutoff, x - 1, 0.002 * x) << n;    // with the -1 of the sum's offset
    std::cout << "[ report ] flat lobe n=" << n << ": cutoff " << s.lobe_cutoff << ", band limit " << s.band_limit
              << (s.band_capped ? " (capped)" : "") << "\n";
  }
  std::cout << "[ report ] flat lobe n=180: cutoff " << specular_sharpness(ngan(180), nullptr).lobe_cutoff << ", band limit "
            << specular_sharpness(ngan(180), nullptr).band_limit << "\n";
}

TEST(GlossSharpness, FallsAsBumpsGrow) {
  const LafortuneBrdf brdf = ngan(300);
  double previous = 1e300;
  for (double a : {0.0, 1.0, 2.0, 4.0, 8.0, 16.0}) {
    const Image map = bumpy(a);
    const double s = specular_sharpness(brdf, &map).sharpness;
    EXPECT_LT(s, previous) << "amplitude " << a;
    previous = s;
  }
}

TEST(GlossSharpness, RisesWithTheExponent) {
  const Image map = bumpy(3);
  double previous = -1;
  for (double n : {5.0, 20.0, 80.0, 300.0, 1200.0, 5000.0}) {
    const SpecularSharpness s = specular_sharpness(ngan(n), &map);
    EXPECT_GT(s.sharpness, previous) << "n = " << n;
    EXPECT_LT(s.sharpness, s.lobe_cutoff) << "n = " << n;  // bumps only blur
    previous = s.sharpness;
  }
}

/// Flat-lobe energies rho_l^2, l = 0..lmax, independent of the code's Parseval total.
std::vector<double> flat_energies(double n, int lmax) { return squares(zonal_coefficients_cosine_power(n, lmax)); }

TEST(GlossSharpness, BandLimitIsTheSmallestMeetingTheTolerance) {
  for (double n : {1.0, 10.0, 180.0, 1000.0, 7700.0}) {
    const SharpnessOptions opt;
    const SpecularSharpness s = specular_sharpness(ngan(n), nullptr, opt);
    ASSERT_FALSE(s.band_capped) << n;
    // Tails beyond L, summed directly up to where the lobe is negligible (or slowly decaying
    // odd bands for small n: far enough that what is left is < 1e-12 of band 0).
    const std::vector<double> e = flat_energies(n, 20000);
    auto tail = [&](int L) {
      double t = 0;
      for (std::size_t l = e.size() - 1; l > static_cast<std::size_t>(L); --l) t += e[l];
      return t;
    };
    const int L = s.band_limit;
    EXPECT_LE(tail(L), opt.truncation_tolerance * e[0]) << n;
    EXPECT_GT(tail(L - 1), opt.truncation_tolerance * e[0]) << n;
    EXPECT_NEAR(s.truncation_bound, tail(L) / e[0], 1e-7) << n;
    EXPECT_EQ(s.lobe_zonal.size(), static_cast<std::size_t>(L) + 1);
    EXPECT_EQ(s.convolved_band_energy.size(), static_cast<std::size_t>(L) + 1);
  }
}

TEST(GlossSharpness, TruncationChangesLittle) {
  const Image map = bumpy(2, sanitized() ? 48 : 128);
  for (double n : {180.0, 2000.0}) {
    SharpnessOptions base, finer;
    finer.truncation_tolerance = 1e-6;
    finer.band_cap = 1024;
    const SpecularSharpness a = specular_sharpness(ngan(n), &map, base), b = specular_sharpness(ngan(n), &map, finer);
    EXPECT_GT(b.band_limit, a.band_limit);
    EXPECT_NEAR(a.sharpness, b.sharpness, 0.005 * b.sharpness) << n;
    EXPECT_NEAR(a.lobe_cutoff, b.lobe_cutoff, 0.005 * b.lobe_cutoff) << n;
  }
}

TEST(GlossSharpness, CapIsReachedOnlyAboveSixteenThousand) {
  // gloss.h states where band_cap = 512 starts to bind at the default tolerance: n ~ 15874.
  EXPECT_FALSE(specular_sharpness(ngan(15800), nullptr).band_capped);
  const SpecularSharpness capped = specular_sharpness(ngan(15950), nullptr);
  EXPECT_TRUE(capped.band_capped);
  EXPECT_EQ(capped.band_limit, 512);
  EXPECT_GT(capped.truncation_bound, SharpnessOptions{}.truncation_tolerance);
  SharpnessOptions wide;
  wide.band_cap = 800;
  EXPECT_FALSE(specular_sharpness(ngan(15950), nullptr, wide).band_capped);
}

TEST(GlossSharpness, MirrorDirectionsSpreadMore) {
  const Image map = bumpy(3), flat = flat_normals(32, 32);
  SharpnessOptions mirrored;
  mirrored.distribution = NormalDistribution::mirrored;
  const LafortuneBrdf brdf = ngan(400);
  EXPECT_LT(specular_sharpness(brdf, &map, mirrored).sharpness, specular_sharpness(brdf, &map).sharpness);
  EXPECT_DOUBLE_EQ(specular_sharpness(brdf, &flat, mirrored).sharpness, specular_sharpness(brdf, &flat).sharpness);
}

TEST(GlossSharpness, SharpMerlLobeOnABumpyMap) {
  // n = 7700 asks for L ~ 350; the map goes through the fast projection at that band.
  const Image map = bumpy(1, sanitized() ? 32 : 256);
  const SpecularSharpness s = specular_sharpness(ngan(7700), &map);
  EXPECT_FALSE(s.band_capped);
  EXPECT_GT(s.band_limit, 300);
  EXPECT_LT(s.sharpness, s.lobe_cutoff);
  EXPECT_GT(s.sharpness, 0);
  EXPECT_EQ(specular_sharpness(ngan(7700), &map), s);  // deterministic
}

/// Legendre polynomial P_l(t) by Bonnet's recurrence.
double legendre(int l, double t) {
  double previous = 1, current = t;
  if (l == 0) return previous;
  for (int k = 1; k < l; ++k) {
    const double next = ((2.0 * k + 1) * t * current - k * previous) / (k + 1);
    previous = current;
    current = next;
  }
  return current;
}

TEST(GlossSharpness, PhongTenOnABumpyMapMatchesTheAdditionTheorem) {
  // An expectation that does not go through the code's SH projection: by the addition theorem,
  // sum_m Y_lm(a) Y_lm(b) = (2l+1)/(4 pi) P_l(a.b), so the band energy of N equal-weight normals
  // is E_l = (2l+1)/(4 pi) mean_ij P_l(n_i.n_j), and after the convolution
  // (sqrt(4 pi/(2l+1)) rho_l per band) rho_l^2 mean_ij P_l(n_i.n_j). The 99% cutoff of that is
  // the sharpness. The code's fast projection keeps band energies within ~1e-3 relative
  // (spherical_harmonics.h); at the crossing band that moves the interpolated cutoff by well
  // under 0.01 band here (measured: < 1e-4), so 0.01 is the tolerance. The paper's Fig. 6 gets
  // 4.94 for Phong-10 on its (unpublished) map; ours are printed for the report.
  const int size = sanitized() ? 24 : 48;
  for (double a : {2.0, 4.0, 8.0}) {
    const Image map = bumpy(a, size);
    const SpecularSharpness s = specular_sharpness(ngan(10), &map);
    std::vector<Vec3> normals;
    for (std::size_t i = 0; i < map.pixel_count(); ++i) {
      const Vec3 n{static_cast<double>(map.plane(0)[i]), static_cast<double>(map.plane(1)[i]),
                   static_cast<double>(map.plane(2)[i])};
      normals.push_back(n / length(n));
    }
    const std::vector<double> rho = zonal_coefficients_cosine_power(10, s.band_limit);
    std::vector<double> energy(rho.size(), 0.0);
    for (const Vec3& u : normals)
      for (const Vec3& v : normals) {
        const double t = std::clamp(dot(u, v), -1.0, 1.0);
        for (std::size_t l = 0; l < energy.size(); ++l) energy[l] += legendre(static_cast<int>(l), t);
      }
    const double pairs = static_cast<double>(normals.size()) * static_cast<double>(normals.size());
    for (std::size_t l = 0; l < energy.size(); ++l) energy[l] *= rho[l] * rho[l] / pairs;
    const double expected = sh_energy_cutoff(energy, 0.99);
    EXPECT_NEAR(s.sharpness, expected, 0.01) << "amplitude " << a;
    // The bumps must matter: a flat map's cutoff differs by far more than the tolerance.
    EXPECT_LT(expected, s.lobe_cutoff - 0.1) << "amplitude " << a;
    std::cout << "[ report ] Phong-10 on fbm bumps of amplitude " << a << ": sharpness " << s.sharpness
              << " (addition theorem " << expected << ", flat " << s.lobe_cutoff << ")\n";
  }
}

}  // namespace
}  // namespace inkmat
