// The procedural "grain" height field (material/procedural.h): tileable, deterministic per
// seed, one dominant orientation at the requested angle as measured by abstraction/texture.h
// (stroke directions, counter-clockwise from image right with y up, modulo pi), long feature
// lines, and the scene reader's {"procedural": "grain"} object. Expected values come from the
// parameters (the requested angle, the map size), never from the implementation's output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image.h>
#include <inkmat/material/procedural.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

constexpr double kDeg = kPi / 180;

using testing::angle_diff_mod;

int test_size() { return testing::sanitized() ? 256 : 512; }
/// 24 ridges on 512 pixels (the scene defaults); a smaller map keeps the ridge spacing.
int test_ridges() { return 24 * test_size() / 512; }


Image grain_intensity(const Image& height) { return intensity_from_normals(normals_from_height(height, 8)); }

TEST(ProceduralGrain, HeightsSpanZeroToOne) {
  const Image h = grain_height(128, 12, 90, 0.8, 4, 1);
  ASSERT_EQ(h.width(), 128);
  ASSERT_EQ(h.height(), 128);
  ASSERT_EQ(h.channels(), 1);
  const auto [lo, hi] = std::minmax_element(h.data().begin(), h.data().end());
  EXPECT_FLOAT_EQ(*lo, 0.0f);
  EXPECT_FLOAT_EQ(*hi, 1.0f);
}

TEST(ProceduralGrain, TilesInBothDirections) {
  // Across the seam the field continues as smoothly as anywhere inside: a field that does not
  // tile jumps by about the ridge height at the seam (ridges do not line up) for most rows.
  for (const double angle : {90.0, 0.0, 30.0, 137.0}) {
    SCOPED_TRACE("angle " + std::to_string(angle));
    const Image h = grain_height(256, 20, angle, 1.0, 4, 7);
    for (const bool horizontal : {true, false}) {
      SCOPED_TRACE(horizontal ? "left/right" : "top/bottom");
      const testing::EdgeStats s = testing::neighbour_differences(h, horizontal);
      EXPECT_GT(s.interior_mean, 0.0);
      EXPECT_LT(s.wrap_mean, 1.5 * s.interior_mean) << "interior " << s.interior_mean << ", wrap " << s.wrap_mean;
      EXPECT_LE(s.wrap_max, 1.2 * s.interior_max) << "interior " << s.interior_max << ", wrap " << s.wrap_max;
    }
  }
}

TEST(ProceduralGrain, DeterministicPerSeed) {
  const Image a = grain_height(128, 16, 30, 0.8, 4, 42);
  const Image b = grain_height(128, 16, 30, 0.8, 4, 42);
  EXPECT_EQ(a.data(), b.data());
  const Image c = grain_height(128, 16, 30, 0.8, 4, 43);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    if (std::fabs(a.data()[i] - c.data()[i]) > 0.05f) ++differing;
  EXPECT_GT(differing, a.pixel_count() / 4) << "another seed should give another field";
}

TEST(ProceduralGrain, OneDominantOrientationAtTheRequestedAngle) {
  // Always the default 512² map with 24 ridges, also under the sanitizers: with 12 ridges the
  // integer wave vector that tiles can only come within about 3 degrees of 30 (33.1 measured).
  const int s = 512, ridges = 24;
  for (const double angle : {90.0, 0.0, 30.0, 150.0}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + ", seed " + std::to_string(seed));
      const Orientations o = measure_orientations(grain_intensity(grain_height(s, ridges, angle, 0.8, 3, seed)));
      ASSERT_EQ(o.dominant_orientations_rad.size(), 1u);
      EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], angle * kDeg), 3 * kDeg)
          << "got " << o.dominant_orientations_rad[0] / kDeg << " deg";
      const double peak = *std::max_element(o.tophat.begin(), o.tophat.end()) * OrientationOptions{}.bins;
      std::printf("grain %5.1f deg seed %d: dominant %6.2f deg, top-hat peak %.2f / bins\n", angle,
                  static_cast<int>(seed), o.dominant_orientations_rad[0] / kDeg, peak);
    }
  }
}

TEST(ProceduralGrain, NegativeAndLargeAnglesAreTakenModulo180) {
  const Image a = grain_height(128, 16, 30, 0.8, 4, 5);
  EXPECT_EQ(a.data(), grain_height(128, 16, 210, 0.8, 4, 5).data());
  const Orientations o = measure_orientations(grain_intensity(grain_height(256, 24, -30, 0.8, 4, 5)));
  ASSERT_EQ(o.dominant_orientations_rad.size(), 1u);
  EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], 150 * kDeg), 3 * kDeg);
}

TEST(ProceduralGrain, GivesLongFeatureLinesAlongTheRidges) {
  const int s = test_size();
  for (const double angle : {90.0, 0.0, 30.0}) {
    SCOPED_TRACE("angle " + std::to_string(angle));
    const std::vector<Polyline> lines = extract_feature_lines(grain_intensity(grain_height(s, test_ridges(), angle, 0.8, 3, 1)));
    // Each ridge has two flanks that run across the map.
    ASSERT_GE(lines.size(), static_cast<std::size_t>(test_ridges()));
    std::vector<double> lengths;
    double total = 0, along = 0;
    for (const Polyline& l : lines) {
      lengths.push_back(polyline_length(l));
      for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
        const Vec2 d = l.points[i + 1] - l.points[i];
        const double len = std::hypot(d.x, d.y);
        total += len;
        // Points are y-down texture pixels; angles are y up.
        if (angle_diff_mod(std::atan2(-d.y, d.x), angle * kDeg) < 30 * kDeg) along += len;
      }
    }
    std::sort(lengths.begin(), lengths.end());
    const double median = lengths[lengths.size() / 2];
    std::printf("grain %5.1f deg: %zu feature lines, median length %.1f px (%.3f x size), %.0f%% of length within 30 deg\n",
                angle, lines.size(), median, median / s, 100 * along / total);
    EXPECT_GT(median, 0.25 * s);
    EXPECT_GT(lengths.back(), 0.5 * s);
    EXPECT_GT(along, 0.75 * total);
  }
}

