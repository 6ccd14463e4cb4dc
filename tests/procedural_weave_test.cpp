// The procedural "weave" (plain-weave cloth, burlap) and "scratches" (brushed metal) height
// fields (material/procedural.h): heights in [0, 1], tileable, deterministic per seed, their
// dominant orientations as measured by abstraction/texture.h (stroke directions,
// counter-clockwise from image right with y up, modulo pi), and the scene reader's
// {"procedural": "weave"} and {"procedural": "scratches"} objects. Expected values come from
// the parameters (the requested angle, the thread directions), never from the output.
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


void expect_tiles(const Image& h, int period = 1, double mean_factor = 1.5) {
  for (const bool horizontal : {true, false}) {
    SCOPED_TRACE(horizontal ? "left/right" : "top/bottom");
    const testing::EdgeStats s = testing::neighbour_differences(h, horizontal, period);
    EXPECT_GT(s.interior_mean, 0.0);
    EXPECT_LT(s.wrap_mean, mean_factor * s.interior_mean) << "interior " << s.interior_mean << ", wrap " << s.wrap_mean;
    EXPECT_LE(s.wrap_max, 1.2 * s.interior_max) << "interior " << s.interior_max << ", wrap " << s.wrap_max;
  }
}

void expect_unit_range(const Image& h, int size) {
  ASSERT_EQ(h.width(), size);
  ASSERT_EQ(h.height(), size);
  ASSERT_EQ(h.channels(), 1);
  const auto [lo, hi] = std::minmax_element(h.data().begin(), h.data().end());
  EXPECT_FLOAT_EQ(*lo, 0.0f);
  EXPECT_FLOAT_EQ(*hi, 1.0f);
}

void expect_seeded(const Image& a, const Image& same_seed, const Image& other_seed) {
  EXPECT_EQ(a.data(), same_seed.data());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    if (std::fabs(a.data()[i] - other_seed.data()[i]) > 0.02f) ++differing;
  EXPECT_GT(differing, a.pixel_count() / 10) << "another seed should give another field";
}

Image intensity(const Image& height) { return intensity_from_normals(normals_from_height(height, 8)); }

double tophat_peak(const Orientations& o) {
  return *std::max_element(o.tophat.begin(), o.tophat.end()) * OrientationOptions{}.bins;
}

// ---- weave -----------------------------------------------------------------------------------

TEST(ProceduralWeave, WeaveHeightsSpanZeroToOne) { expect_unit_range(weave_height(128, 16, 0.15, 0.3, 0.15, 1), 128); }

TEST(ProceduralWeave, WeaveTilesInBothDirections) {
  // Coarse irregular (burlap) and fine regular (cloth); an odd thread count is made even.
  for (const int threads : {8, 32, 7}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const int even = threads + threads % 2;
    // Thread edges are steep (a thread dives to the gaps' height under each crossing), so the
    // mean step across a gap line depends on where the jitter put the gap: 1.53x the interior
    // mean at the seam for 8 threads, irregularity 1 (the map tiles by construction: wrapped
    // thread indices, tileable fuzz). The mean is allowed 2x; the maximum check stays 1.2x.
    expect_tiles(weave_height(256, threads, 0.2, threads == 8 ? 1.0 : 0.1, 0.3, 7), 256 / even, 2.0);
  }
}

TEST(ProceduralWeave, WeaveDeterministicPerSeed) {
  expect_seeded(weave_height(128, 16, 0.15, 0.5, 0.15, 42), weave_height(128, 16, 0.15, 0.5, 0.15, 42),
                weave_height(128, 16, 0.15, 0.5, 0.15, 43));
}

