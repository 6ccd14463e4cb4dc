// The Lafortune BRDF (both forms) against its defining formulas, evaluated independently in
// long double; its directional albedo against closed forms and Monte Carlo; and the published
// fits under ../shared/data/brdf (skipped when that folder is absent).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/material/lafortune.h>
#include <inkmat/material/merl_fits.h>

#include "test_support.h"

namespace inkmat {
namespace {

using ::inkmat::testing::sanitized;

constexpr long double kPiL = 3.141592653589793238462643383279502884L;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// ----------------------------------------------------------------------------------------
// Deterministic random numbers: mt19937_64 is fully specified by the standard, and the
// conversion to [0,1) is done here (std::uniform_real_distribution is implementation-defined).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1p-53; }  // [0, 1)

 private:
  std::mt19937_64 g_;
};

/// Uniform on the open upper hemisphere (z in (0, 1]).
Vec3 upper_hemisphere(Rng& rng) {
  const double z = 1.0 - rng.uniform();
  const double r = std::sqrt(std::max(0.0, 1 - z * z));
  const double phi = 2 * kPi * rng.uniform();
  return {r * std::cos(phi), r * std::sin(phi), z};
}

/// A direction at polar angle theta (degrees) from the normal, in the xz plane.
Vec3 incidence(double degrees) {
  const double t = degrees * kPi / 180;
  return {std::sin(t), 0, std::cos(t)};
}

/// cos^n-distributed around the unit vector `axis`, from two numbers in [0,1); also returns
/// cos(theta) to the axis. pdf = (n+1)/(2 pi) cos^n(theta).
Vec3 power_cosine_from(double u1, double u2, const Vec3& axis, double n, double* cos_theta = nullptr) {
  const double c = std::pow(1.0 - u1, 1.0 / (n + 1));  // 1-u1 in (0,1]
  const double s = std::sqrt(std::max(0.0, 1 - c * c));
  const double phi = 2 * kPi * u2;
  if (cos_theta) *cos_theta = c;
  return normalize(Frame::around(axis).to_world({s * std::cos(phi), s * std::sin(phi), c}));
}

Vec3 power_cosine(Rng& rng, const Vec3& axis, double n, double* cos_theta = nullptr) {
  const double u1 = rng.uniform();
  const double u2 = rng.uniform();
  return power_cosine_from(u1, u2, axis, n, cos_theta);
}

// ----------------------------------------------------------------------------------------
// The defining formulas (lafortune.h), written out again per channel in long double, with no
// log space: long double reaches 1e-4951, so C^n for n ~ 10^4 is still representable.

/// One (lobe, channel) as an explicit formula: scale * max(0, cxy (x x' + y y') + cz z z')^n.
struct RawLobe {
  long double cxy = 0, cz = 0, n = 0, scale = 0;
  long double base(const Vec3& wi, const Vec3& wo) const {
    const long double xy = static_cast<long double>(wi.x) * wo.x + static_cast<long double>(wi.y) * wo.y;
    const long double zz = static_cast<long double>(wi.z) * wo.z;
    return cxy * xy + cz * zz;
  }
  long double value(const Vec3& wi, const Vec3& wo) const {
    const long double b = base(wi, wo);
    if (!(b > 0) || scale == 0) return 0;  // a negative base clamps to 0 (also for n = 0)
    return scale * std::pow(b, n);
  }
  /// The same in double (fast; parts below 1e-308 underflow to 0, negligible in integrals).
  double value_double(const Vec3& wi, const Vec3& wo) const {
    const double b = static_cast<double>(cxy) * (wi.x * wo.x + wi.y * wo.y) + static_cast<double>(cz) * (wi.z * wo.z);
    if (!(b > 0) || scale == 0) return 0;
    return static_cast<double>(scale) * std::pow(b, static_cast<double>(n));
  }
  /// Unnormalised axis (cxy wo.x, cxy wo.y, cz wo.z): base = wi . axis.
  Vec3 axis(const Vec3& wo) const {
    return {static_cast<double>(cxy) * wo.x, static_cast<double>(cxy) * wo.y, static_cast<double>(cz) * wo.z};
  }
};

/// The raw lobes of each channel, straight from the parameters (not from SpecularLobe).
std::vector<RawLobe> raw_lobes(const LafortuneParams& p, int c) {
  std::vector<RawLobe> out;
  for (const auto& l : p.lobes) {
    RawLobe r;
    r.n = l.n;
    if (p.form == LafortuneForm::classic) {
      r.cxy = l.cxy[c];
      r.cz = l.cz[c];
      r.scale = 1;
    } else {  // ngan: one shape per lobe (channel 0's), normalised by max(|Cxy|, |Cz|)
      const long double m = std::max(std::abs(static_cast<long double>(l.cxy.x)), std::abs(static_cast<long double>(l.cz.x)));
      if (m == 0) continue;
      r.cxy = l.cxy.x / m;
      r.cz = l.cz.x / m;
      r.scale = l.rho_s[c] * (static_cast<long double>(l.n) + 2) / (2 * kPiL);
    }
    if (r.scale != 0 && (r.cxy != 0 || r.cz != 0)) out.push_back(r);
  }
  return out;
}

long double direct_lobes(const LafortuneParams& p, int c, const Vec3& wi, const Vec3& wo) {
  long double sum = 0;
  for (const auto& r : raw_lobes(p, c)) sum += r.value(wi, wo);
  return sum;
}

/// Relative-error budget of the library's double evaluation of one lobe channel: the base
/// is a sum of three products (rounding relative to the sum of their magnitudes, which is
/// large when they cancel), then raised to n in log space (error amplified by n).
double lobe_tolerance(const RawLobe& r, const Vec3& wi, const Vec3& wo, double rel_floor) {
  const long double b = r.base(wi, wo);
  if (!(b > 0)) return rel_floor;
  const long double mag = std::abs(r.cxy * wi.x * wo.x) + std::abs(r.cxy * wi.y * wo.y) + std::abs(r.cz * wi.z * wo.z);
  const double cond = static_cast<double>(mag / b);
  const double n = static_cast<double>(r.n);
  return rel_floor + 64 * kEps * (1 + n * (cond + 1));
}

/// Direction pairs spread over the hemisphere plus pairs near each lobe's peak (where the
/// lobe is not negligible): wi drawn cos^n around the lobe axis, kept when above the horizon.
std::vector<std::pair<Vec3, Vec3>> direction_pairs(Rng& rng, const LafortuneParams& p, int per_kind) {
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (int i = 0; i < per_kind; ++i) pairs.emplace_back(upper_hemisphere(rng), upper_hemisphere(rng));
  std::vector<RawLobe> lobes;
  for (int c = 0; c < 3; ++c)
    for (const auto& r : raw_lobes(p, c)) lobes.push_back(r);
  if (lobes.empty()) return pairs;
  int made = 0, tries = 0;
  while (made < per_kind && tries < 100 * per_kind) {
    ++tries;
    const RawLobe& r = lobes[static_cast<std::size_t>(tries) % lobes.size()];
    const Vec3 wo = upper_hemisphere(rng);
    const Vec3 d = r.axis(wo);
    if (!(length(d) > 0)) continue;
    const Vec3 wi = power_cosine(rng, normalize(d), static_cast<double>(r.n));
    if (!(wi.z > 1e-6)) continue;
    pairs.emplace_back(wi, wo);
    ++made;
  }
  return pairs;
}

std::string pair_text(const Vec3& wi, const Vec3& wo) {
  std::ostringstream os;
  os.precision(17);
  os << "wi=(" << wi.x << "," << wi.y << "," << wi.z << ") wo=(" << wo.x << "," << wo.y << "," << wo.z << ")";
  return os.str();
}

/// Checks every channel of eval_lobes against the formula; values too small for a normal
/// double (< 1e-290) only need to be tiny and non-negative.
void expect_matches_formula(const LafortuneParams& p, const std::vector<std::pair<Vec3, Vec3>>& pairs,
                            const std::string& label) {
  const LafortuneBrdf brdf(p);
  int failures = 0;
  for (const auto& [wi, wo] : pairs) {
    const Vec3 got = brdf.eval_lobes(wi, wo);
    const Vec3 full = brdf.eval(wi, wo);
    for (int c = 0; c < 3 && failures < 10; ++c) {
      const long double want = direct_lobes(p, c, wi, wo);
      double tol = 0;
      for (const auto& r : raw_lobes(p, c)) tol = std::max(tol, lobe_tolerance(r, wi, wo, 1e-13));
      ASSERT_TRUE(std::isfinite(got[c])) << label << " channel " << c << " " << pair_text(wi, wo);
      if (want > 1e-290L) {
        const double err = static_cast<double>(std::abs(got[c] - want) / want);
        if (err > tol) ++failures;
        EXPECT_LE(err, tol) << label << " channel " << c << " " << pair_text(wi, wo) << " got " << got[c]
                            << " want " << static_cast<double>(want);
      } else {
        EXPECT_GE(got[c], 0.0) << label;
        EXPECT_LE(got[c], 1e-280) << label << " channel " << c << " " << pair_text(wi, wo);
      }
      // eval = rho_d / pi + eval_lobes
      EXPECT_NEAR(full[c], p.rho_d[c] / kPi + got[c], 1e-15 * (1 + std::abs(full[c]))) << label;
    }
  }
}

LafortuneLobeParams lobe(Vec3 cxy, Vec3 cz, double n, Vec3 rho_s = {0, 0, 0}) {
  LafortuneLobeParams l;
  l.cxy = cxy;
  l.cz = cz;
  l.n = n;
  l.rho_s = rho_s;
  return l;
}

LafortuneParams classic(Vec3 rho_d, std::vector<LafortuneLobeParams> lobes) {
  LafortuneParams p;
  p.form = LafortuneForm::classic;
  p.rho_d = rho_d;
  p.lobes = std::move(lobes);
  return p;
}

LafortuneParams ngan(Vec3 rho_d, std::vector<LafortuneLobeParams> lobes) {
  LafortuneParams p;
  p.form = LafortuneForm::ngan;
  p.rho_d = rho_d;
  p.lobes = std::move(lobes);
  return p;
}

Vec3 same(double v) { return {v, v, v}; }

/// Parameter sets exercising both forms: per-channel classic coefficients (proportional and
/// not, with a channel switched off), several lobes, negative Cz (back-scatter below the
/// mirror), positive Cxy (retro-reflection), non-integer and zero exponents.
std::vector<std::pair<std::string, LafortuneParams>> parameter_sets() {
  return {
      {"classic single shared lobe", classic({0.2, 0.3, 0.4}, {lobe(same(-1.02), same(0.98), 25)})},
      {"classic proportional channels", classic({0.1, 0.1, 0.1}, {lobe({-1.01, -0.9, -0.8}, {0.99, 0.891, 0.792}, 40)})},
      {"classic per-channel shapes", classic({0.05, 0.1, 0.2}, {lobe({-1.03, -0.7, -0.95}, {0.6, 1.01, 0.3}, 12.5)})},
      {"classic channel off, others differ",
       classic({0, 0, 0}, {lobe({0, -1.0, -0.5}, {0, 1.0, 1.0}, 3), lobe({-0.9, 0, -0.8}, {0.2, 0, 0.9}, 7)})},
      {"classic three lobes, negative Cz and positive Cxy",
       classic({0.3, 0.2, 0.1},
               {lobe({0.87, 0.86, 0.67}, {0.80, 0.77, 0.59}, 21.8), lobe({-0.45, -0.41, -0.48}, {0.023, 0.018, 0.23}, 2.77),
                lobe({-1.09, -1.10, -1.11}, {-1.35, -2.71, -1.57}, 17.97), lobe({1.005, 1.005, 1.005}, same(-0.2055), 94.1)})},
      {"classic zero exponent", classic({0, 0, 0}, {lobe({-0.5, 0.3, -1.0}, {0.5, 0.2, -0.1}, 0)})},
      {"ngan mirror lobe", ngan({0.1, 0.2, 0.3}, {lobe(same(-0.579), same(0.574), 630, {0.322, 0.193, 0.105})})},
      {"ngan broad off-specular + retro", ngan({0.3, 0.3, 0.3},
                                                {lobe(same(-0.652), same(0.386), 18.6, {0.235, 0.0442, 0.0111}),
                                                 lobe(same(0.5), same(0.7), 3.5, {0.1, 0.2, 0.05})})},
      {"ngan negative Cz", ngan({0, 0, 0}, {lobe(same(-0.8), same(-0.3), 4, {0.5, 0.4, 0.3})})},
      {"ngan grazing lobe (Cz ~ 0)", ngan({0.241, 0.141, 0.0842}, {lobe(same(-0.707), same(5.09e-8), 2.29, {0.1, 0.0653, 0.0371})})},
  };
}

// ----------------------------------------------------------------------------------------

TEST(LafortuneEval, MatchesTheDefiningFormulaPerChannel) {
  Rng rng(11);
  const int count = sanitized() ? 150 : 600;
  for (const auto& [label, p] : parameter_sets()) {
    SCOPED_TRACE(label);
    expect_matches_formula(p, direction_pairs(rng, p, count), label);
  }
}

TEST(LafortuneEval, ChannelWithoutCoefficientsDoesNotBorrowAnotherShape) {
  // Red switched off; green and blue have different shapes. Blue must use its own (Cxy, Cz).
  const LafortuneParams p = classic({0, 0, 0}, {lobe({0, -1.0, -0.5}, {0, 1.0, 1.0}, 3)});
  const LafortuneBrdf brdf(p);
  const Vec3 wo = normalize(Vec3{0.5, 0.2, 0.8});
  const Vec3 wi = normalize(Vec3{-0.4, -0.1, 0.9});
  const double xy = wi.x * wo.x + wi.y * wo.y, zz = wi.z * wo.z;
  const Vec3 f = brdf.eval_lobes(wi, wo);
  EXPECT_EQ(f.x, 0.0);
  EXPECT_NEAR(f.y, std::pow(-1.0 * xy + 1.0 * zz, 3), 1e-13);
  EXPECT_NEAR(f.z, std::pow(-0.5 * xy + 1.0 * zz, 3), 1e-13);
}

void expect_reciprocal(const LafortuneParams& p, const std::vector<std::pair<Vec3, Vec3>>& pairs, bool strict) {
  const LafortuneBrdf brdf(p);
  for (const auto& [wi, wo] : pairs) {
    const Vec3 a = brdf.eval(wi, wo), b = brdf.eval(wo, wi);
    for (int c = 0; c < 3; ++c) {
      const double scale = std::max(a[c], b[c]);
      if (scale < 1e-290) continue;  // subnormal: no relative precision left
      double tol = 1e-12;
      // The two orders round the products of the base differently (~1 ulp each); the power
      // amplifies a base error n times, which matters for n ~ 10^4 only.
      if (!strict)
        for (const auto& r : raw_lobes(p, c)) tol = std::max(tol, 4 * lobe_tolerance(r, wi, wo, 0));
      ASSERT_LE(std::abs(a[c] - b[c]), tol * scale) << pair_text(wi, wo) << " channel " << c;
    }
  }
}

TEST(LafortuneEval, Reciprocity) {
  // f(wi, wo) = f(wo, wi) to 1e-12 relative, over random pairs and pairs near each lobe's
  // peak, for every parameter set (n up to 630).
  Rng rng(12);
  const int count = sanitized() ? 300 : 1500;
  for (const auto& [label, p] : parameter_sets()) {
    SCOPED_TRACE(label);
    expect_reciprocal(p, direction_pairs(rng, p, count), true);
  }
}

TEST(LafortuneEval, ReciprocityAtHighExponents) {
  // Observed up to 1.7e-11 relative for n = 7690 (1e-12 would fail): ~1 ulp of the base
  // times n. The budget is the rounding bound of lobe_tolerance, i.e. ~n * cond * eps.
  Rng rng(13);
  const int count = sanitized() ? 300 : 1500;
  for (double n : {7690.0, 10000.0}) {
    const LafortuneParams p = ngan({0.306, 0.246, 0.15}, {lobe(same(-0.577), same(0.574), n, {0.0212, 0.0122, 0.011})});
    SCOPED_TRACE("n=" + std::to_string(n));
    expect_reciprocal(p, direction_pairs(rng, p, count), false);
  }
}

TEST(LafortuneEval, NonNegativeAndFinite) {
  Rng rng(14);
  const int count = sanitized() ? 500 : 3000;
  for (const auto& [label, p] : parameter_sets()) {
    SCOPED_TRACE(label);
    const LafortuneBrdf brdf(p);
    for (int i = 0; i < count; ++i) {
      const Vec3 wi = upper_hemisphere(rng), wo = upper_hemisphere(rng);
      const Vec3 f = brdf.eval(wi, wo);
      const Vec3 l = brdf.eval_lobes(wi, wo);
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(std::isfinite(f[c]) && std::isfinite(l[c])) << pair_text(wi, wo);
        ASSERT_GE(l[c], 0.0) << pair_text(wi, wo);
        ASSERT_GE(f[c], p.rho_d[c] / kPi - 1e-15) << pair_text(wi, wo);
      }
    }
  }
}

