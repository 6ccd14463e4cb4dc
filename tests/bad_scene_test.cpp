// Bad scenes: every one is rejected with an InputError that names the scene file, the exact
// JSON path (or line and column for malformed JSON) and what was expected (STYLE practice 5).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempDir;
using testing::write_text;

// A small valid scene; each test breaks one thing in it.
json base_scene() {
  return json::parse(R"({
    "camera": {"projection": "orthographic", "extent": 2.4, "eye": [0, 0, 5], "target": [0, 0, 0],
               "up": [0, 1, 0], "resolution": [64, 48]},
    "object": {"sphere": {"center": [0, 0, 0], "radius": 1}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.5, 0.5, 0.5],
                          "lobes": [{"cxy": -1, "cz": 1, "n": 20, "rho_s": 0.1}]}},
    "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": 1},
               {"type": "point", "position": [0, 3, 3], "intensity": 2}],
    "render": {"exposure": 1, "supersample": 1},
    "seed": 1
  })");
}

json classic_lobe() { return json::parse(R"({"cxy": [-1, -1, -1], "cz": [1, 1, 1], "n": 20})"); }

std::vector<unsigned char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const std::string& path, const std::vector<unsigned char>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

Image rgb_pattern(int w, int h) {
  Image img = Image::rgb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.set_rgb(x, y, {(x % 7) / 7.0, (y % 5) / 5.0, 0.5});
  return img;
}

class BadScene : public ::testing::Test {
 protected:
  TempDir dir;

  std::string scene_path() const { return dir.file("scene.json"); }

  // Writes `text` as the scene file and expects load_scene to reject it at `where` with a
  // message that contains every fragment.
  void expect_text_error(const std::string& text, const std::string& where, const std::vector<std::string>& fragments,
                         const std::vector<std::string>& absent = {}) {
    const std::string path = scene_path();
    write_text(path, text);
    try {
      load_scene(path);
      ADD_FAILURE() << "load_scene accepted a bad scene:\n" << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path) << e.what();
      EXPECT_EQ(e.where(), where) << e.what();
      const std::string what = e.what();
      for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
      for (const std::string& f : absent) EXPECT_EQ(what.find(f), std::string::npos) << "'" << f << "' in: " << what;
      // what() is "file: where: expected".
      EXPECT_EQ(what.rfind(path + ": " + where + ": ", 0), 0u) << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    }
  }
  void expect_error(const json& scene, const std::string& where, const std::vector<std::string>& fragments,
                    const std::vector<std::string>& absent = {}) {
    expect_text_error(scene.dump(2), where, fragments, absent);
  }
};

TEST_F(BadScene, BaseSceneIsValid) {
  write_text(scene_path(), base_scene().dump());
  EXPECT_NO_THROW(load_scene(scene_path()));
}

// ---- JSON syntax and structure --------------------------------------------------------------

TEST_F(BadScene, MalformedJson) {
  expect_text_error("{\n  \"camera\": {\n    \"eye\": [0, 0 5]\n  }\n}\n", "line 3, column 18",
               {"malformed JSON", "expected ']'"});
}

TEST_F(BadScene, TruncatedJson) {
  expect_text_error("{\n  \"camera\": {\"eye\": [0, 0, 5]", "line 2, column 30", {"malformed JSON", "unexpected end of input"});
}

TEST_F(BadScene, EmptyFile) {
  expect_text_error("", "line 1, column 1", {"malformed JSON", "unexpected end of input"});
}

TEST_F(BadScene, NumberTooLargeForADouble) {
  // JSON has no infinity; 1e999 is what a non-finite number looks like in a file.
  std::string text = base_scene().dump();
  const std::string needle = "\"extent\":2.4";
  const std::size_t at = text.find(needle);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, needle.size(), "\"extent\":1e999");
  const std::size_t column = at + std::string("\"extent\":").size() + 1;
  expect_text_error(text, "line 1, column " + std::to_string(column), {"malformed JSON", "1e999", "finite number"});
}

TEST_F(BadScene, TopLevelNotAnObject) {
  expect_text_error("[1, 2, 3]", "(top level)", {"expected an object", "an array of 3"});
}

TEST_F(BadScene, MissingCamera) {
  json s = base_scene();
  s.erase("camera");
  expect_error(s, "(top level)", {"missing required key 'camera'"});
}

