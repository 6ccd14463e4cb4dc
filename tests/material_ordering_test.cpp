// Orderings the abstraction (paper §4) must respect across materials: built-in materials meant
// to go from smooth to rough order by roughness_px (§4.3), and so does one preset whose bumps
// are made larger in steps; MERL fits (Ngan et al. 2005) of rising exponent order by specular
// sharpness (§4.2); and every MERL fit that reflects specularly gets a specular contrast
// (§4.2) clearly above 0, which the normal-incidence albedo did not give most of them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/abstraction/analyze.h>
#include <inkmat/abstraction/gloss.h>
#include <inkmat/abstraction/texture.h>
#include <inkmat/material/merl_fits.h>
#include <inkmat/material/presets.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

/// A sphere under one directional light; `material` is the scene's material section.
std::string sphere_scene(const std::string& material, int resolution) {
  return R"({"camera": {"resolution": [)" + std::to_string(resolution) + ", " + std::to_string(resolution) +
         R"(]}, "object": {"sphere": {}}, "material": )" + material +
         R"(, "lights": [{"type": "directional", "to_light": [0.3, 0.4, 1]}]})";
}

Abstraction abstraction_of(const std::string& material, int resolution, const std::string& name) {
  const Scene s = load_scene_json(sphere_scene(material, resolution), name, "");
  return compute_abstraction(s, render_gbuffer(s));
}

/// roughness_px of the preset's normal map with `normal_map_patch` merged into it (a scene
/// override, SCENE.md), as the abstraction measures it (§4.3: on the flat material sample).
double roughness_with(const std::string& preset, const std::string& normal_map_patch) {
  const std::string material = R"({"preset": ")" + preset + R"(", "normal_map": )" + normal_map_patch + "}";
  const Scene s = load_scene_json(sphere_scene(material, 16), preset, "");
  EXPECT_TRUE(s.material.normal_map.has_value());
  return measure_roughness(*s.material.normal_map).roughness_px.value_or(0);
}