TEST(LafortuneEval, NegativeBaseClampsToZero) {
  // Cxy > 0, Cz < 0: at wi = wo = normal the base is Cz < 0; with n = 2.5 a naive pow would
  // give NaN, with n = 2 a positive value, and with n = 0 the value 1. All must give 0.
  for (double n : {0.0, 2.0, 2.5, 7690.0}) {
    const LafortuneBrdf c(classic({0, 0, 0}, {lobe(same(1.0), same(-0.7), n)}));
    const LafortuneBrdf g(ngan({0, 0, 0}, {lobe(same(1.0), same(-0.7), n, same(0.5))}));
    for (const Vec3& w : {Vec3{0, 0, 1}, normalize(Vec3{0.1, -0.2, 1}), normalize(Vec3{0.2, 0.1, 0.9})}) {
      EXPECT_EQ(c.eval_lobes(w, w), Vec3(0, 0, 0)) << "n=" << n;
      EXPECT_EQ(g.eval_lobes(w, w), Vec3(0, 0, 0)) << "n=" << n;
    }
    // ...but on the retro side with grazing directions the base is positive again.
    const Vec3 w = normalize(Vec3{1, 0, 0.05});
    EXPECT_GT(c.eval_lobes(w, w).x, 0.0) << "n=" << n;
  }
}