TEST_F(BadScene, UnknownTopLevelKeyWithSuggestion) {
  json s = base_scene();
  s["lihgts"] = json::array();
  expect_error(s, "(top level)", {"unknown key 'lihgts'", "did you mean 'lights'?"});
}

TEST_F(BadScene, MisspeltRequiredKeyWithSuggestion) {
  json s = base_scene();
  s["lihgts"] = s["lights"];
  s.erase("lights");
  expect_error(s, "(top level)", {"missing required key 'lights'", "'lihgts'", "did you mean 'lights'?"});
}

TEST_F(BadScene, UnknownNestedKeyWithSuggestion) {
  json s = base_scene();
  s["camera"]["resolutoin"] = s["camera"]["resolution"];
  s["camera"].erase("resolution");
  expect_error(s, "camera", {"unknown key 'resolutoin'", "did you mean 'resolution'?"});
}

// ---- camera ---------------------------------------------------------------------------------

TEST_F(BadScene, CameraEyeWrongType) {
  json s = base_scene();
  s["camera"]["eye"] = "0 0 5";
  expect_error(s, "camera.eye", {"expected an array of 3 numbers", "\"0 0 5\""});
}

TEST_F(BadScene, ResolutionZero) {
  json s = base_scene();
  s["camera"]["resolution"] = {0, 48};
  expect_error(s, "camera.resolution[0]", {"expected an integer in [1, 16384]", "got 0"});
}

TEST_F(BadScene, ResolutionTooLarge) {
  json s = base_scene();
  s["camera"]["resolution"] = {64, 16385};
  expect_error(s, "camera.resolution[1]", {"expected an integer in [1, 16384]", "got 16385"});
}

TEST_F(BadScene, ResolutionNotAnInteger) {
  json s = base_scene();
  s["camera"]["resolution"] = {10.5, 48};
  expect_error(s, "camera.resolution[0]", {"integer", "got 10.5"});
}

TEST_F(BadScene, ResolutionWrongLength) {
  json s = base_scene();
  s["camera"]["resolution"] = {64};
  expect_error(s, "camera.resolution", {"expected [width, height]", "an array of 1"});
}

TEST_F(BadScene, NegativeExtent) {
  json s = base_scene();
  s["camera"]["extent"] = -2;
  expect_error(s, "camera.extent", {"expected a positive number", "got -2"});
}

TEST_F(BadScene, FieldOfViewZero) {
  json s = base_scene();
  s["camera"]["projection"] = "perspective";
  s["camera"].erase("extent");
  s["camera"]["fov_deg"] = 0;
  expect_error(s, "camera.fov_deg", {"expected a number in (0, 180)", "got 0"});
}

TEST_F(BadScene, FieldOfView180) {
  json s = base_scene();
  s["camera"]["projection"] = "perspective";
  s["camera"].erase("extent");
  s["camera"]["fov_deg"] = 180;
  expect_error(s, "camera.fov_deg", {"expected a number in (0, 180)", "got 180"});
}

TEST_F(BadScene, ExtentOnAPerspectiveCamera) {
  json s = base_scene();
  s["camera"]["projection"] = "perspective";
  expect_error(s, "camera.extent", {"applies to an orthographic camera", "use 'fov_deg'"});
}

TEST_F(BadScene, EyeEqualsTarget) {
  json s = base_scene();
  s["camera"]["eye"] = {1, 2, 3};
  s["camera"]["target"] = {1, 2, 3};
  expect_error(s, "camera.target", {"'eye' and 'target' to differ"});
}

TEST_F(BadScene, UpParallelToTheViewingDirection) {
  json s = base_scene();
  s["camera"]["up"] = {0, 0, -2};
  expect_error(s, "camera.up", {"not parallel to the viewing direction"});
}

TEST_F(BadScene, UnknownProjectionWithSuggestion) {
  json s = base_scene();
  s["camera"]["projection"] = "perspectiv";
  expect_error(s, "camera.projection",
               {"expected one of \"orthographic\", \"perspective\"", "got \"perspectiv\"", "did you mean \"perspective\"?"});
}

// ---- object ---------------------------------------------------------------------------------

TEST_F(BadScene, NegativeSphereRadius) {
  json s = base_scene();
  s["object"]["sphere"]["radius"] = -1;
  expect_error(s, "object.sphere.radius", {"expected a positive number", "got -1"});
}