// ---- scene reader ----------------------------------------------------------------------------

std::string grain_scene(const std::string& normal_map) {
  return R"({"camera": {}, "object": {"sphere": {}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4},
                 "normal_map": )" +
         normal_map + R"(},
    "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})";
}

TEST(ProceduralGrainScene, ReaderBuildsTheNormalsOfTheGrainHeight) {
  const Scene s = load_scene_json(grain_scene(R"({"procedural": "grain", "size": 64, "ridges": 8, "angle_deg": 30,
    "waviness": 0.5, "octaves": 3, "amplitude": 4, "seed": 9})"),
                                  "grain.json", "");
  const Material& m = s.material;
  EXPECT_EQ(m.normal_map_source, "procedural:grain");
  ASSERT_TRUE(m.normal_map.has_value());
  ASSERT_EQ(m.normal_map->width(), 64);
  const Image want = normals_from_height(grain_height(64, 8, 30, 0.5, 3, 9), 4);
  double max_err = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c)
        max_err = std::max(max_err, std::fabs(static_cast<double>(m.normal_map->at(x, y, c) - want.at(x, y, c))));
  EXPECT_LT(max_err, 1e-5);
}

TEST(ProceduralGrainScene, DefaultsFitSmallMaps) {
  // The default ridge count is capped at size / 4, so a small map needs no 'ridges'.
  const Scene s = load_scene_json(grain_scene(R"({"procedural": "grain", "size": 16})"), "grain.json", "");
  ASSERT_TRUE(s.material.normal_map.has_value());
  EXPECT_EQ(s.material.normal_map->width(), 16);
  const Scene d = load_scene_json(grain_scene(R"({"procedural": "grain", "size": 64})"), "grain.json", "");
  const Image want = normals_from_height(grain_height(64, 16, 90, 0.8, 3, 1), 8);
  ASSERT_TRUE(d.material.normal_map.has_value());
  EXPECT_NEAR(d.material.normal_map->at(10, 20, 0), want.at(10, 20, 0), 1e-6);
  EXPECT_NEAR(d.material.normal_map->at(33, 5, 1), want.at(33, 5, 1), 1e-6);
}

TEST(ProceduralGrainScene, GrainDiffuseMapUsesLowAndHigh) {
  const std::string text = R"({"camera": {}, "object": {"sphere": {}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4},
                 "diffuse_map": {"procedural": "grain", "size": 32, "low": 0.2, "high": 0.6}},
    "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})";
  const Scene s = load_scene_json(text, "grain.json", "");
  ASSERT_TRUE(s.material.diffuse_map.has_value());
  const auto [lo, hi] = std::minmax_element(s.material.diffuse_map->data().begin(), s.material.diffuse_map->data().end());
  EXPECT_NEAR(*lo, 0.2f, 1e-6);
  EXPECT_NEAR(*hi, 0.6f, 1e-6);
}

void expect_scene_error(const std::string& normal_map, const std::string& where, const std::vector<std::string>& fragments) {
  testing::expect_scene_input_error(grain_scene(normal_map), "grain.json", where, fragments);
}

TEST(ProceduralGrainScene, RejectsBadKeysAtTheirPath) {
  // An unknown key is reported at the object that holds it, naming the key.
  expect_scene_error(R"({"procedural": "grain", "size": 32, "ridgez": 6})", "material.normal_map",
                     {"unknown key 'ridgez'", "did you mean 'ridges'?"});
  // A key of another kind is unknown to "grain".
  expect_scene_error(R"({"procedural": "grain", "size": 32, "frequency": 8})", "material.normal_map",
                     {"unknown key 'frequency'", "angle_deg", "waviness"});
  expect_scene_error(R"({"procedural": "grain", "size": 64, "ridges": 17})", "material.normal_map.ridges",
                     {"expected an integer in [1, 16]", "got 17"});
  expect_scene_error(R"({"procedural": "grain", "ridges": 0})", "material.normal_map.ridges", {"expected an integer in [1, 128]"});
  expect_scene_error(R"({"procedural": "grain", "waviness": -1})", "material.normal_map.waviness", {"[0, 10]", "got -1"});
  expect_scene_error(R"({"procedural": "grain", "angle_deg": "vertical"})", "material.normal_map.angle_deg",
                     {"expected a finite number", "got \"vertical\""});
  expect_scene_error(R"({"procedural": "grain", "octaves": 13})", "material.normal_map.octaves", {"expected an integer in [1, 12]"});
  expect_scene_error(R"({"procedural": "grian"})", "material.normal_map.procedural", {"\"grain\"", "did you mean \"grain\"?"});
}

}  // namespace
}  // namespace inkmat