TEST(LafortuneEval, HighExponentsInLogSpace) {
  Rng rng(15);
  const int count = sanitized() ? 1000 : 5000;
  for (double n : {7690.0, 10000.0}) {
    // Exactly mirror-shaped, slightly off (base < 1 even at the mirror: 0.99^n ~ 1e-34..1e-44)
    // and strongly off (0.9^n underflows a double: the value must be 0, never NaN).
    for (double cz : {0.577, 0.574, 0.5}) {
      const LafortuneParams p = ngan({0.03, 0.02, 0.01}, {lobe(same(-0.577), same(cz), n, {0.08, 0.0698, 0.0484})});
      const LafortuneBrdf brdf(p);
      const std::string label = "n=" + std::to_string(n) + " cz=" + std::to_string(cz);
      SCOPED_TRACE(label);
      // Finite everywhere, including far from the peak.
      for (int i = 0; i < count; ++i) {
        const Vec3 wi = upper_hemisphere(rng), wo = upper_hemisphere(rng);
        ASSERT_TRUE(all_finite(brdf.eval(wi, wo))) << pair_text(wi, wo);
      }
      ASSERT_TRUE(all_finite(brdf.lobe_albedo({0, 0, 1})));
      ASSERT_TRUE(all_finite(brdf.lobe_albedo(incidence(89.9))));
      // Equal to the formula where it does not underflow.
      expect_matches_formula(p, direction_pairs(rng, p, sanitized() ? 100 : 400), label);
      // At the mirror direction: rho_s (n+2)/(2 pi) base^n with base = |D|-ish, via exp/log
      // in long double.
      for (double deg : {0.0, 20.0, 45.0, 70.0, 85.0}) {
        const Vec3 wo = incidence(deg);
        const Vec3 wi{-wo.x, -wo.y, wo.z};
        const long double m = 0.577L;
        const long double base = (-0.577L * (static_cast<long double>(wi.x) * wo.x) + static_cast<long double>(cz) * wi.z * wo.z) / m;
        const Vec3 got = brdf.eval_lobes(wi, wo);
        for (int c = 0; c < 3; ++c) {
          const long double want =
              std::exp(std::log(static_cast<long double>(p.lobes[0].rho_s[c]) * (n + 2) / (2 * kPiL)) + n * std::log(base));
          ASSERT_TRUE(std::isfinite(got[c]));
          if (want > 1e-290L) {
            EXPECT_NEAR(got[c] / static_cast<double>(want), 1.0, 1e-10) << "deg=" << deg << " channel " << c;
          } else {
            EXPECT_LE(got[c], 1e-280) << "deg=" << deg;
          }
        }
      }
    }
  }
}

