// The abstraction stage as a whole (abstraction.h): computed from a scene and its G-buffer,
// saved and loaded back exactly, bad saved files rejected with the file and the field, the
// scene's `analysis` overrides, the figures, and `inkmat analyze` end to end.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/reports/abstraction_figures.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

std::string scene_text(const std::string& material, const std::string& extra = "") {
  return R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [96, 80]},
             "object": {"sphere": {"radius": 1}}, "material": )" +
         material + R"(, "lights": [{"type": "environment", "builtin": "sky"}])" + extra + "}";
}

const char* const kBumpy = R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4,
    "lobes": [{"cxy": -1, "cz": 1, "n": 120, "rho_s": 0.2}]},
    "normal_map": {"procedural": "fbm", "size": 128, "frequency": 8, "amplitude": 16}})";

struct Computed {
  Scene scene;
  GBuffer gbuffer;
  Abstraction abstraction;
};
Computed compute(const std::string& text) {
  Computed c;
  c.scene = load_scene_json(text, "test.json", "");
  c.gbuffer = render_gbuffer(c.scene);
  c.abstraction = compute_abstraction(c.scene, c.gbuffer);
  return c;
}

TEST(Abstraction, CarriesTheMapsOfTheGBufferWithItsExposure) {
  const Computed c = compute(scene_text(kBumpy));
  const Abstraction& a = c.abstraction;
  EXPECT_EQ(a.tone, c.gbuffer.tone);
  EXPECT_EQ(a.specular_textured, c.gbuffer.specular_textured);
  EXPECT_EQ(a.specular_untextured, c.gbuffer.specular_untextured);
  EXPECT_EQ(a.mask, c.gbuffer.mask);
  EXPECT_EQ(a.normal, c.gbuffer.normal_geometric);
  EXPECT_EQ(a.exposure, c.gbuffer.exposure);
  EXPECT_EQ(a.inputs.view_width, 96);
  EXPECT_EQ(a.inputs.normal_map_width, 128);
  EXPECT_EQ(a.inputs.normal_map_source, "procedural:fbm");
  EXPECT_EQ(a.intensity_source, "height from normal map");
  EXPECT_EQ(a.intensity.width(), 128);
}

TEST(Abstraction, GlossParametersFollowTheMaterial) {
  const Abstraction a = compute(scene_text(kBumpy)).abstraction;
  EXPECT_NEAR(a.contrast.rho_d, 0.4, 1e-12);
  EXPECT_GT(a.contrast.rho_s, 0.1);
  EXPECT_NEAR(a.contrast.contrast, std::cbrt(a.contrast.rho_s + 0.2) - std::cbrt(0.2), 1e-12);
  // Bumps spread the highlight: below the lobe's own cutoff, above zero.
  EXPECT_GT(a.sharpness.sharpness, 0.5);
  EXPECT_LT(a.sharpness.sharpness, a.sharpness.lobe_cutoff);
  ASSERT_TRUE(a.roughness.roughness_px.has_value());
  EXPECT_GT(*a.roughness.roughness_px, 1.0);
  EXPECT_LT(*a.roughness.roughness_px, 64.0);
}

TEST(Abstraction, LambertianFlatMaterialHasNoGlossAndNoTexture) {
  const Abstraction a = compute(scene_text(R"({"preset": "lambert-white"})")).abstraction;
  EXPECT_EQ(a.contrast.contrast, 0.0);
  EXPECT_EQ(a.sharpness.sharpness, 0.0);
  EXPECT_FALSE(a.roughness.roughness_px.has_value());
  EXPECT_TRUE(a.orientations.dominant_orientations_rad.empty());
  EXPECT_TRUE(a.feature_lines.empty());
}

TEST(Abstraction, SceneAnalysisSectionOverridesTheParameters) {
  const std::string extra = R"(, "analysis": {"sharpness_energy_fraction": 0.9, "sharpness_distribution": "mirrored",
      "orientation_bins": 180, "orientation_tophat_width_deg": 30, "feature_line_smoothing_px": 4})";
  const Computed base = compute(scene_text(kBumpy));
  const Computed c = compute(scene_text(kBumpy, extra));
  const AnalysisParameters& p = c.abstraction.parameters;
  EXPECT_EQ(p.sharpness.energy_fraction, 0.9);
  EXPECT_EQ(p.sharpness.distribution, NormalDistribution::mirrored);
  EXPECT_EQ(p.orientation.bins, 180);
  EXPECT_NEAR(p.orientation.tophat_width_rad, kPi / 6, 1e-15);
  EXPECT_EQ(p.feature_lines.smoothing_px, 4.0);
  EXPECT_EQ(c.abstraction.orientations.histogram.size(), 180u);
  // A lower energy fraction and the faster-turning mirror directions both lower the cutoff.
  EXPECT_LT(c.abstraction.sharpness.sharpness, base.abstraction.sharpness.sharpness);
  // The untouched defaults are the option structs' own.
  EXPECT_EQ(base.abstraction.parameters, AnalysisParameters{});
}

