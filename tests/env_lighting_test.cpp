// Environment lighting against brute-force Monte Carlo (issue: ≤ 2% relative error on the tone
// and specular maps for a diffuse, a glossy n≈50 and sharp n≈1000 and n≈6000 lobes).
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include <inkmat/core/image_io.h>
#include <inkmat/core/parallel.h>
#include <inkmat/render/env_lighting.h>

#include "test_support.h"

namespace inkmat {
namespace {

LafortuneBrdf ngan_lobe(double rho_d, double rho_s, double n) {
  LafortuneParams p;
  p.form = LafortuneForm::ngan;
  p.rho_d = {rho_d, rho_d, rho_d};
  if (rho_s > 0) {
    LafortuneLobeParams l;
    l.cxy = {-1, -1, -1};
    l.cz = {1, 1, 1};
    l.n = n;
    l.rho_s = {rho_s, rho_s, rho_s};
    p.lobes.push_back(l);
  }
  return LafortuneBrdf(p);
}

struct Errors {
  double tone = 0, specular = 0;
};

// Relative L1 error, sum |ours - reference| / sum |reference|, over visible normals of a sphere
// seen by an orthographic camera along -z (pixels on a regular grid of the disc).
Errors measure(std::shared_ptr<const EnvironmentMap> env, const LafortuneBrdf& brdf, bool orthographic_table,
               int grid, int samples) {
  const Vec3 back{0, 0, 1};
  const EnvironmentIntegrator integ(env, brdf, orthographic_table ? std::optional<Vec3>(back) : std::nullopt,
                                    Vec3{1, 0, 0}, Vec3{0, 1, 0});
  std::vector<Vec3> normals;
  for (int j = 0; j < grid; ++j)
    for (int i = 0; i < grid; ++i) {
      const double x = -1 + (i + 0.5) * 2 / grid, y = -1 + (j + 0.5) * 2 / grid;
      if (x * x + y * y < 0.995) normals.push_back({x, y, std::sqrt(1 - x * x - y * y)});
    }
  const MonteCarloReference reference(env);
  std::vector<double> tone_ref(normals.size()), tone_ours(normals.size()), spec_ref(normals.size()),
      spec_ours(normals.size());
  parallel_for(normals.size(), 4, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t k = b; k < e; ++k) {
      const Vec3& n = normals[k];
      const Vec3 e_ref = reference.irradiance(n, samples, 1000 + k);
      const Vec3 s_ref = reference.lobe_radiance(brdf, n, back, samples, 2000 + k);
      const Vec3 e_ours = integ.irradiance(n);
      const Vec3 s_ours = integ.lobe_radiance(n, back);
      tone_ref[k] = luminance(mul(brdf.rho_d(), e_ref) / kPi + s_ref);
      tone_ours[k] = luminance(mul(brdf.rho_d(), e_ours) / kPi + s_ours);
      spec_ref[k] = luminance(s_ref);
      spec_ours[k] = luminance(s_ours);
    }
  });
  Errors err;
  double tr = 0, sr = 0;
  for (std::size_t k = 0; k < normals.size(); ++k) {
    err.tone += std::abs(tone_ours[k] - tone_ref[k]);
    err.specular += std::abs(spec_ours[k] - spec_ref[k]);
    tr += std::abs(tone_ref[k]);
    sr += std::abs(spec_ref[k]);
  }
  err.tone = tr > 0 ? err.tone / tr : 0;
  err.specular = sr > 0 ? err.specular / sr : 0;
  return err;
}

struct Case {
  const char* name;
  double rho_d, rho_s, n;
};
// n = 6000: about polished metal's, a lobe of 0.7 degrees (its map is convolved separably but
// near the poles).
const Case kCases[] = {{"diffuse", 0.8, 0.0, 1},
                       {"glossy n=50", 0.3, 0.5, 50},
                       {"sharp n=1000", 0.3, 0.5, 1000},
                       {"sharp n=6000", 0.3, 0.5, 6000}};