// ----------------------------------------------------------------------------------------
// Directional albedo.

/// Gauss-Legendre nodes and weights on [-1, 1] (Golub-Welsch would do too; Newton here).
struct GaussRule {
  std::vector<long double> x, w;
  explicit GaussRule(int n) {
    for (int i = 0; i < n; ++i) {
      long double z = std::cos(kPiL * (i + 0.75L) / (n + 0.5L)), dp = 1;
      for (int it = 0; it < 50; ++it) {
        long double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const long double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const long double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-19L) break;
      }
      x.push_back(z);
      w.push_back(2 / ((1 - z * z) * dp * dp));
    }
  }
};

/// Independent directional albedo of one raw (lobe, channel): integral of value(wi, wo) wi.z
/// over the upper hemisphere, evaluating the formula directly (not through SpecularLobe).
/// In polar coordinates (theta, phi) around the lobe axis, for each phi the part of
/// [0, pi/2] above the horizon is an exact interval (wi.z = a cos(theta) + b sin(theta)),
/// integrated by Gauss-Legendre on pieces graded geometrically from the peak at the scale of
/// the lobe width 1/sqrt(n+1); phi by the midpoint rule. Lobes pointing below the horizon,
/// whose visible part is only their tail, are handled like any other.
long double lobe_albedo_reference(const RawLobe& r, const Vec3& wo, int phi_steps) {
  static const GaussRule rule(16);
  const Vec3 d = r.axis(wo);
  if (!(length(d) > 0)) return 0;
  const Vec3 axis = normalize(d);
  const Frame frame = Frame::around(axis);
  const double half_pi = kPi / 2;
  const double width = std::min(half_pi, 1 / std::sqrt(static_cast<double>(r.n) + 1));
  std::vector<double> breaks{0};
  for (double b = width / 64; b < half_pi; b *= 2) breaks.push_back(b);
  breaks.push_back(half_pi);
  long double total = 0;
  for (int j = 0; j < phi_steps; ++j) {
    const double phi = 2 * kPi * (j + 0.5) / phi_steps;
    const double cp = std::cos(phi), sp = std::sin(phi);
    const double a = axis.z, b = cp * frame.t.z + sp * frame.b.z;
    const double theta0 = std::atan2(b, a);
    const double lo = std::max(0.0, theta0 - half_pi), hi = std::min(half_pi, theta0 + half_pi);
    for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
      const double x0 = std::max(lo, breaks[k]), x1 = std::min(hi, breaks[k + 1]);
      if (!(x1 > x0)) continue;
      double piece = 0;
      for (std::size_t q = 0; q < rule.x.size(); ++q) {
        const double theta = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * static_cast<double>(rule.x[q]);
        const double st = std::sin(theta), ct = std::cos(theta);
        const Vec3 wi = frame.to_world({st * cp, st * sp, ct});
        const double wz = a * ct + b * st;  // = wi.z, computed without the frame's rounding
        if (!(wz > 0)) continue;
        piece += static_cast<double>(rule.w[q]) * r.value_double(wi, wo) * wz * st;
      }
      total += 0.5L * (x1 - x0) * piece;
    }
  }
  return total * 2 * kPiL / phi_steps;
}

/// rho_d + the sum of lobe_albedo_reference over the lobes of each channel (channels that
/// share a lobe shape share its integral).
Vec3 independent_albedo(const LafortuneParams& p, const Vec3& wo, int phi_steps) {
  std::map<std::vector<long double>, long double> unit_integral;
  double out[3];
  for (int c = 0; c < 3; ++c) {
    long double total = p.rho_d[c];
    for (RawLobe r : raw_lobes(p, c)) {
      const long double scale = r.scale;
      r.scale = 1;
      const std::vector<long double> key{r.cxy, r.cz, r.n};
      auto it = unit_integral.find(key);
      if (it == unit_integral.end()) it = unit_integral.emplace(key, lobe_albedo_reference(r, wo, phi_steps)).first;
      total += scale * it->second;
    }
    out[c] = static_cast<double>(total);
  }
  return {out[0], out[1], out[2]};
}