TEST(Abstraction, BadAnalysisSectionNamesTheField) {
  try {
    load_scene_json(scene_text(kBumpy, R"(, "analysis": {"sharpness_distribution": "mirror"})"), "s.json", "");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "analysis.sharpness_distribution");
  }
  try {
    load_scene_json(scene_text(kBumpy, R"(, "analysis": {"orientation_binz": 100})"), "s.json", "");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("orientation_bins"), std::string::npos) << e.what();
  }
}

TEST(AbstractionIo, SaveThenLoadGivesTheSameAbstraction) {
  const Abstraction a = compute(scene_text(kBumpy)).abstraction;
  ASSERT_FALSE(a.feature_lines.empty());
  TempDir dir;
  save_abstraction(a, dir.file("abs"));
  const Abstraction b = load_abstraction(dir.file("abs"));
  EXPECT_TRUE(b == a);
  // Field by field too, so that a failure says where.
  EXPECT_EQ(b.inputs, a.inputs);
  EXPECT_EQ(b.parameters, a.parameters);
  EXPECT_EQ(b.sharpness, a.sharpness);
  EXPECT_EQ(b.roughness, a.roughness);
  EXPECT_EQ(b.orientations, a.orientations);
  EXPECT_EQ(b.feature_lines, a.feature_lines);
  EXPECT_EQ(b.tone, a.tone);
  EXPECT_EQ(b.intensity, a.intensity);
  EXPECT_EQ(b.uv, a.uv);
  // The JSON path works as well as the folder.
  EXPECT_TRUE(load_abstraction(dir.file("abs/abstraction.json")) == a);
}

TEST(AbstractionIo, JsonHasTheDocumentedKeys) {
  const Abstraction a = compute(scene_text(kBumpy)).abstraction;
  const nlohmann::json j = abstraction_to_json(a);
  for (const char* key : {"specular_contrast", "specular_sharpness", "roughness_px", "dominant_orientations_rad",
                          "gradient_orientation_peaks_rad", "feature_lines", "exposure", "inputs", "parameters"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["specular_sharpness"].get<double>(), a.sharpness.sharpness);
  EXPECT_EQ(j["inputs"]["normal_map"]["source"], "procedural:fbm");
  EXPECT_EQ(j["feature_lines"].size(), a.feature_lines.size());
}

class AbstractionIoErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    static const Abstraction a = compute(scene_text(kBumpy)).abstraction;
    save_abstraction(a, dir.file("abs"));
    json = nlohmann::json::parse(testing::read_text(dir.file("abs/abstraction.json")));
  }
  // Writes the edited JSON and expects load_abstraction to fail at `where`.
  void expect_error(const std::string& where, const std::string& message_part = "") {
    testing::write_text(dir.file("abs/abstraction.json"), json.dump());
    try {
      load_abstraction(dir.file("abs"));
      FAIL() << "expected an InputError at " << where;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), where) << e.what();
      EXPECT_NE(e.file().find("abs"), std::string::npos) << e.what();
      if (!message_part.empty()) {
        EXPECT_NE(std::string(e.what()).find(message_part), std::string::npos) << e.what();
      }
    }
  }
  TempDir dir;
  nlohmann::json json;
};