void check_environment(const std::shared_ptr<const EnvironmentMap>& env, const char* env_name) {
  // The reference must be much better than 2% itself: a sharp lobe over small bright sources
  // (Grace's windows) needs ~50k samples per normal for that. Under the sanitizers the grid is
  // coarser, never the reference.
  const int grid = testing::sanitized() ? 6 : 14;
  for (const Case& c : kCases) {
    const int samples = c.n >= 500 ? 64000 : 16000;
    const LafortuneBrdf brdf = ngan_lobe(c.rho_d, c.rho_s, c.n);
    for (bool table : {true, false}) {
      const Errors e = measure(env, brdf, table, grid, samples);
      ::testing::Test::RecordProperty(std::string(env_name) + " " + c.name + (table ? " ortho" : " per-pixel"), std::to_string(e.tone));
      std::printf("  %-10s %-13s %-9s tone error %.4f  specular error %.4f\n", env_name, c.name,
                  table ? "table" : "per-pixel", e.tone, e.specular);
      EXPECT_LE(e.tone, 0.02) << env_name << " " << c.name;
      if (c.rho_s > 0) {
        EXPECT_LE(e.specular, 0.02) << env_name << " " << c.name;
      }
    }
  }
}

TEST(EnvLighting, MatchesMonteCarloUnderBuiltinSky) {
  auto env = std::make_shared<EnvironmentMap>(make_sky_image(), EnvMapping::latlong);
  check_environment(env, "sky");
}

// Soft boxes with hard edges, most of them above the clipping level: they are point lights
// (sharp lobes: splatted; wide lobes: merged into clusters, whose grid must be fine against the
// widest lobe's width: at 11 degrees the glossy n = 50 lobe was 2.6% off, at 5.6 degrees 1.0%).
TEST(EnvLighting, MatchesMonteCarloUnderBuiltinStudio) {
  if (testing::sanitized()) {
    GTEST_SKIP() << "slow under the sanitizers; the Release suite runs it (the sky runs there)";
  }
  auto env = std::make_shared<EnvironmentMap>(make_studio_image(), EnvMapping::latlong);
  check_environment(env, "studio");
}

TEST(EnvLighting, MatchesMonteCarloUnderRealProbe) {
  if (testing::sanitized()) {
    GTEST_SKIP() << "slow under the sanitizers; the Release suite runs it";
  }
  INKMAT_REQUIRE_SHARED(path, "envmaps/probulator_grace.hdr");
  auto env = std::make_shared<EnvironmentMap>(read_image(path), EnvMapping::latlong);
  check_environment(env, "grace");
}

TEST(EnvLighting, MatchesMonteCarloUnderHighResolutionExr) {
  if (testing::sanitized()) {
    GTEST_SKIP() << "slow under the sanitizers; the Release suite runs it";
  }
  INKMAT_REQUIRE_SHARED(path, "envmaps/openexr_KernerEnvLatLong.exr");
  auto env = std::make_shared<EnvironmentMap>(read_image(path), EnvMapping::latlong);
  check_environment(env, "kerner");
}