// Warp and weft: each stretch of thread over a crossing is an island at the middle height (the
// §4.3 threshold), so the intensity (the map itself, as a diffuse map gives it) has gradient
// peaks every 90 degrees and two stroke directions, 0 and 90 degrees; the feature lines outline
// the islands, about one per crossing (threads^2), their sides along the threads. Measured
// (burlap's parameters, 512 px, seeds 1..3): top-hat 1.4..1.5 / bins, 2 orientations within
// 0.2 degrees of the axes, 140..150 feature lines for 144 crossings; 8 and 16 threads alike.
TEST(ProceduralWeave, WeaveHasWarpAndWeftOrientationsAndOneOutlinePerCrossing) {
  const int s = testing::sanitized() ? 256 : 512;
  for (const int threads : {8, 12, 16}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      SCOPED_TRACE("threads " + std::to_string(threads) + ", seed " + std::to_string(seed));
      const Image h = weave_height(s, threads * s / 512, 0.4, 0.9, 0.2, seed);
      const Orientations o = measure_orientations(h);
      const std::vector<Polyline> lines = extract_feature_lines(h);
      std::printf("weave %d px, %2d threads, seed %d: top-hat peak %.2f / bins, %zu orientations, %zu lines\n", s,
                  threads * s / 512, static_cast<int>(seed), tophat_peak(o), o.dominant_orientations_rad.size(), lines.size());
      ASSERT_EQ(o.dominant_orientations_rad.size(), 2u);
      // One near 0 (which may read as just under 180 degrees), one near 90.
      const double a = o.dominant_orientations_rad[0], b = o.dominant_orientations_rad[1];
      const double to_axes = std::min(angle_diff_mod(a, 0) + angle_diff_mod(b, 90 * kDeg),
                                      angle_diff_mod(b, 0) + angle_diff_mod(a, 90 * kDeg));
      EXPECT_LT(to_axes, 3 * kDeg) << a / kDeg << ", " << b / kDeg << " deg";
      const double crossings = std::pow(threads * s / 512, 2);
      EXPECT_GT(static_cast<double>(lines.size()), 0.7 * crossings);
      EXPECT_LT(static_cast<double>(lines.size()), 1.3 * crossings);
      // Each outline spans about one thread: its bounding box is 0.4..1.2 pitch on each side.
      const double pitch = static_cast<double>(s) / (threads * s / 512);
      std::vector<double> spans;
      for (const Polyline& l : lines) {
        double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
        for (const Vec2& p : l.points) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        spans.push_back(std::max(x1 - x0, y1 - y0) / pitch);
      }
      std::sort(spans.begin(), spans.end());
      EXPECT_GT(spans[spans.size() / 2], 0.4);
      EXPECT_LT(spans[spans.size() / 2], 1.2);
    }
  }
}

// ---- scratches -------------------------------------------------------------------------------

TEST(ProceduralWeave, ScratchesHeightsSpanZeroToOne) { expect_unit_range(scratches_height(128, 100, 0, 1), 128); }

TEST(ProceduralWeave, ScratchesTileInBothDirections) {
  for (const double angle : {0.0, 90.0, 30.0, 137.0}) {
    SCOPED_TRACE("angle " + std::to_string(angle));
    expect_tiles(scratches_height(256, 300, angle, 7));
  }
}

TEST(ProceduralWeave, ScratchesDeterministicPerSeed) {
  expect_seeded(scratches_height(128, 150, 20, 42), scratches_height(128, 150, 20, 42), scratches_height(128, 150, 20, 43));
  EXPECT_EQ(scratches_height(128, 150, 20, 5).data(), scratches_height(128, 150, 200, 5).data()) << "modulo 180";
}

TEST(ProceduralWeave, ScratchesHaveOneDominantOrientationAtTheRequestedAngle) {
  const int s = testing::sanitized() ? 256 : 512;
  for (const double angle : {0.0, 90.0, 30.0}) {
    for (const std::uint64_t seed : {1u, 2u}) {
      SCOPED_TRACE("angle " + std::to_string(angle) + ", seed " + std::to_string(seed));
      const Orientations o = measure_orientations(intensity(scratches_height(s, 400 * s / 512, angle, seed)));
      ASSERT_EQ(o.dominant_orientations_rad.size(), 1u);
      EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], angle * kDeg), 3 * kDeg)
          << "got " << o.dominant_orientations_rad[0] / kDeg << " deg";
      std::printf("scratches %5.1f deg seed %d (%d px): dominant %6.2f deg, top-hat peak %.2f / bins\n", angle,
                  static_cast<int>(seed), s, o.dominant_orientations_rad[0] / kDeg, tophat_peak(o));
    }
  }
}

// ---- scene reader ----------------------------------------------------------------------------

std::string map_scene(const std::string& key, const std::string& map) {
  return R"({"camera": {}, "object": {"sphere": {}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4},
                 ")" +
         key + R"(": )" + map + R"(},
    "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})";
}

double max_difference(const Image& a, const Image& b) {
  EXPECT_EQ(a.width(), b.width());
  EXPECT_EQ(a.channels(), b.channels());
  double m = 0;
  for (std::size_t i = 0; i < a.data().size() && i < b.data().size(); ++i)
    m = std::max(m, std::fabs(static_cast<double>(a.data()[i] - b.data()[i])));
  return m;
}

TEST(ProceduralWeaveScene, ReaderBuildsWeaveAndScratchesNormals) {
  const Scene w = load_scene_json(map_scene("normal_map", R"({"procedural": "weave", "size": 64, "threads": 8, "gap": 0.3,
    "irregularity": 0.7, "fuzz": 0.2, "amplitude": 4, "seed": 9})"),
                                  "weave.json", "");
  EXPECT_EQ(w.material.normal_map_source, "procedural:weave");
  ASSERT_TRUE(w.material.normal_map.has_value());
  EXPECT_LT(max_difference(*w.material.normal_map, normals_from_height(weave_height(64, 8, 0.3, 0.7, 0.2, 9), 4)), 1e-5);

  const Scene s = load_scene_json(map_scene("normal_map", R"({"procedural": "scratches", "size": 64, "density": 50,
    "angle_deg": 90, "amplitude": 2, "seed": 4})"),
                                  "scratches.json", "");
  EXPECT_EQ(s.material.normal_map_source, "procedural:scratches");
  ASSERT_TRUE(s.material.normal_map.has_value());
  EXPECT_LT(max_difference(*s.material.normal_map, normals_from_height(scratches_height(64, 50, 90, 4), 2)), 1e-5);
}