TEST_F(AbstractionIoErrors, WrongFormat) {
  json["format"] = "something-else";
  expect_error("format");
}
TEST_F(AbstractionIoErrors, MissingHeadlineKey) {
  json.erase("specular_sharpness");
  expect_error("(top level)", "missing required key 'specular_sharpness'");
}
TEST_F(AbstractionIoErrors, WrongTypeInAnArray) {
  json["dominant_orientations_rad"] = {0.5, "up"};
  expect_error("dominant_orientations_rad[1]", "number");
}
TEST_F(AbstractionIoErrors, BadFeatureLinePoint) {
  json["feature_lines"][0]["points"][2] = {1.0};
  expect_error("feature_lines[0].points[2]", "[x, y]");
}
TEST_F(AbstractionIoErrors, UnknownKey) {
  json["gloss"]["band_limits"] = 3;
  expect_error("gloss", "unknown key 'band_limits'");
}
TEST_F(AbstractionIoErrors, MissingImageFile) {
  fs::remove(dir.file("abs/tone.exr"));
  testing::write_text(dir.file("abs/abstraction.json"), json.dump());
  try {
    load_abstraction(dir.file("abs"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(e.file().find("tone.exr"), std::string::npos) << e.what();
  }
}
TEST_F(AbstractionIoErrors, ImageOfTheWrongSize) {
  write_exr(Image::gray(5, 5), dir.file("abs/tone.exr"));
  expect_error("images.tone", "96x80");
}
TEST_F(AbstractionIoErrors, ImagePathOutsideTheFolder) {
  json["images"]["tone"] = "../tone.exr";
  expect_error("images.tone", "file name");
}
TEST_F(AbstractionIoErrors, MalformedJson) {
  testing::write_text(dir.file("abs/abstraction.json"), "{\"format\": ");
  EXPECT_THROW(load_abstraction(dir.file("abs")), InputError);
}

/// A figure PNG at a readable size that is not blank: it has both ink and paper.
void expect_readable_figure(const std::string& f) {
  const Image img = read_image(f);
  EXPECT_GE(img.width(), 64) << f;
  EXPECT_GE(img.height(), 32) << f;
  float lo = 1, hi = 0;
  for (float v : img.data()) { lo = std::min(lo, v); hi = std::max(hi, v); }
  EXPECT_LT(lo, 0.2f) << f;
  EXPECT_GT(hi, 0.8f) << f;
}

TEST(AbstractionFigures, WritesEveryPictureAtAReadableSize) {
  const Abstraction a = compute(scene_text(kBumpy)).abstraction;
  TempDir dir;
  const std::vector<std::string> files = write_abstraction_figures(a, dir.file("fig"));
  ASSERT_EQ(files.size(), 8u);
  for (const std::string& f : files) expect_readable_figure(f);
  // The charts (drawn by PLplot) show their data: the blue "after convolution" / spectrum /
  // histogram curves. Fig. 6 is two 900-pixel charts side by side (margin 900 / 16 = 56).
  const auto blue_pixels = [](const Image& img) {
    int n = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        const Vec3 c = img.rgb_at(x, y);
        n += std::abs(c.x - 0.12) + std::abs(c.y - 0.35) + std::abs(c.z - 0.75) < 0.15 ? 1 : 0;
      }
    return n;
  };
  const Image fig6 = read_image(dir.file("fig/fig6_sh_band_energy.png"));
  EXPECT_EQ(fig6.width(), 2 * 900 + 3 * 56);
  EXPECT_GT(fig6.height(), 560);
  EXPECT_GT(blue_pixels(fig6), 300);
  for (const char* chart : {"fig7_orientations.png", "fig7_roughness.png"}) {
    const Image img = read_image(dir.file(std::string("fig/") + chart));
    EXPECT_GE(img.width(), 900) << chart;
    EXPECT_GT(blue_pixels(img), 300) << chart;
  }
}

TEST(AbstractionFigures, FlatLambertianMaterialStillGivesEveryPicture) {
  // No lobe: the specular maps are black everywhere; every other picture still has ink and paper.
  const Abstraction a = compute(scene_text(R"({"preset": "lambert-white"})")).abstraction;
  TempDir dir;
  const std::vector<std::string> files = write_abstraction_figures(a, dir.file("fig"));
  EXPECT_EQ(files.size(), 8u);
  int specular = 0;
  for (const std::string& f : files) {
    if (fs::path(f).filename().string().starts_with("specular_")) {
      ++specular;
      const Image img = read_image(f);
      EXPECT_LT(*std::max_element(img.data().begin(), img.data().end()), 0.02f) << f;
    } else {
      expect_readable_figure(f);
    }
  }
  EXPECT_EQ(specular, 2);  // specular_textured and specular_untextured
}

TEST(AnalyzeCli, WritesTheAbstractionAndItsFiguresAndPrintsTheParameters) {
  TempDir dir;
  testing::write_text(dir.file("scene.json"), scene_text(kBumpy));
  const auto r = testing::run_cli("analyze -q '" + dir.file("scene.json") + "' --out '" + dir.file("out") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("specular_sharpness"), std::string::npos) << r.output;
  for (const char* f : {"tone.exr", "normal.exr", "mask.exr"}) {
    const Image map = read_image(dir.file(std::string("out/") + f));  // the scene's 96 x 80 view
    EXPECT_EQ(map.width(), 96) << f;
    EXPECT_EQ(map.height(), 80) << f;
  }
  for (const char* f : {"fig4_tone_specular.png", "fig6_sh_band_energy.png", "fig7_orientations.png", "fig7_roughness.png",
                        "fig8_feature_lines.png"})
    expect_readable_figure(dir.file(std::string("out/") + f));
  const Abstraction a = load_abstraction(dir.file("out"));
  EXPECT_EQ(a.inputs.scene_file, dir.file("scene.json"));
}

TEST(AnalyzeCli, BadSceneExitsWith2AndWritesNothing) {
  TempDir dir;
  testing::write_text(dir.file("scene.json"), scene_text(kBumpy, R"(, "analysis": {"orientation_bins": 2})"));
  const auto r = testing::run_cli("analyze -q '" + dir.file("scene.json") + "' --out '" + dir.file("out") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("analysis.orientation_bins"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.file("out")));
}

TEST(AnalyzeCli, UnwritableOutputExitsWith2WithoutACrash) {
  TempDir dir;
  testing::write_text(dir.file("scene.json"), scene_text(kBumpy));
  testing::write_text(dir.file("file"), "x");
  for (const std::string& target : {std::string("/proc/inkmat-test-analysis"), dir.file("file") + "/sub"}) {
    SCOPED_TRACE(target);
    const auto r = testing::run_cli("analyze -q '" + dir.file("scene.json") + "' --out '" + target + "'");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("inkmat: error: " + target), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  }
}

TEST(AnalyzeCli, OutputIntoAFileExitsWith2) {
  TempDir dir;
  testing::write_text(dir.file("taken"), "x");
  const auto r = testing::run_cli("analyze -q --default --out '" + dir.file("taken") + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(testing::read_text(dir.file("taken")), "x");
}

}  // namespace
}  // namespace inkmat
