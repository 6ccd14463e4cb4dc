// core/settings_table.h on a small struct, and the two tables built on it: `style`
// (ink/style.cpp) and `analysis` (scene/analysis_settings.cpp), checked against docs/SCENE.md.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/settings_table.h>
#include <inkmat/core/vec.h>
#include <inkmat/ink/style.h>
#include <inkmat/scene/analysis_settings.h>

#include "test_support.h"

namespace inkmat {
namespace {

using json = nlohmann::json;

struct Inner {
  double length_mm = 2.5;
  int count = 3;
  bool operator==(const Inner&) const = default;
};
struct Toy {
  enum class Shape { round, square };
  Shape shape = Shape::round;
  double angle_rad = kPi / 4;
  double scale = 0;  // 0 = "auto"
  bool on = true;
  std::uint64_t seed = 1;
  Inner inner;
  bool operator==(const Toy&) const = default;
};

const SettingsTable<Toy>& toy_table() {
  static const SettingsTable<Toy> table = [] {
    SettingsTable<Toy> t;
    t.enumeration("shape", &Toy::shape, {{Toy::Shape::round, "round"}, {Toy::Shape::square, "square"}}, "the shape");
    t.number("angle_deg", &Toy::angle_rad, NumberRange{0, 90, false, true}, "an angle", "degrees", FieldScale{kPi, 180});
    t.number_or_word("scale", &Toy::scale, NumberRange::positive(), "auto", 0, "how big | how small");
    t.boolean("on", &Toy::on, "switch");
    t.uint64("seed", &Toy::seed, "randomness", "the caller's");
    t.number("inner.length_mm", member(&Toy::inner, &Inner::length_mm), NumberRange::closed(0, 10), "a length", "mm");
    t.integer("inner.count", member(&Toy::inner, &Inner::count), 1, 5, "how many");
    return t;
  }();
  return table;
}

// The message of the InputError reading `text` throws, or "" when it reads.
std::string read_error(const std::string& text) {
  Toy t;
  try {
    toy_table().read(json::parse(text), "toy.json", "toy", t);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "toy.json");
    return e.what();
  }
  return "";
}

TEST(SettingsTable, ReadsOnlyTheKeysGivenAndNestedObjects) {
  Toy t;
  t.seed = 42;  // a caller's default, kept unless the JSON gives one
  toy_table().read(json::parse(R"({"shape": "square", "angle_deg": 30, "scale": 2.5, "inner": {"count": 5}})"), "toy.json",
                   "toy", t);
  EXPECT_EQ(t.shape, Toy::Shape::square);
  EXPECT_EQ(t.angle_rad, 30 * kPi / 180);  // json x times / per, in that order
  EXPECT_EQ(t.scale, 2.5);
  EXPECT_EQ(t.seed, 42u);
  EXPECT_EQ(t.inner.count, 5);
  EXPECT_EQ(t.inner.length_mm, 2.5);
  toy_table().read(json::parse(R"({"scale": "auto", "on": false})"), "toy.json", "toy", t);
  EXPECT_EQ(t.scale, 0.0);
  EXPECT_FALSE(t.on);
}

TEST(SettingsTable, BadValuesNameTheJsonPathAndWhatWasExpected) {
  const std::string range = read_error(R"({"angle_deg": 90})");
  EXPECT_NE(range.find("toy.angle_deg"), std::string::npos) << range;
  EXPECT_NE(range.find("expected a number in [0, 90), got 90"), std::string::npos) << range;
  const std::string nested = read_error(R"({"inner": {"count": 6}})");
  EXPECT_NE(nested.find("toy.inner.count"), std::string::npos) << nested;
  EXPECT_NE(nested.find("expected an integer in [1, 5], got 6"), std::string::npos) << nested;
  const std::string word = read_error(R"({"scale": "big"})");
  EXPECT_NE(word.find("expected one of \"auto\", got \"big\""), std::string::npos) << word;
  const std::string choice = read_error(R"({"shape": "squar"})");
  EXPECT_NE(choice.find("expected one of \"round\", \"square\", got \"squar\" (did you mean \"square\"?)"),
            std::string::npos)
      << choice;
  EXPECT_NE(read_error(R"({"on": 1})").find("expected true or false"), std::string::npos);
  EXPECT_NE(read_error(R"({"seed": -1})").find("expected a non-negative integer"), std::string::npos);
  EXPECT_NE(read_error(R"({"inner": 3})").find("toy.inner: expected an object"), std::string::npos);
  EXPECT_NE(read_error(R"([1])").find("expected an object"), std::string::npos);
}

TEST(SettingsTable, UnknownKeysAreRejectedAtEveryLevel) {
  const std::string top = read_error(R"({"shap": "round"})");
  EXPECT_NE(top.find("unknown key 'shap' (did you mean 'shape'?)"), std::string::npos) << top;
  const std::string nested = read_error(R"({"inner": {"lenght_mm": 1}})");
  EXPECT_NE(nested.find("toy.inner"), std::string::npos) << nested;
  EXPECT_NE(nested.find("unknown key 'lenght_mm' (did you mean 'length_mm'?)"), std::string::npos) << nested;
  EXPECT_EQ(read_error(R"({"inner": {}})"), "");
}

TEST(SettingsTable, WritesEveryFieldInTheFormItReads) {
  Toy t;
  t.shape = Toy::Shape::square;
  t.angle_rad = 0.5;
  t.scale = 3;
  t.on = false;
  t.seed = 12345678901234ULL;
  t.inner = {7.25, 2};
  const json j = toy_table().write(t);
  EXPECT_EQ(j.at("shape"), "square");
  EXPECT_NEAR(j.at("angle_deg").get<double>(), 0.5 * 180 / kPi, 1e-12);
  EXPECT_EQ(j.at("inner").at("count"), 2);
  EXPECT_TRUE(j.at("inner").at("count").is_number_integer());
  EXPECT_EQ(toy_table().write(Toy{}).at("scale"), "auto");
  Toy back;
  toy_table().read(j, "toy.json", "toy", back);
  EXPECT_NEAR(back.angle_rad, t.angle_rad, 1e-15);
  back.angle_rad = t.angle_rad;  // the scale's rounding aside, every field comes back
  EXPECT_EQ(back, t);
}

TEST(SettingsTable, MarkdownTableHasARowPerFieldWithTheStructsDefaults) {
  const std::string md = toy_table().markdown_table();
  EXPECT_EQ(md.substr(0, md.find('\n')), "| key | type | default | meaning |");
  EXPECT_NE(md.find("| `shape` | `\"round\"` or `\"square\"` | `\"round\"` | the shape |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `angle_deg` | number in [0, 90) (degrees) | `45` | an angle |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `scale` | `\"auto\"` or number > 0 | `\"auto\"` | how big \\| how small |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `seed` | integer ≥ 0 | the caller's | randomness |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `inner.length_mm` | number 0..10 (mm) | `2.5` | a length |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| `inner.count` | integer 1..5 | `3` | how many |\n"), std::string::npos) << md;
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 2 + static_cast<long>(toy_table().fields().size()));
}