TEST(ProceduralWeaveScene, Defaults) {
  const Scene w = load_scene_json(map_scene("normal_map", R"({"procedural": "weave", "size": 256})"), "weave.json", "");
  ASSERT_TRUE(w.material.normal_map.has_value());
  EXPECT_LT(max_difference(*w.material.normal_map, normals_from_height(weave_height(256, 32, 0.15, 0.3, 0.15, 1), 8)), 1e-6);
  // The default thread count is capped at size / 4 (and kept even).
  const Scene small = load_scene_json(map_scene("normal_map", R"({"procedural": "weave", "size": 24})"), "weave.json", "");
  ASSERT_TRUE(small.material.normal_map.has_value());
  EXPECT_LT(max_difference(*small.material.normal_map, normals_from_height(weave_height(24, 6, 0.15, 0.3, 0.15, 1), 8)), 1e-6);
  const Scene s = load_scene_json(map_scene("normal_map", R"({"procedural": "scratches", "size": 64})"), "s.json", "");
  ASSERT_TRUE(s.material.normal_map.has_value());
  EXPECT_LT(max_difference(*s.material.normal_map, normals_from_height(scratches_height(64, 400, 0, 1), 8)), 1e-6);
}

TEST(ProceduralWeaveScene, DiffuseMapsUseLowAndHigh) {
  for (const std::string kind : {"weave", "scratches"}) {
    SCOPED_TRACE(kind);
    const Scene s = load_scene_json(
        map_scene("diffuse_map", R"({"procedural": ")" + kind + R"(", "size": 32, "low": 0.2, "high": 0.6})"), "d.json", "");
    ASSERT_TRUE(s.material.diffuse_map.has_value());
    const auto [lo, hi] = std::minmax_element(s.material.diffuse_map->data().begin(), s.material.diffuse_map->data().end());
    EXPECT_NEAR(*lo, 0.2f, 1e-6);
    EXPECT_NEAR(*hi, 0.6f, 1e-6);
  }
}

void expect_scene_error(const std::string& normal_map, const std::string& where, const std::vector<std::string>& fragments) {
  testing::expect_scene_input_error(map_scene("normal_map", normal_map), "weave.json", where, fragments);
}

TEST(ProceduralWeaveScene, RejectsBadKeysAtTheirPath) {
  expect_scene_error(R"({"procedural": "weave", "size": 32, "thread": 6})", "material.normal_map",
                     {"unknown key 'thread'", "did you mean 'threads'?"});
  expect_scene_error(R"({"procedural": "weave", "size": 32, "angle_deg": 30})", "material.normal_map",
                     {"unknown key 'angle_deg'", "irregularity"});
  expect_scene_error(R"({"procedural": "weave", "size": 64, "threads": 18})", "material.normal_map.threads",
                     {"expected an integer in [2, 16]", "got 18"});
  expect_scene_error(R"({"procedural": "weave", "threads": 7})", "material.normal_map.threads", {"even", "got 7"});
  expect_scene_error(R"({"procedural": "weave", "gap": 0.95})", "material.normal_map.gap", {"[0, 0.9]"});
  expect_scene_error(R"({"procedural": "weave", "irregularity": -0.1})", "material.normal_map.irregularity", {"[0, 1]"});
  expect_scene_error(R"({"procedural": "weave", "fuzz": 2})", "material.normal_map.fuzz", {"[0, 1]", "got 2"});
  expect_scene_error(R"({"procedural": "scratches", "size": 32, "densty": 60})", "material.normal_map",
                     {"unknown key 'densty'", "did you mean 'density'?"});
  expect_scene_error(R"({"procedural": "scratches", "ridges": 6})", "material.normal_map", {"unknown key 'ridges'"});
  expect_scene_error(R"({"procedural": "scratches", "density": 0})", "material.normal_map.density",
                     {"expected an integer in [1, 1000000]"});
  expect_scene_error(R"({"procedural": "scratches", "angle_deg": "across"})", "material.normal_map.angle_deg",
                     {"expected a finite number"});
  expect_scene_error(R"({"procedural": "weeve"})", "material.normal_map.procedural",
                     {"\"fbm\", \"bumps\", \"flat\"", "\"weave\"", "\"scratches\"", "did you mean \"weave\"?"});
}

}  // namespace
}  // namespace inkmat
