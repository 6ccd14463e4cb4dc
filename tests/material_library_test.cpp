// The built-in material library (material/presets.h): every preset loads with its maps, the
// classes of the paper's Fig. 3 are covered, woods have one dominant orientation and stones
// none, a gloss series orders by specular sharpness, and `inkmat materials` lists and shows them.
#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/image_io.h>
#include <inkmat/material/presets.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

std::string preset_scene(const std::string& name) {
  return R"({"camera": {"resolution": [48, 48]}, "object": {"sphere": {}}, "material": {"preset": ")" + name +
         R"("}, "lights": [{"type": "directional", "to_light": [0.3, 0.4, 1]}]})";
}

const Abstraction& abstraction_of(const std::string& name) {
  static std::map<std::string, Abstraction> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const Scene s = load_scene_json(preset_scene(name), name, "");
    it = cache.emplace(name, compute_abstraction(s, render_gbuffer(s))).first;
  }
  return it->second;
}

TEST(MaterialLibrary, EveryPresetLoadsWithItsMapsAndTheClassesAreCovered) {
  const std::set<std::string> classes = {"stone", "fabric", "organic", "synthetic", "metal"};
  std::set<std::string> seen;
  for (const MaterialPreset& p : material_presets()) {
    SCOPED_TRACE(p.name);
    EXPECT_TRUE(classes.count(p.material_class)) << p.material_class;
    seen.insert(p.material_class);
    EXPECT_FALSE(p.description.empty());
    const Scene s = load_scene_json(preset_scene(p.name), p.name, "");
    EXPECT_EQ(s.material.preset, p.name);
    EXPECT_EQ(s.material.normal_map.has_value(), p.material.contains("normal_map"));
    EXPECT_EQ(s.material.diffuse_map.has_value(), p.material.contains("diffuse_map"));
    // Descriptions cite the MERL fit they use, or say the values were chosen by hand.
    const bool cited = p.description.find("MERL") != std::string::npos && p.description.find("Ngan") != std::string::npos;
    const bool chosen = p.description.find("hand-chosen") != std::string::npos;
    if (p.name != "glossy-bumps" && p.name != "lambert-white") {
      EXPECT_TRUE(cited || chosen) << p.description;
    }
  }
  EXPECT_EQ(seen, classes);
  EXPECT_GE(material_presets().size(), 16u);
}

TEST(MaterialLibrary, WoodsAndBrushedMetalHaveOneDominantOrientationStonesNone) {
  for (const char* wood : {"oak", "walnut", "bark"}) {
    const Abstraction& a = abstraction_of(wood);
    ASSERT_EQ(a.orientations.dominant_orientations_rad.size(), 1u) << wood;
    EXPECT_NEAR(a.orientations.dominant_orientations_rad[0], kPi / 2, 0.05) << wood << ": fibres run along v";
  }
  for (const char* stone : {"porous-stone", "granite", "sandstone"})
    EXPECT_TRUE(abstraction_of(stone).orientations.dominant_orientations_rad.empty()) << stone;
  // Brushed metal: its scratches run along u.
  const Abstraction& brushed = abstraction_of("brushed-metal");
  ASSERT_EQ(brushed.orientations.dominant_orientations_rad.size(), 1u);
  const double d = brushed.orientations.dominant_orientations_rad[0];
  EXPECT_LT(std::min(d, kPi - d), 0.05) << d;
}

TEST(MaterialLibrary, GlossSeriesRisesInSpecularSharpness) {
  // Meant to go from dull to shiny.
  const char* series[] = {"porous-stone", "leather", "granite", "smooth-plastic", "polished-metal"};
  double previous = -1;
  for (const char* name : series) {
    const double sharpness = abstraction_of(name).sharpness.sharpness;
    EXPECT_GT(sharpness, previous) << name;
    previous = sharpness;
  }
}

TEST(MaterialLibrary, CliListsEveryMaterialNameFirstAndShowsItsMaps) {
  const auto list = testing::run_cli("materials");
  ASSERT_EQ(list.exit_code, 0) << list.output;
  std::istringstream lines(list.output);
  std::string line;
  std::getline(lines, line);  // header
  std::set<std::string> names;
  while (std::getline(lines, line))
    if (!line.empty()) names.insert(line.substr(0, line.find(' ')));
  for (const std::string& n : material_preset_names()) EXPECT_TRUE(names.count(n)) << n;

  testing::TempDir dir;
  const auto show = testing::run_cli("materials show oak --out " + dir.file("oak"));
  ASSERT_EQ(show.exit_code, 0) << show.output;
  const nlohmann::json material = nlohmann::json::parse(testing::read_text(dir.file("oak/material.json")));
  EXPECT_TRUE(material.is_object()) << material.dump();
  // The maps are one size and show the grain: not one flat value.
  const Image normal_png = read_image(dir.file("oak/normal_map.png")), normal_exr = read_image(dir.file("oak/normal_map.exr")),
              diffuse = read_image(dir.file("oak/diffuse_map.png"));
  EXPECT_EQ(normal_png.width(), normal_exr.width());
  EXPECT_EQ(normal_png.height(), normal_exr.height());
  EXPECT_GE(normal_exr.channels(), 3);
  for (const Image* map : {&normal_png, &normal_exr, &diffuse}) {
    const auto [lo, hi] = std::minmax_element(map->data().begin(), map->data().end());
    EXPECT_GT(*hi - *lo, 0.05f);
  }
  const auto bad = testing::run_cli("materials show oek --out " + dir.file("x"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("did you mean \"oak\""), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("x")));
}

}  // namespace
}  // namespace inkmat