struct McResult {
  double mean = 0, standard_error = 0;
};

/// Plain Monte Carlo of the lobe albedo (channel 0), wi uniform on the hemisphere.
McResult uniform_mc_albedo(const LafortuneBrdf& brdf, const Vec3& wo, int samples, std::uint64_t seed) {
  Rng rng(seed);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < samples; ++i) {
    const Vec3 wi = upper_hemisphere(rng);
    const double v = brdf.eval_lobes(wi, wo).x * wi.z * 2 * kPi;
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / samples;
  const double var = std::max(0.0, sum2 / samples - mean * mean);
  return {mean, std::sqrt(var / samples)};
}

/// Monte Carlo with wi drawn cos^n around the (single) lobe's axis.
McResult importance_mc_albedo(const LafortuneBrdf& brdf, const Vec3& wo, int samples, std::uint64_t seed) {
  const SpecularLobe& l = brdf.lobes().at(0);
  const Vec3 axis = normalize(l.axis(wo));
  Rng rng(seed);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < samples; ++i) {
    double cos_t = 0;
    const Vec3 wi = power_cosine(rng, axis, l.n, &cos_t);
    double v = 0;
    if (wi.z > 0) {
      // f / pdf with the cos^n factors divided out in log space (cos^1000 may be tiny).
      const double log_pdf = std::log((l.n + 1) / (2 * kPi)) + l.n * std::log(cos_t);
      const double f = brdf.eval_lobes(wi, wo).x;
      v = f > 0 ? std::exp(std::log(f) - log_pdf) * wi.z : 0;
    }
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / samples;
  const double var = std::max(0.0, sum2 / samples - mean * mean);
  return {mean, std::sqrt(var / samples)};
}

TEST(LafortuneAlbedo, PhongLobeAtNormalIncidenceIsRhoS) {
  // ngan form, Cxy = -1, Cz = 1, wo = normal: the lobe is rho_s (n+2)/(2 pi) cos^n(theta_i)
  // around the normal and integral (n+2)/(2 pi) cos^n cos dw = (n+2)/(2 pi) * 2 pi/(n+2) = 1,
  // so the lobe albedo is rho_s exactly.
  //
  // Observed: the 96-node radial Gauss-Legendre rule integrates s^(1/(n+1)) (s = cos^(n+1)),
  // whose derivative is singular at s = 0; the relative error peaks at ~2.5e-6 around n = 10
  // (1.1e-6 at n = 50, 1.7e-7 at n = 1, < 1e-7 for n >= 1000). 1e-6 would fail there, so the
  // bound is 5e-6 relative (still far below anything visible, and a real normalisation or
  // quadrature mistake shows up at the 1e-2 level).
  const Vec3 rho_s{0.7, 0.35, 0.05};
  for (double n : {0.0, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 630.0, 1000.0, 7690.0, 10000.0, 1e5}) {
    const LafortuneBrdf brdf(ngan({0.1, 0.2, 0.3}, {lobe(same(-1), same(1), n, rho_s)}));
    const Vec3 a = brdf.lobe_albedo({0, 0, 1});
    const Vec3 full = brdf.albedo({0, 0, 1});
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(a[c], rho_s[c], 5e-6 * rho_s[c]) << "n=" << n << " channel " << c;
      EXPECT_NEAR(full[c], a[c] + brdf.rho_d()[c], 1e-15) << "n=" << n;
    }
    // Any Cxy = -Cz (the scale cancels in the normalisation) gives the same lobe.
    const LafortuneBrdf scaled(ngan({0, 0, 0}, {lobe(same(-0.577), same(0.577), n, rho_s)}));
    EXPECT_NEAR(scaled.lobe_albedo({0, 0, 1}).x, rho_s.x, 5e-6 * rho_s.x) << "n=" << n;
  }
}

TEST(LafortuneAlbedo, PhongLobeAt45DegreesIsRhoSCosTheta) {
  // Tilted by alpha = 45 deg: integral cos^n(theta) (wi . N) over the lobe's hemisphere is
  // cos(alpha) * 2 pi/(n+2) (the tangential part averages out); the horizon removes only
  // directions with theta > 45 deg, worth < (n+2)/(n+1) cos^(n+1)(45 deg) ~ 2e-8 for n >= 50.
  const Vec3 rho_s{0.5, 0.25, 0.125};
  for (double n : {50.0, 100.0, 1000.0, 10000.0}) {
    const LafortuneBrdf brdf(ngan({0, 0, 0}, {lobe(same(-1), same(1), n, rho_s)}));
    const Vec3 a = brdf.lobe_albedo(incidence(45));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], rho_s[c] * std::sqrt(0.5), 5e-6 * rho_s[c]) << "n=" << n;
  }
}

TEST(LafortuneAlbedo, AgreesWithMonteCarlo) {
  // Within 1% or 3 standard errors, whichever is larger; the sample counts keep the standard
  // error below 1% (uniform sampling of a cos^50 lobe has a relative spread ~ sqrt(n)/2 per
  // sample, so 1e6 samples give ~0.35%).
  const int uniform_samples = sanitized() ? 600000 : 1000000;
  const int importance_samples = sanitized() ? 20000 : 100000;
  struct Case {
    double n, cxy, cz;
  };
  const Case cases[] = {{1, -1, 1}, {10, -1, 0.95}, {50, -1, 0.98}, {1000, -1, 0.9995}};
  for (const Case& k : cases) {
    for (double deg : {0.0, 45.0}) {
      const LafortuneBrdf brdf(ngan({0, 0, 0}, {lobe(same(k.cxy), same(k.cz), k.n, same(0.6))}));
      const Vec3 wo = incidence(deg);
      const double q = brdf.lobe_albedo(wo).x;
      const McResult mc = k.n <= 50 ? uniform_mc_albedo(brdf, wo, uniform_samples, 99)
                                    : importance_mc_albedo(brdf, wo, importance_samples, 98);
      EXPECT_LT(mc.standard_error, 0.01 * q) << "n=" << k.n << " deg=" << deg;
      EXPECT_NEAR(mc.mean, q, std::max(0.01 * q, 3 * mc.standard_error)) << "n=" << k.n << " deg=" << deg;
    }
  }
}