TEST(SettingsTable, GeneratedBlocksAreFoundAndReplaced) {
  const std::string doc = "intro\n<!-- BEGIN generated: toy -->\nold\n<!-- END generated: toy -->\noutro\n";
  EXPECT_EQ(generated_block(doc, "toy", "doc.md"), "old\n");
  EXPECT_EQ(replace_generated_block(doc, "toy", "new\n", "doc.md"),
            "intro\n<!-- BEGIN generated: toy -->\nnew\n<!-- END generated: toy -->\noutro\n");
  EXPECT_THROW(generated_block(doc, "other", "doc.md"), InputError);
  EXPECT_THROW(generated_block("<!-- BEGIN generated: toy -->\nno end\n", "toy", "doc.md"), InputError);
}

// --- the tables of the scene's sections -------------------------------------------------------

std::string scene_md() {
  const std::filesystem::path docs = std::filesystem::path(__FILE__).parent_path().parent_path() / "docs" / "SCENE.md";
  return testing::read_text(docs.string());
}

TEST(SettingsTables, DocsSceneMdShowsTheStyleAndAnalysisTables) {
  const std::string doc = scene_md();
  EXPECT_EQ(generated_block(doc, "style", "docs/SCENE.md"), style_table().markdown_table())
      << "docs/SCENE.md is out of date: run `inkmat schema --update-docs docs/SCENE.md`";
  EXPECT_EQ(generated_block(doc, "analysis", "docs/SCENE.md"), analysis_table().markdown_table())
      << "docs/SCENE.md is out of date: run `inkmat schema --update-docs docs/SCENE.md`";
}

// Every leaf of what style_to_json writes is a key of the table, once: nothing is written that
// the table does not read.
void leaf_keys(const json& j, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& item : j.items()) {
    if (item.value().is_object()) leaf_keys(item.value(), prefix + item.key() + ".", out);
    else out.push_back(prefix + item.key());
  }
}

TEST(SettingsTables, StyleJsonHasExactlyTheTablesKeys) {
  std::vector<std::string> written, listed;
  leaf_keys(style_to_json(InkStyle{}), "", written);
  for (const auto& f : style_table().fields()) listed.push_back(f.key);
  std::sort(written.begin(), written.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(written, listed);
  EXPECT_EQ(listed.size(), 70u);
}

TEST(SettingsTables, StyleEnumsSuggestTheClosestName) {
  try {
    parse_style(json::parse(R"({"hatch": {"layout": "flwo"}})"), "scene.json", "style", 1);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "style.hatch.layout");
    EXPECT_NE(std::string(e.what()).find("expected one of \"flow\", \"aligned\", got \"flwo\" (did you mean \"flow\"?)"),
              std::string::npos)
        << e.what();
  }
}

TEST(SettingsTables, AnalysisDegreesBecomeRadiansAndRoundTrip) {
  AnalysisParameters p;
  analysis_table().read(json::parse(R"({"orientation_tophat_width_deg": 30, "orientation_smoothing_deg": 0,
      "sharpness_distribution": "mirrored", "feature_line_min_length_px": 3})"),
                        "s.json", "analysis", p);
  EXPECT_EQ(p.orientation.tophat_width_rad, 30 * kPi / 180.0);
  EXPECT_EQ(p.orientation.smoothing_rad, 0.0);
  EXPECT_EQ(p.sharpness.distribution, NormalDistribution::mirrored);
  EXPECT_EQ(p.feature_lines.min_length_px, 3);
  const json j = analysis_table().write(AnalysisParameters{});
  EXPECT_NEAR(j.at("orientation_tophat_width_deg").get<double>(), 150, 1e-12);
  EXPECT_NEAR(j.at("orientation_smoothing_deg").get<double>(), 12, 1e-12);
  EXPECT_EQ(j.size(), 12u);
  AnalysisParameters back;
  back.orientation.bins = 99;
  analysis_table().read(j, "s.json", "analysis", back);
  EXPECT_EQ(back.orientation.bins, 360);
  EXPECT_NEAR(back.orientation.tophat_width_rad, 5 * kPi / 6, 1e-15);
  EXPECT_NEAR(back.orientation.smoothing_rad, kPi / 15, 1e-15);
  back.orientation.tophat_width_rad = 5 * kPi / 6;
  back.orientation.smoothing_rad = kPi / 15;
  EXPECT_EQ(back, AnalysisParameters{});
}

}  // namespace
}  // namespace inkmat