// A perspective camera's wide lobes (the table at the camera's axis plus each view's
// correction) against the same lobes filtered per pixel (which the test above holds within 2%
// of Monte Carlo): views up to 20 degrees off the axis (a 40-degree field of view), every
// normal that faces the view. Relative L1 error of the specular luminance over all of them
// (without the correction, the axis's table alone: 22-90%).
double perspective_error(const std::shared_ptr<const EnvironmentMap>& env, double n_exp) {
  const LafortuneBrdf brdf = ngan_lobe(0.3, 0.5, n_exp);
  const Vec3 back = normalize(Vec3{0.2, 0.3, 1});
  const Vec3 right = normalize(cross(Vec3{0, 1, 0}, back)), up = cross(back, right);
  const EnvironmentIntegrator corrected(env, brdf, std::nullopt, right, up, back);
  const EnvironmentIntegrator per_pixel(env, brdf, std::nullopt, right, up);
  const int grid = testing::sanitized() ? 5 : 9;
  double error = 0, total = 0;
  for (int vy = 0; vy < 5; ++vy)
    for (int vx = 0; vx < 5; ++vx) {
      const double ax = (vx - 2) * 0.17, ay = (vy - 2) * 0.17;  // up to 0.34 rad (20 degrees) off
      const Vec3 wo = normalize(back + right * std::tan(ax) + up * std::tan(ay));
      for (int j = 0; j < grid; ++j)
        for (int i = 0; i < grid; ++i) {
          const double x = -1 + (i + 0.5) * 2 / grid, y = -1 + (j + 0.5) * 2 / grid;
          if (x * x + y * y >= 0.995) continue;
          const Frame f = Frame::around(wo);
          const Vec3 n = f.to_world({x, y, std::sqrt(1 - x * x - y * y)});
          const double ours = luminance(corrected.lobe_radiance(n, wo)), ref = luminance(per_pixel.lobe_radiance(n, wo));
          error += std::abs(ours - ref);
          total += std::abs(ref);
        }
    }
  return total > 0 ? error / total : 0;
}

TEST(EnvLighting, PerspectiveWideLobesMatchThePerPixelFilteredOnes) {
  std::vector<std::pair<std::string, std::shared_ptr<const EnvironmentMap>>> envs = {
      {"sky", std::make_shared<EnvironmentMap>(make_sky_image(), EnvMapping::latlong)},
      {"studio", std::make_shared<EnvironmentMap>(make_studio_image(), EnvMapping::latlong)}};
  if (!testing::shared_data_dir().empty() && !testing::sanitized()) {
    const std::string grace = testing::shared_data_dir() + "/envmaps/probulator_grace.hdr";
    if (std::filesystem::exists(grace)) envs.push_back({"grace", std::make_shared<EnvironmentMap>(read_image(grace), EnvMapping::latlong)});
  }
  for (const auto& [name, env] : envs)
    for (const double n : {2.0, 10.0, 30.0, 60.0}) {
      const double e = perspective_error(env, n);
      std::printf("  %-7s n = %-4g perspective specular error %.4f\n", name.c_str(), n, e);
      EXPECT_LE(e, 0.025) << name << " n = " << n;  // measured: sky 0.5-1.2%, studio 1.6-2.0%, Grace 1.1-1.4%
    }
}

TEST(EnvLighting, ConstantEnvironmentHasClosedForms) {
  // Under a constant radiance L, irradiance is pi L for every normal, and a normalised Phong
  // lobe (ngan form, n) seen along the normal reflects rho_s L exactly.
  Image white = Image::rgb(64, 32, 1.0f);
  auto env = std::make_shared<EnvironmentMap>(white, EnvMapping::latlong);
  for (double n : {5.0, 50.0, 1000.0}) {
    const LafortuneBrdf brdf = ngan_lobe(0.5, 0.4, n);
    const EnvironmentIntegrator integ(env, brdf, std::nullopt, {1, 0, 0}, {0, 1, 0});
    const Vec3 normal{0, 0, 1};
    EXPECT_NEAR(integ.irradiance(normal).y, kPi, 0.01 * kPi);
    EXPECT_NEAR(integ.lobe_radiance(normal, normal).y, 0.4, 0.4 * 0.01) << "n=" << n;
  }
}

TEST(EnvLighting, OctahedralMappingRoundTrips) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 d = normalize(Vec3{g(rng), g(rng), g(rng)});
    double s, t;
    octahedral_coords(d, s, t);
    EXPECT_GE(s, 0);
    EXPECT_LE(s, 1);
    const Vec3 back = octahedral_direction(s, t);
    EXPECT_NEAR(dot(back, d), 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace inkmat