/// The whole lobe, ignoring the horizon: integral of scale max(0, wi . D)^n over the sphere
/// = scale |D|^n 2 pi / (n+1), the natural size for the quadrature error of a clipped lobe.
double unclipped_mass(const RawLobe& r, const Vec3& wo) {
  return static_cast<double>(r.scale * std::pow(static_cast<long double>(length(r.axis(wo))), r.n) * 2 * kPiL / (r.n + 1));
}

TEST(LafortuneAlbedo, LobesAboveTheHorizonMatchTheReference) {
  // One lobe at a time, axis above the horizon (Cz > 0), n from 0 to 10^4, up to 89.5 deg
  // where the horizon cuts the lobe. Observed agreement: <= 1.1e-5 relative (n = 1 at
  // 89.5 deg; ~1e-6 elsewhere); the reference itself converges to ~1e-7 at 256 phi steps.
  const int phi_steps = 256;  // fewer steps leave the reference's own error near 1e-4
  for (double n : {0.0, 1.0, 4.0, 10.0, 50.0, 300.0, 1000.0, 7690.0}) {
    for (double cz : {1.0, 0.9, 0.5}) {
      const LafortuneParams p = classic({0, 0, 0}, {lobe(same(-1), same(cz), n)});
      const LafortuneBrdf brdf(p);
      const RawLobe r = raw_lobes(p, 0).at(0);
      for (double deg : {0.0, 30.0, 60.0, 80.0, 89.5}) {
        const Vec3 wo = incidence(deg);
        const double ref = static_cast<double>(lobe_albedo_reference(r, wo, phi_steps));
        EXPECT_NEAR(brdf.lobe_albedo(wo).x, ref, 1e-4 * ref) << "n=" << n << " cz=" << cz << " deg=" << deg;
      }
    }
  }
}

TEST(LafortuneAlbedo, LobesBelowTheHorizonAccurateRelativeToTheirMass) {
  // Cz < 0 (or Cxy > 0 at normal incidence): the axis points below the horizon and only
  // the lobe's tail is integrated. The quadrature in s = cos^(n+1) has few nodes there, so
  // the *relative* error of such a tail can be large (observed: -7% for the pbrt clay G
  // lobe 1 at 60 deg, -16% for n = 50, Cz = -1; the whole tail is lost for n = 200,
  // Cz = -0.6, a value of 1e-17), but it stays tiny against the lobe's unclipped mass
  // (observed <= ~1e-6); the bound is 1e-5 of that mass.
  const int phi_steps = 256;  // an axis near the horizon needs them (kinks in phi)
  for (double n : {0.0, 2.0, 10.0, 50.0, 200.0}) {
    for (double cz : {-0.1, -0.3, -0.6, -1.0, -2.7}) {
      const LafortuneParams p = classic({0, 0, 0}, {lobe(same(-1.1), same(cz), n)});
      const LafortuneBrdf brdf(p);
      const RawLobe r = raw_lobes(p, 0).at(0);
      for (double deg : {0.0, 30.0, 60.0, 85.0}) {
        const Vec3 wo = incidence(deg);
        const double ref = static_cast<double>(lobe_albedo_reference(r, wo, phi_steps));
        const double q = brdf.lobe_albedo(wo).x;
        EXPECT_GE(q, 0.0);
        EXPECT_NEAR(q, ref, 1e-5 * unclipped_mass(r, wo) + 1e-6 * ref) << "n=" << n << " cz=" << cz << " deg=" << deg;
      }
    }
  }
}

/// Total albedo against the reference: a relative 1e-4 (quadrature, see above) plus 1e-5 of
/// each lobe's unclipped mass (tails of lobes below the horizon).
void expect_albedo_matches_reference(const LafortuneParams& p, const Vec3& wo, int phi_steps, const std::string& label) {
  const LafortuneBrdf brdf(p);
  const Vec3 q = brdf.albedo(wo);
  const Vec3 ref = independent_albedo(p, wo, phi_steps);
  for (int c = 0; c < 3; ++c) {
    double tol = 1e-4 * ref[c];
    for (const auto& r : raw_lobes(p, c)) tol += 1e-5 * unclipped_mass(r, wo);
    EXPECT_NEAR(q[c], ref[c], tol) << label << " wo=(" << wo.x << "," << wo.z << ") channel " << c;
  }
}

TEST(LafortuneAlbedo, AgreesWithIndependentIntegrationForAllParameterSets) {
  // Multi-lobe, per-channel classic and ngan BRDFs, including lobes that point below the
  // horizon and grazing incidences where the horizon cuts the lobe.
  const int phi_steps = sanitized() ? 128 : 256;
  for (const auto& [label, p] : parameter_sets())
    for (double deg : {0.0, 30.0, 60.0, 80.0, 88.0}) expect_albedo_matches_reference(p, incidence(deg), phi_steps, label);
}

TEST(LafortuneAlbedo, ZeroWhenTheLobeIsBelowTheHorizon) {
  // Cz < 0, Cxy = 0: the axis (0, 0, cz wo.z) points straight down; nothing reaches wi.z > 0.
  const LafortuneBrdf brdf(classic({0.25, 0.5, 0.75}, {lobe(same(0), same(-1), 5)}));
  for (double deg : {0.0, 45.0, 80.0}) {
    const Vec3 a = brdf.albedo(incidence(deg));
    EXPECT_NEAR(a.x, 0.25, 1e-12);
    EXPECT_NEAR(a.y, 0.5, 1e-12);
    EXPECT_NEAR(a.z, 0.75, 1e-12);
  }
}

// ----------------------------------------------------------------------------------------
// Published fits (../shared/data/brdf).

// Observed (lobe_albedo checked against the independent integration below first):
//  * Ngan 2005 MERL fits, both files: the largest albedo of any row and channel is 0.424
//    at normal incidence and 0.4535 over 0..89 deg (light-red-paint, red channel, ~75 deg;
//    it is almost all rho_d). The lobe albedo never exceeds rho_s (ratio <= 1 for the
//    Cxy = -Cz lobes, as low as 0.06 for rose-quartz whose rho_s = 3.75 sits on a lobe with
//    |D| < 1). So every row stays far below 1 at all incidences tested.
//  * pbrt-v1 three-lobe fits: below 1 up to ~70 deg (max 0.861 at 60 deg, brushedmetal B),
//    but brushedmetal exceeds 1 at grazing incidence (B: 1.26 at 75 deg, 1.55 at 80 deg,
//    1.53 at 85 deg; R and G also exceed 1 from 75 deg): its unnormalised lobes with
//    |Cxy| ~ 1.12 grow like 1.12^n toward the horizon. Those angles are not asserted <= 1.
// The tolerance 1e-3 covers the quadrature error (~1e-5 relative, see above) and nothing
// else is needed: the observed margins are >= 0.13.
constexpr double kAlbedoTolerance = 1e-3;