/// Spearman's rank correlation (average ranks for ties).
double spearman(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> idx(v.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](std::size_t i, std::size_t j) { return v[i] < v[j]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < idx.size();) {
      std::size_t j = i;
      while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[idx[k]] = 0.5 * static_cast<double>(i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double ma = std::accumulate(ra.begin(), ra.end(), 0.0) / static_cast<double>(ra.size());
  const double mb = std::accumulate(rb.begin(), rb.end(), 0.0) / static_cast<double>(rb.size());
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < ra.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// ------------------------------------------------------------------------------------------
// Roughness (§4.3): "the scale of its most distinctive features", r = S / (2 omega_max) pixels
// of the normal map. It is a size, not a height: coarser relief reads rougher.

TEST(MaterialOrdering, SmoothToRoughSeriesRisesInRoughness) {
  // Meant to go from smooth to rough, by their descriptions: flat maps (no roughness: the
  // smoothest), sandblasted metal's fine rough surface, pebbled leather, grainy sandstone,
  // knobbly porous stone, deeply furrowed bark.
  for (const char* flat : {"polished-metal", "smooth-plastic"}) {
    const Abstraction a = abstraction_of(R"({"preset": ")" + std::string(flat) + R"("})", 32, flat);
    EXPECT_FALSE(a.roughness.roughness_px.has_value()) << flat;
  }
  const char* series[] = {"sandblasted-metal", "leather", "sandstone", "porous-stone", "bark"};
  double previous = 0;
  for (const char* name : series) {
    const Abstraction a = abstraction_of(R"({"preset": ")" + std::string(name) + R"("})", 32, name);
    ASSERT_TRUE(a.roughness.roughness_px.has_value()) << name;
    const double r = *a.roughness.roughness_px;
    std::printf("[ report ] roughness series: %-18s roughness_px %.2f\n", name, r);
    // Measured 4.42 < 5.82 < 7.54 < 8.24 < 11.62: the closest pair is 9% apart.
    EXPECT_GT(r, 1.04 * previous) << name;
    previous = r;
  }
}

TEST(MaterialOrdering, RoughnessRisesWithTheBumpSizeNotItsHeight) {
  // Porous stone's dome bumps, radius doubled in steps and the count divided by 4 (the same
  // coverage; with the count kept, large domes merge and their spacing sets the scale): r
  // follows the radius, each step close to doubling it (the spectrum's peak is picked among
  // humps, so a step may fall short of 2).
  double previous = 0;
  for (const auto& [radius, count] : {std::pair{3.5, 3600}, {7.0, 900}, {14.0, 225}, {28.0, 56}}) {
    const double r = roughness_with("porous-stone", R"({"radius_px": )" + std::to_string(radius) +
                                                        R"(, "count": )" + std::to_string(count) + "}");
    std::printf("[ report ] porous-stone, bump radius %5.1f px: roughness_px %.2f\n", radius, r);
    if (previous > 0) {
      EXPECT_GT(r, 1.3 * previous) << radius;  // measured x2.03, x1.48, x1.90
      EXPECT_LT(r, 2.6 * previous) << radius;
    }
    previous = r;
  }
  // Sandstone's fBm, one octave (at gain 0.5 every octave has the same gradient energy, so
  // the peak may fall on any), frequency halved in steps: features twice as large each time.
  previous = 0;
  for (int frequency : {96, 48, 24, 12}) {
    const double r = roughness_with("sandstone", R"({"octaves": 1, "frequency": )" + std::to_string(frequency) + "}");
    std::printf("[ report ] sandstone, fBm frequency %3d: roughness_px %.2f\n", frequency, r);
    if (previous > 0) {
      EXPECT_GT(r, 1.3 * previous) << frequency;  // measured x2.00, x2.01, x1.64
      EXPECT_LT(r, 2.6 * previous) << frequency;
    }
    previous = r;
  }
  // Raising the height alone keeps the scale: sandstone's amplitude from 2.5 to 40.
  const double base = roughness_with("sandstone", R"({"amplitude": 10})");
  for (double amplitude : {2.5, 5.0, 20.0, 40.0}) {
    const double r = roughness_with("sandstone", R"({"amplitude": )" + std::to_string(amplitude) + "}");
    std::printf("[ report ] sandstone, amplitude %4.1f: roughness_px %.2f\n", amplitude, r);
    EXPECT_NEAR(r, base, 0.15 * base) << amplitude;  // measured within 3%
  }
}

// ------------------------------------------------------------------------------------------
// Sharpness (§4.2) against the MERL fits' exponent.

TEST(MaterialOrdering, MerlPlasticsRiseInSharpnessWithTheExponent) {
  INKMAT_REQUIRE_SHARED(path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  std::map<std::string, LafortuneParams> fits;
  for (const NamedBrdf& b : load_ngan_fits(path)) fits[b.name] = b.params;
  // The plastics of the table, n from 14 to 7210 (C_z / |C_xy| from 0.68 to 1.0).
  const char* plastics[] = {"black-soft-plastic", "red-plastic", "delrin",      "nylon",
                            "gray-plastic",       "polypropylene", "green-plastic", "maroon-plastic"};
  std::vector<double> exponents, sharpness;
  for (const char* name : plastics) {
    ASSERT_TRUE(fits.count(name)) << name;
    const LafortuneParams& p = fits.at(name);
    ASSERT_EQ(p.lobes.size(), 1u);
    const LafortuneLobeParams& l = p.lobes[0];
    // Each rendered as a sphere, same light, flat normal map: only the lobe differs.
    const std::string material =
        R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": [)" + std::to_string(p.rho_d.x) + "," +
        std::to_string(p.rho_d.y) + "," + std::to_string(p.rho_d.z) + R"(], "lobes": [{"cxy": )" +
        std::to_string(l.cxy.x) + R"(, "cz": )" + std::to_string(l.cz.x) + R"(, "n": )" + std::to_string(l.n) +
        R"(, "rho_s": [)" + std::to_string(l.rho_s.x) + "," + std::to_string(l.rho_s.y) + "," +
        std::to_string(l.rho_s.z) + R"(]}]}, "normal_map": {"procedural": "flat", "size": 64}})";
    const Abstraction a = abstraction_of(material, 128, name);
    EXPECT_FALSE(a.sharpness.band_capped) << name;
    std::printf("[ report ] MERL %-20s n %7.1f  sharpness %7.2f  contrast %.4f\n", name, l.n, a.sharpness.sharpness,
                a.contrast.contrast);
    if (!sharpness.empty()) {
      EXPECT_GT(l.n, exponents.back()) << "the series is meant in rising n";
      EXPECT_GT(a.sharpness.sharpness, 1.1 * sharpness.back()) << name;  // steps of >= 1.2 measured
    }
    exponents.push_back(l.n);
    sharpness.push_back(a.sharpness.sharpness);
  }
  EXPECT_DOUBLE_EQ(spearman(exponents, sharpness), 1.0);
}

TEST(MaterialOrdering, EveryMerlFitRanksInSharpnessAsInExponent) {
  INKMAT_REQUIRE_SHARED(path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  // All rows on a flat map (no render: the sharpness depends on the BRDF and the map only),
  // whatever their lobe's shape; the one without a lobe (sugar, rho_s = 0) is left out.
  std::vector<double> exponents, sharpness;
  for (const NamedBrdf& b : load_ngan_fits(path)) {
    const LafortuneBrdf brdf(b.params);
    if (!brdf.has_lobes()) continue;
    const SpecularSharpness s = specular_sharpness(brdf, nullptr);
    if (s.band_capped) continue;  // above n ~ 15874 (hematite) the cap, not the lobe, decides
    EXPECT_GT(s.sharpness, 0) << b.name;
    exponents.push_back(b.params.lobes[0].n);
    sharpness.push_back(s.sharpness);
  }
  ASSERT_GT(exponents.size(), 90u);
  // Rank order: strictly rising between distinct exponents, equal (to rounding) for equal ones
  // (13.7 and 27.4 occur twice).
  std::vector<std::size_t> order(exponents.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return exponents[i] < exponents[j]; });
  for (std::size_t k = 1; k < order.size(); ++k) {
    const std::size_t i = order[k - 1], j = order[k];
    if (exponents[j] > exponents[i])
      EXPECT_GT(sharpness[j], sharpness[i]) << "n " << exponents[i] << " -> " << exponents[j];
    else
      EXPECT_NEAR(sharpness[j], sharpness[i], 1e-9 * sharpness[i]) << "n " << exponents[i];
  }
  EXPECT_GT(spearman(exponents, sharpness), 0.9999);
}

// ------------------------------------------------------------------------------------------
// Contrast (§4.2) of the MERL fits.

TEST(MaterialOrdering, EveryMerlFitWithALobeHasAClearSpecularContrast) {
  INKMAT_REQUIRE_SHARED(path, "brdf/ngan2005_merl_lafortune_1lobe.csv");
  // Before the peak albedo, gray-plastic, pure-rubber and special-walnut-224 read 0.0000,
  // 0.0000 and 0.0002 (their albedo at normal incidence is rho_s (C_z/|C_xy|)^n).
  const std::map<std::string, double> named = {{"gray-plastic", 0.05}, {"pure-rubber", 0.015}, {"special-walnut-224", 0.08}};
  int checked = 0, row = 0;
  for (const NamedBrdf& b : load_ngan_fits(path)) {
    const LafortuneBrdf brdf(b.params);
    if (!brdf.has_lobes()) continue;
    // ~20 ms a row (the peak search); under the sanitizers every 5th row and the named ones.
    if (testing::sanitized() && row++ % 5 != 0 && !named.count(b.name)) continue;
    const SpecularContrast c = specular_contrast(brdf);
    const double at_normal = luminance(brdf.lobe_albedo({0, 0, 1}));
    EXPECT_GE(c.rho_s, at_normal) << b.name;
    // The weakest measured: white-acrylic 0.0090 (a weak lobe, luminance rho_s 0.044).
    EXPECT_GT(c.contrast, 0.005) << b.name;
    if (const auto it = named.find(b.name); it != named.end()) {
      std::printf("[ report ] MERL %-20s rho_s at normal incidence %.2e -> peak %.4f; contrast %.4f -> %.4f\n",
                  b.name.c_str(), at_normal, c.rho_s, pellacini_contrast(at_normal, c.rho_d), c.contrast);
      EXPECT_GT(c.contrast, it->second) << b.name;  // measured 0.083, 0.024, 0.134
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace inkmat