TEST_F(BadScene, BothSphereAndMesh) {
  json s = base_scene();
  s["object"]["mesh"] = "bunny.obj";
  expect_error(s, "object", {"exactly one of 'sphere' or 'mesh'", "got both"});
}

TEST_F(BadScene, NeitherSphereNorMesh) {
  json s = base_scene();
  s["object"] = json::object();
  expect_error(s, "object", {"expected one of 'sphere' or 'mesh'"});
}

TEST_F(BadScene, MeshFileMissing) {
  json s = base_scene();
  s["object"] = {{"mesh", "models/missing.obj"}};
  const std::string resolved = (dir.path() / "models/missing.obj").lexically_normal().string();
  expect_error(s, "object.mesh", {"cannot load mesh '" + resolved + "'", "missing or unreadable"});
}

TEST_F(BadScene, MeshWithNoTriangles) {
  write_text(dir.file("points.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  json s = base_scene();
  s["object"] = {{"mesh", "points.obj"}};
  expect_error(s, "object.mesh", {"cannot load mesh", "points.obj", "no triangles"});
}

TEST_F(BadScene, MeshWithGarbage) {
  write_text(dir.file("garbage.obj"), "v 0 0 0\nv 1 0 0\nv zero 1 0\nf 1 2 3\n");
  json s = base_scene();
  s["object"] = {{"mesh", "garbage.obj"}};
  expect_error(s, "object.mesh", {"cannot load mesh", "garbage.obj", "line 3", "expected a number"});
}

// ---- material -------------------------------------------------------------------------------

TEST_F(BadScene, RhoDAboveOne) {
  json s = base_scene();
  s["material"]["brdf"]["rho_d"] = 1.5;
  expect_error(s, "material.brdf.rho_d", {"expected a number in [0, 1]", "got 1.5"});
}

TEST_F(BadScene, RhoDNegativeChannel) {
  json s = base_scene();
  s["material"]["brdf"]["rho_d"] = {0.5, -0.1, 0.5};
  expect_error(s, "material.brdf.rho_d[1]", {"expected a number in [0, 1]", "got -0.1"});
}

TEST_F(BadScene, NegativeExponent) {
  json s = base_scene();
  s["material"]["brdf"]["lobes"][0]["n"] = -3;
  expect_error(s, "material.brdf.lobes[0].n", {"expected a number in [0, 1e+06]", "got -3"});
}

TEST_F(BadScene, LobeMissingExponent) {
  json s = base_scene();
  s["material"]["brdf"]["lobes"].push_back(s["material"]["brdf"]["lobes"][0]);
  s["material"]["brdf"]["lobes"][1].erase("n");
  // The lobe's other keys ("cz", ...) are not read yet: none of them is a misspelt 'n'.
  expect_error(s, "material.brdf.lobes[1]", {"missing required key 'n'"}, {"did you mean"});
}

TEST_F(BadScene, NganLobeMissingRhoS) {
  json s = base_scene();
  s["material"]["brdf"]["lobes"][0].erase("rho_s");
  expect_error(s, "material.brdf.lobes[0]", {"missing required key 'rho_s'"});
}

TEST_F(BadScene, RhoSOnAClassicLobe) {
  json s = base_scene();
  s["material"]["brdf"]["form"] = "classic";
  json lobe = classic_lobe();
  lobe["rho_s"] = 0.2;
  s["material"]["brdf"]["lobes"] = {lobe};
  expect_error(s, "material.brdf.lobes[0].rho_s", {"'rho_s' belongs to the \"ngan\" form"});
}

TEST_F(BadScene, NganLobeWithoutDirection) {
  json s = base_scene();
  s["material"]["brdf"]["lobes"][0]["cxy"] = 0;
  s["material"]["brdf"]["lobes"][0]["cz"] = 0;
  expect_error(s, "material.brdf.lobes[0].cz", {"'cxy' and 'cz' not both zero"});
}

TEST_F(BadScene, UnknownBrdfForm) {
  json s = base_scene();
  s["material"]["brdf"]["form"] = "ngen";
  expect_error(s, "material.brdf.form", {"expected one of \"classic\", \"ngan\"", "did you mean \"ngan\"?"});
}

TEST_F(BadScene, UnknownPresetWithSuggestion) {
  json s = base_scene();
  s["material"] = {{"preset", "glossy-bump"}};
  expect_error(s, "material.preset", {"unknown preset \"glossy-bump\"", "did you mean \"glossy-bumps\"?"});
}

TEST_F(BadScene, BadValueOverridingAPreset) {
  json s = base_scene();
  s["material"] = {{"preset", "glossy-bumps"}, {"normal_strength", -1}};
  expect_error(s, "material.normal_strength", {"expected a number in [0, 100]", "got -1"});
}

TEST_F(BadScene, UvScaleZero) {
  json s = base_scene();
  s["material"]["uv_scale"] = {1, 0};
  expect_error(s, "material.uv_scale[1]", {"expected a positive number", "got 0"});
}

TEST_F(BadScene, UnknownProceduralKind) {
  json s = base_scene();
  s["material"]["normal_map"] = {{"procedural", "fbn"}, {"size", 16}};
  expect_error(s, "material.normal_map.procedural", {"\"fbm\", \"bumps\", \"flat\"", "did you mean \"fbm\"?"});
}

TEST_F(BadScene, NormalMapFileMissing) {
  json s = base_scene();
  s["material"]["normal_map"] = "maps/missing.png";
  const std::string resolved = (dir.path() / "maps/missing.png").lexically_normal().string();
  expect_error(s, "material.normal_map", {"cannot read image '" + resolved + "'", "does not exist"});
}

TEST_F(BadScene, NormalMapCorruptPng) {
  std::mt19937 rng(12345);
  std::vector<unsigned char> garbage(600);
  for (auto& b : garbage) b = static_cast<unsigned char>(rng() & 0xff);
  garbage[0] = 0x13;  // not the PNG signature by chance
  write_bytes(dir.file("x.png"), garbage);
  json s = base_scene();
  s["material"]["normal_map"] = "x.png";
  expect_error(s, "material.normal_map", {"cannot read image", "x.png", "no PNG signature"});
}

TEST_F(BadScene, NormalMapPngWithDamagedData) {
  write_png(rgb_pattern(16, 16), dir.file("damaged.png"));
  std::vector<unsigned char> bytes = read_bytes(dir.file("damaged.png"));
  ASSERT_GT(bytes.size(), 80u);
  bytes[bytes.size() - 20] ^= 0x5a;  // the IDAT data's zlib checksum: it no longer matches the pixels
  write_bytes(dir.file("damaged.png"), bytes);
  json s = base_scene();
  s["material"]["normal_map"] = "damaged.png";
  expect_error(s, "material.normal_map", {"cannot read image", "damaged.png", "corrupt PNG file", "compressed image data is damaged"});
}

TEST_F(BadScene, NormalMapTruncatedPng) {
  write_png(rgb_pattern(32, 32), dir.file("cut.png"));
  std::vector<unsigned char> bytes = read_bytes(dir.file("cut.png"));
  bytes.resize(bytes.size() / 2);
  write_bytes(dir.file("cut.png"), bytes);
  json s = base_scene();
  s["material"]["normal_map"] = "cut.png";
  expect_error(s, "material.normal_map", {"cannot read image", "cut.png", "truncated PNG file"});
}

TEST_F(BadScene, NormalMapGrayscalePng) {
  write_png(Image::gray(8, 8, 0.5f), dir.file("gray.png"));
  json s = base_scene();
  s["material"]["normal_map"] = "gray.png";
  expect_error(s, "material.normal_map", {"normal map needs 3 channels", "gray.png"});
}

TEST_F(BadScene, NormalMapNotAFileNameOrObject) {
  json s = base_scene();
  s["material"]["normal_map"] = 3;
  expect_error(s, "material.normal_map", {"expected a file name or a {\"procedural\": ...} object", "got 3"});
}

// ---- lights ---------------------------------------------------------------------------------

TEST_F(BadScene, EmptyLights) {
  json s = base_scene();
  s["lights"] = json::array();
  expect_error(s, "lights", {"expected at least one light"});
}

TEST_F(BadScene, UnknownLightType) {
  json s = base_scene();
  s["lights"][1]["type"] = "spot";
  expect_error(s, "lights[1].type", {"expected one of \"directional\", \"point\", \"environment\"", "got \"spot\""});
}

TEST_F(BadScene, MisspeltLightTypeWithSuggestion) {
  json s = base_scene();
  s["lights"][0]["tpye"] = s["lights"][0]["type"];
  s["lights"][0].erase("type");
  expect_error(s, "lights[0]", {"missing required key 'type'", "did you mean 'type'?"});
}

TEST_F(BadScene, ZeroLengthToLight) {
  json s = base_scene();
  s["lights"][0]["to_light"] = {0, 0, 0};
  expect_error(s, "lights[0].to_light", {"expected a direction of non-zero length"});
}

TEST_F(BadScene, NegativeIrradiance) {
  json s = base_scene();
  s["lights"][0]["irradiance"] = {1, 1, -1};
  expect_error(s, "lights[0].irradiance[2]", {"expected a non-negative number", "got -1"});
}

TEST_F(BadScene, PointLightWithoutPosition) {
  json s = base_scene();
  s["lights"][1].erase("position");
  expect_error(s, "lights[1]", {"missing required key 'position'"});
}

TEST_F(BadScene, EnvironmentFileMissing) {
  json s = base_scene();
  s["lights"][1] = {{"type", "environment"}, {"file", "env/missing.hdr"}};
  const std::string resolved = (dir.path() / "env/missing.hdr").lexically_normal().string();
  expect_error(s, "lights[1].file", {"cannot read image '" + resolved + "'", "does not exist"});
}

TEST_F(BadScene, EnvironmentLatLongWrongAspect) {
  write_png(rgb_pattern(16, 16), dir.file("square.png"));
  json s = base_scene();
  s["lights"][0] = {{"type", "environment"}, {"file", "square.png"}};
  expect_error(s, "lights[0].file", {"a lat-long map must be twice as wide as it is high", "16x16"});
}

TEST_F(BadScene, EnvironmentAngularNotSquare) {
  INKMAT_REQUIRE_SHARED(hdr, "envmaps/probulator_grace.hdr");
  json s = base_scene();
  s["lights"][0] = {{"type", "environment"}, {"file", hdr}, {"mapping", "angular"}};
  expect_error(s, "lights[0].file", {"an angular map must be square", "256x128"});
}

TEST_F(BadScene, EnvironmentBothFileAndBuiltin) {
  json s = base_scene();
  s["lights"][0] = {{"type", "environment"}, {"file", "sky.hdr"}, {"builtin", "sky"}};
  expect_error(s, "lights[0]", {"expected one of 'file' or 'builtin', got both"});
}

TEST_F(BadScene, UnknownBuiltinEnvironment) {
  json s = base_scene();
  s["lights"][0] = {{"type", "environment"}, {"builtin", "skye"}};
  expect_error(s, "lights[0].builtin", {"expected one of \"sky\"", "did you mean \"sky\"?"});
}

// ---- render, style, seed --------------------------------------------------------------------

TEST_F(BadScene, SupersampleZero) {
  json s = base_scene();
  s["render"]["supersample"] = 0;
  expect_error(s, "render.supersample", {"expected an integer in [1, 16]", "got 0"});
}

TEST_F(BadScene, ExposureNegative) {
  json s = base_scene();
  s["render"]["exposure"] = -0.5;
  expect_error(s, "render.exposure", {"expected a positive number", "got -0.5"});
}

TEST_F(BadScene, ExposureUnknownWord) {
  json s = base_scene();
  s["render"]["exposure"] = "bright";
  expect_error(s, "render.exposure", {"expected one of \"auto\"", "got \"bright\""});
}

TEST_F(BadScene, SeedNegative) {
  json s = base_scene();
  s["seed"] = -7;
  expect_error(s, "seed", {"expected a non-negative integer", "got -7"});
}

TEST_F(BadScene, SeedNotAnInteger) {
  json s = base_scene();
  s["seed"] = 1.5;
  expect_error(s, "seed", {"expected a non-negative integer", "got 1.5"});
}

TEST_F(BadScene, StyleNotAnObject) {
  json s = base_scene();
  s["style"] = "crosshatch";
  expect_error(s, "style", {"expected an object", "got \"crosshatch\""});
}

// ---- the file itself ------------------------------------------------------------------------

TEST_F(BadScene, SceneFileMissing) {
  const std::string path = dir.file("nope.json");
  try {
    load_scene(path);
    ADD_FAILURE() << "load_scene accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.where(), "");
    EXPECT_NE(std::string(e.what()).find("cannot open the file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace inkmat