void expect_albedo_at_most_one(const std::vector<NamedBrdf>& fits, std::initializer_list<double> degrees) {
  for (const auto& b : fits) {
    const LafortuneBrdf brdf(b.params);
    for (double deg : degrees) {
      const Vec3 a = brdf.albedo(incidence(deg));
      for (int c = 0; c < 3; ++c) {
        EXPECT_TRUE(std::isfinite(a[c])) << b.name;
        EXPECT_GE(a[c], b.params.rho_d[c] - 1e-12) << b.name;
        EXPECT_LE(a[c], 1 + kAlbedoTolerance) << b.name << " at " << deg << " deg, channel " << c;
      }
    }
  }
}

TEST(MerlFits, NganAlbedoAtMostOne) {
  INKMAT_REQUIRE_SHARED(path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  const auto fits = load_ngan_fits(path);
  ASSERT_EQ(fits.size(), 100u);
  expect_albedo_at_most_one(fits, {0.0, 30.0, 60.0, 75.0, 85.0, 89.0});
}

TEST(MerlFits, NganClassicAlbedoAtMostOne) {
  INKMAT_REQUIRE_SHARED(path, "brdf/ngan2005_merl_lafortune_1lobe_unnormalized.csv");
  const auto fits = load_ngan_classic_fits(path);
  ASSERT_EQ(fits.size(), 100u);
  expect_albedo_at_most_one(fits, {0.0, 30.0, 60.0, 75.0, 85.0, 89.0});
}

TEST(MerlFits, PbrtThreeLobeAlbedoAtMostOneUpTo60Degrees) {
  INKMAT_REQUIRE_SHARED(path, "brdf/lafortune1997_pbrtv1_3lobe.csv");
  const auto fits = load_pbrt_3lobe_fits(path);
  ASSERT_EQ(fits.size(), 6u);
  for (const auto& b : fits) EXPECT_EQ(b.params.lobes.size(), 9u) << b.name;  // 3 lobes x 3 channels
  expect_albedo_at_most_one(fits, {0.0, 30.0, 60.0});
  // The documented exception (see above): brushedmetal reflects more than it receives at 80 deg.
  const auto it = std::find_if(fits.begin(), fits.end(), [](const NamedBrdf& b) { return b.name == "brushedmetal"; });
  ASSERT_NE(it, fits.end());
  EXPECT_GT(LafortuneBrdf(it->params).albedo(incidence(80)).z, 1.0);
}

TEST(MerlFits, AlbedoAgreesWithIndependentIntegration) {
  // Before trusting the bounds above: albedo() for the published rows against the
  // reference integration (formula evaluated directly, another quadrature).
  INKMAT_REQUIRE_SHARED(ngan_path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  INKMAT_REQUIRE_SHARED(pbrt_path, "brdf/lafortune1997_pbrtv1_3lobe.csv");
  const int phi_steps = sanitized() ? 64 : 128;
  const std::size_t stride = sanitized() ? 7 : 2;
  const auto ngan_fits = load_ngan_fits(ngan_path);
  for (std::size_t i = 0; i < ngan_fits.size(); i += stride)
    for (double deg : {0.0, 60.0, 85.0}) expect_albedo_matches_reference(ngan_fits[i].params, incidence(deg), phi_steps, ngan_fits[i].name);
  for (const auto& b : load_pbrt_3lobe_fits(pbrt_path))
    for (double deg : {0.0, 30.0, 60.0, 75.0, 85.0}) expect_albedo_matches_reference(b.params, incidence(deg), phi_steps, b.name);
}

/// Half a unit in the 6th significant digit of x (the precision of the derived classic CSV).
double half_unit_6_digits(double x) {
  if (x == 0) return 0;
  return 0.5 * std::pow(10.0, std::floor(std::log10(std::abs(x))) - 5);
}

TEST(MerlFits, ClassicAndNganFormsAgree) {
  // The unnormalised file is the Ngan file rewritten: C*_c = C* (rho_s_c (n+2)/(2 pi) / m^n)^(1/n).
  // Rounded to 6 significant digits, a coefficient C carries a relative error up to
  // q = 0.5e-5 / |C| (C ~ 1), and f ~ base^n amplifies that n times: 1e-4 relative is
  // only attainable for n < ~20 (observed: <= 3.6e-5 for n < 20, but 7% for hematite,
  // n = 16600). So the bound at each pair is 1e-4 + n * (|dCxy xy| + |dCz zz|) / base, with
  // dC half a unit in the 6th printed digit.
  INKMAT_REQUIRE_SHARED(ngan_path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  INKMAT_REQUIRE_SHARED(classic_path, "brdf/ngan2005_merl_lafortune_1lobe_unnormalized.csv");
  const auto ngan_fits = load_ngan_fits(ngan_path);
  const auto classic_fits = load_ngan_classic_fits(classic_path);
  ASSERT_EQ(ngan_fits.size(), classic_fits.size());
  const int pairs_per_channel = sanitized() ? 40 : 150;
  Rng rng(21);
  for (std::size_t i = 0; i < ngan_fits.size(); ++i) {
    const auto& a = ngan_fits[i];
    const auto& b = classic_fits[i];
    ASSERT_EQ(a.name, b.name);
    SCOPED_TRACE(a.name);
    const LafortuneBrdf fa(a.params), fb(b.params);
    const LafortuneLobeParams& lc = b.params.lobes.at(0);
    const double n = lc.n;
    ASSERT_EQ(n, a.params.lobes.at(0).n);
    EXPECT_EQ(a.params.rho_d, b.params.rho_d);
    const double m = std::max(std::abs(a.params.lobes[0].cxy.x), std::abs(a.params.lobes[0].cz.x));
    const Vec3 shape{a.params.lobes[0].cxy.x / m, a.params.lobes[0].cxy.x / m, a.params.lobes[0].cz.x / m};
    const std::vector<double> albedo_degrees{0.0, 30.0, 60.0};
    std::vector<Vec3> albedo_ngan, albedo_classic;
    for (double deg : albedo_degrees) {
      albedo_ngan.push_back(fa.lobe_albedo(incidence(deg)));
      albedo_classic.push_back(fb.lobe_albedo(incidence(deg)));
    }
    for (int c = 0; c < 3; ++c) {
      if (a.params.lobes[0].rho_s[c] == 0) {  // sugar: no lobe in either form
        EXPECT_EQ(lc.cxy[c], 0.0);
        EXPECT_EQ(albedo_ngan[0][c], 0.0);
        EXPECT_EQ(albedo_classic[0][c], 0.0);
        continue;
      }
      const double dcxy = half_unit_6_digits(lc.cxy[c]), dcz = half_unit_6_digits(lc.cz[c]);
      auto bound = [&](const Vec3& wi, const Vec3& wo) {
        const double xy = wi.x * wo.x + wi.y * wo.y, zz = wi.z * wo.z;
        const double base = lc.cxy[c] * xy + lc.cz[c] * zz;
        return 1e-4 + 1.05 * n * (dcxy * std::abs(xy) + dcz * std::abs(zz)) / base;
      };
      int checked = 0;
      for (int k = 0; k < 20 * pairs_per_channel && checked < pairs_per_channel; ++k) {
        const Vec3 wo = upper_hemisphere(rng);
        const Vec3 d{shape.x * wo.x, shape.y * wo.y, shape.z * wo.z};
        if (!(length(d) > 0)) continue;
        const Vec3 wi = power_cosine(rng, normalize(d), n);
        if (!(wi.z > 1e-6)) continue;
        const double va = fa.eval_lobes(wi, wo)[c], vb = fb.eval_lobes(wi, wo)[c];
        if (std::max(va, vb) < 1e-290) continue;
        ++checked;
        ASSERT_LE(std::abs(va - vb), bound(wi, wo) * std::max(va, vb))
            << "channel " << c << " " << pair_text(wi, wo) << " ngan " << va << " classic " << vb;
      }
      EXPECT_GE(checked, pairs_per_channel / 2) << "channel " << c;
      // The albedo is dominated by the peak, so the same bound at the mirror of each wo holds.
      for (std::size_t k = 0; k < albedo_degrees.size(); ++k) {
        const Vec3 wo = incidence(albedo_degrees[k]);
        const Vec3 wi = normalize(Vec3{shape.x * wo.x, shape.y * wo.y, shape.z * wo.z});
        const double qa = albedo_ngan[k][c], qb = albedo_classic[k][c];
        const double deg = albedo_degrees[k];
        const double tol = wi.z > 0 ? bound(wi, wo) : 1e-4;
        EXPECT_LE(std::abs(qa - qb), tol * std::max(qa, qb) + 1e-300) << "channel " << c << " " << deg << " deg";
      }
    }
  }
}

// ----------------------------------------------------------------------------------------

double exponent_after(const std::string& text, std::size_t from) {
  const std::size_t pos = text.find("n=", from);
  if (pos == std::string::npos) return std::nan("");
  return std::strtod(text.c_str() + pos + 2, nullptr);
}

TEST(LafortuneBrdfSummary, MentionsFormAndExponents) {
  const LafortuneBrdf g(ngan({0.1, 0.2, 0.3}, {lobe(same(-0.579), same(0.574), 630, same(0.3))}));
  const std::string sg = g.summary();
  EXPECT_EQ(sg.rfind("ngan", 0), 0u) << sg;
  EXPECT_NE(sg.find("1 lobe"), std::string::npos) << sg;
  EXPECT_NE(sg.find("n=630"), std::string::npos) << sg;
  EXPECT_EQ(sg.find("classic"), std::string::npos) << sg;

  const LafortuneBrdf c(classic({0.5, 0.5, 0.5}, {lobe(same(-1), same(1), 2.29), lobe(same(0.8), same(0.7), 21.8)}));
  const std::string sc = c.summary();
  EXPECT_EQ(sc.rfind("classic", 0), 0u) << sc;
  EXPECT_NE(sc.find("2 lobes"), std::string::npos) << sc;
  EXPECT_NE(sc.find("n=2.29"), std::string::npos) << sc;
  EXPECT_NEAR(exponent_after(sc, sc.find("n=2.29") + 1), 21.8, 0.05) << sc;

  // Large exponents may be printed in scientific notation; the value must still be there.
  const LafortuneBrdf h(ngan({0, 0, 0}, {lobe(same(-0.577), same(0.577), 7690, same(0.02))}));
  const std::string sh = h.summary();
  EXPECT_NEAR(exponent_after(sh, 0), 7690, 0.005 * 7690) << sh;
}

TEST(LafortuneBrdfConstruction, RejectsBadExponentsAndKeepsParams) {
  EXPECT_THROW(LafortuneBrdf(ngan({0, 0, 0}, {lobe(same(-1), same(1), -1, same(0.5))})), std::invalid_argument);
  EXPECT_THROW(LafortuneBrdf(classic({0, 0, 0}, {lobe(same(-1), same(1), std::nan(""))})), std::invalid_argument);
  EXPECT_THROW(LafortuneBrdf(classic({0, 0, 0}, {lobe(same(-1), same(1), std::numeric_limits<double>::infinity())})),
               std::invalid_argument);
  const LafortuneBrdf b(ngan({0.1, 0.2, 0.3}, {lobe(same(-1), same(1), 10, same(0.5)), lobe(same(-1), same(1), 700, same(0.1))}));
  EXPECT_EQ(b.max_exponent(), 700.0);
  EXPECT_TRUE(b.has_lobes());
  EXPECT_EQ(b.params().lobes.size(), 2u);
  // A lobe with rho_s = 0 everywhere contributes nothing.
  const LafortuneBrdf none(ngan({0.1, 0.2, 0.3}, {lobe(same(-1), same(1), 10, same(0))}));
  EXPECT_FALSE(none.has_lobes());
  EXPECT_EQ(none.eval({0, 0, 1}, {0, 0, 1}), Vec3(0.1, 0.2, 0.3) / kPi);
}

}  // namespace
}  // namespace inkmat
