// Bad scenes: every one is rejected with an InputError that names the scene file, the exact
// JSON path (or line and column for malformed JSON) and what was expected (STYLE practice 5),
// by the reader and by `inkmat render` (exit 2, the same message, nothing written).
//
// One table, one entry per case (kCases below). A case is a small valid scene (base_scene) with
// one thing broken by `edit`, or a whole file `text`:
//   edit  a JSON object is a merge patch (RFC 7386: objects merge, null removes a key, arrays are
//         replaced whole); a JSON array is a JSON Patch (RFC 6902: "replace", "remove", "move",
//         "copy" at a JSON pointer such as /lights/1/type) for the elements of arrays;
//   text  the scene file's bytes as they are (malformed JSON), instead of an edit;
//   file  a file the scene names, written beside it first (see write_fixture), or
//         "shared:PATH" for one under ../shared/data (the case is skipped without it);
//   where the error's JSON path; fragments must all be in the message, absent none of them.
// In edit, text and fragments "{dir}" is the scene's folder and "{shared}" ../shared/data.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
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

// A small valid scene; each case breaks one thing in it.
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

struct BadSceneCase {
  const char* name;
  const char* edit = nullptr;
  const char* text = nullptr;
  const char* file = nullptr;
  std::string where;
  std::vector<std::string> fragments;
  std::vector<std::string> absent = {};
};

// clang-format off
const BadSceneCase kCases[] = {
  // ---- JSON syntax and structure
  {.name = "MalformedJson", .text = "{\n  \"camera\": {\n    \"eye\": [0, 0 5]\n  }\n}\n", .where = "line 3, column 18", .fragments = {"malformed JSON", "expected ']'"}},
  {.name = "TruncatedJson", .text = "{\n  \"camera\": {\"eye\": [0, 0, 5]", .where = "line 2, column 30", .fragments = {"malformed JSON", "unexpected end of input"}},
  {.name = "EmptyFile", .text = "", .where = "line 1, column 1", .fragments = {"malformed JSON", "unexpected end of input"}},
  // JSON has no infinity; 1e999 is what a non-finite number looks like in a file.
  {.name = "NumberTooLargeForADouble", .text = R"({"camera": {"extent": 1e999}})", .where = "line 1, column 23", .fragments = {"malformed JSON", "1e999", "finite number"}},
  {.name = "TopLevelNotAnObject", .text = "[1, 2, 3]", .where = "(top level)", .fragments = {"expected an object", "an array of 3"}},
  {.name = "MissingCamera", .edit = R"({"camera": null})", .where = "(top level)", .fragments = {"missing required key 'camera'"}},
  {.name = "UnknownTopLevelKeyWithSuggestion", .edit = R"({"lihgts": []})", .where = "(top level)", .fragments = {"unknown key 'lihgts'", "did you mean 'lights'?"}},
  {.name = "MisspeltRequiredKeyWithSuggestion", .edit = R"([{"op": "move", "from": "/lights", "path": "/lihgts"}])", .where = "(top level)", .fragments = {"missing required key 'lights'", "'lihgts'", "did you mean 'lights'?"}},
  {.name = "UnknownNestedKeyWithSuggestion", .edit = R"([{"op": "move", "from": "/camera/resolution", "path": "/camera/resolutoin"}])", .where = "camera", .fragments = {"unknown key 'resolutoin'", "did you mean 'resolution'?"}},
  // ---- camera
  {.name = "CameraEyeWrongType", .edit = R"({"camera": {"eye": "0 0 5"}})", .where = "camera.eye", .fragments = {"expected an array of 3 numbers", "\"0 0 5\""}},
  {.name = "ResolutionZero", .edit = R"({"camera": {"resolution": [0, 48]}})", .where = "camera.resolution[0]", .fragments = {"expected an integer in [1, 8192]", "got 0"}},
  {.name = "ResolutionTooLarge", .edit = R"({"camera": {"resolution": [64, 8193]}})", .where = "camera.resolution[1]", .fragments = {"expected an integer in [1, 8192]", "got 8193"}},
  {.name = "ResolutionNotAnInteger", .edit = R"({"camera": {"resolution": [10.5, 48]}})", .where = "camera.resolution[0]", .fragments = {"integer", "got 10.5"}},
  {.name = "ResolutionWrongLength", .edit = R"({"camera": {"resolution": [64]}})", .where = "camera.resolution", .fragments = {"expected [width, height]", "an array of 1"}},
  {.name = "NegativeExtent", .edit = R"({"camera": {"extent": -2}})", .where = "camera.extent", .fragments = {"expected a positive number", "got -2"}},
  {.name = "FieldOfViewZero", .edit = R"({"camera": {"projection": "perspective", "extent": null, "fov_deg": 0}})", .where = "camera.fov_deg", .fragments = {"expected a number in (0, 180)", "got 0"}},
  {.name = "FieldOfView180", .edit = R"({"camera": {"projection": "perspective", "extent": null, "fov_deg": 180}})", .where = "camera.fov_deg", .fragments = {"expected a number in (0, 180)", "got 180"}},
  {.name = "ExtentOnAPerspectiveCamera", .edit = R"({"camera": {"projection": "perspective"}})", .where = "camera.extent", .fragments = {"applies to an orthographic camera", "use 'fov_deg'"}},
  {.name = "EyeEqualsTarget", .edit = R"({"camera": {"eye": [1, 2, 3], "target": [1, 2, 3]}})", .where = "camera.target", .fragments = {"'eye' and 'target' to differ"}},
  {.name = "UpParallelToTheViewingDirection", .edit = R"({"camera": {"up": [0, 0, -2]}})", .where = "camera.up", .fragments = {"not parallel to the viewing direction"}},
  {.name = "UnknownProjectionWithSuggestion", .edit = R"({"camera": {"projection": "perspectiv"}})", .where = "camera.projection", .fragments = {"expected one of \"orthographic\", \"perspective\"", "got \"perspectiv\"", "did you mean \"perspective\"?"}},
  // ---- object
  {.name = "NegativeSphereRadius", .edit = R"({"object": {"sphere": {"radius": -1}}})", .where = "object.sphere.radius", .fragments = {"expected a positive number", "got -1"}},
  {.name = "BothSphereAndMesh", .edit = R"({"object": {"mesh": "bunny.obj"}})", .where = "object", .fragments = {"exactly one of 'sphere' or 'mesh'", "got both"}},
  {.name = "NeitherSphereNorMesh", .edit = R"({"object": {"sphere": null}})", .where = "object", .fragments = {"expected one of 'sphere' or 'mesh'"}},
  {.name = "MeshFileMissing", .edit = R"({"object": {"sphere": null, "mesh": "models/missing.obj"}})", .where = "object.mesh", .fragments = {"cannot load mesh '{dir}/models/missing.obj'", "does not exist"}},
  {.name = "MeshWithNoTriangles", .edit = R"({"object": {"sphere": null, "mesh": "points.obj"}})", .file = "points.obj", .where = "object.mesh", .fragments = {"cannot load mesh", "points.obj", "no triangles"}},
  {.name = "MeshWithGarbage", .edit = R"({"object": {"sphere": null, "mesh": "garbage.obj"}})", .file = "garbage.obj", .where = "object.mesh", .fragments = {"cannot load mesh", "garbage.obj", "line 3", "expected a number"}},
  // ---- material
  {.name = "RhoDAboveOne", .edit = R"({"material": {"brdf": {"rho_d": 1.5}}})", .where = "material.brdf.rho_d", .fragments = {"expected a number in [0, 1]", "got 1.5"}},
  {.name = "RhoDNegativeChannel", .edit = R"({"material": {"brdf": {"rho_d": [0.5, -0.1, 0.5]}}})", .where = "material.brdf.rho_d[1]", .fragments = {"expected a number in [0, 1]", "got -0.1"}},
  {.name = "NegativeExponent", .edit = R"([{"op": "replace", "path": "/material/brdf/lobes/0/n", "value": -3}])", .where = "material.brdf.lobes[0].n", .fragments = {"expected a number in [0, 1e+06]", "got -3"}},
  // The second lobe's other keys ("cz", ...) are not read yet: none of them is a misspelt 'n'.
  {.name = "LobeMissingExponent", .edit = R"([{"op": "copy", "from": "/material/brdf/lobes/0", "path": "/material/brdf/lobes/-"}, {"op": "remove", "path": "/material/brdf/lobes/1/n"}])", .where = "material.brdf.lobes[1]", .fragments = {"missing required key 'n'"}, .absent = {"did you mean"}},
  {.name = "NganLobeMissingRhoS", .edit = R"([{"op": "remove", "path": "/material/brdf/lobes/0/rho_s"}])", .where = "material.brdf.lobes[0]", .fragments = {"missing required key 'rho_s'"}},
  {.name = "RhoSOnAClassicLobe", .edit = R"({"material": {"brdf": {"form": "classic", "lobes": [{"cxy": [-1, -1, -1], "cz": [1, 1, 1], "n": 20, "rho_s": 0.2}]}}})", .where = "material.brdf.lobes[0].rho_s", .fragments = {"'rho_s' belongs to the \"ngan\" form"}},
  {.name = "NganLobeWithoutDirection", .edit = R"([{"op": "replace", "path": "/material/brdf/lobes/0/cxy", "value": 0}, {"op": "replace", "path": "/material/brdf/lobes/0/cz", "value": 0}])", .where = "material.brdf.lobes[0].cz", .fragments = {"'cxy' and 'cz' not both zero"}},
  {.name = "UnknownBrdfForm", .edit = R"({"material": {"brdf": {"form": "ngen"}}})", .where = "material.brdf.form", .fragments = {"expected one of \"classic\", \"ngan\"", "did you mean \"ngan\"?"}},
  {.name = "UnknownPresetWithSuggestion", .edit = R"({"material": {"brdf": null, "preset": "glossy-bump"}})", .where = "material.preset", .fragments = {"unknown preset \"glossy-bump\"", "did you mean \"glossy-bumps\"?"}},
  {.name = "BadValueOverridingAPreset", .edit = R"({"material": {"brdf": null, "preset": "glossy-bumps", "normal_strength": -1}})", .where = "material.normal_strength", .fragments = {"expected a number in [0, 100]", "got -1"}},
  {.name = "UvScaleZero", .edit = R"({"material": {"uv_scale": [1, 0]}})", .where = "material.uv_scale[1]", .fragments = {"expected a positive number", "got 0"}},
  {.name = "UnknownProceduralKind", .edit = R"({"material": {"normal_map": {"procedural": "fbn", "size": 16}}})", .where = "material.normal_map.procedural", .fragments = {"\"fbm\", \"bumps\", \"flat\"", "did you mean \"fbm\"?"}},
  {.name = "NormalMapFileMissing", .edit = R"({"material": {"normal_map": "maps/missing.png"}})", .where = "material.normal_map", .fragments = {"cannot read image '{dir}/maps/missing.png'", "does not exist"}},
  {.name = "NormalMapCorruptPng", .edit = R"({"material": {"normal_map": "x.png"}})", .file = "x.png", .where = "material.normal_map", .fragments = {"cannot read image", "x.png", "no PNG signature"}},
  {.name = "NormalMapPngWithDamagedData", .edit = R"({"material": {"normal_map": "damaged.png"}})", .file = "damaged.png", .where = "material.normal_map", .fragments = {"cannot read image", "damaged.png", "corrupt PNG file", "compressed image data is damaged"}},
  {.name = "NormalMapTruncatedPng", .edit = R"({"material": {"normal_map": "cut.png"}})", .file = "cut.png", .where = "material.normal_map", .fragments = {"cannot read image", "cut.png", "truncated PNG file"}},
  {.name = "NormalMapGrayscalePng", .edit = R"({"material": {"normal_map": "gray.png"}})", .file = "gray.png", .where = "material.normal_map", .fragments = {"normal map needs 3 channels", "gray.png"}},
  {.name = "NormalMapNotAFileNameOrObject", .edit = R"({"material": {"normal_map": 3}})", .where = "material.normal_map", .fragments = {"expected a file name or a {\"procedural\": ...} object", "got 3"}},
  // ---- lights
  {.name = "EmptyLights", .edit = R"({"lights": []})", .where = "lights", .fragments = {"expected at least one light"}},
  {.name = "UnknownLightType", .edit = R"([{"op": "replace", "path": "/lights/1/type", "value": "spot"}])", .where = "lights[1].type", .fragments = {"expected one of \"directional\", \"point\", \"environment\"", "got \"spot\""}},
  {.name = "MisspeltLightTypeWithSuggestion", .edit = R"([{"op": "move", "from": "/lights/0/type", "path": "/lights/0/tpye"}])", .where = "lights[0]", .fragments = {"missing required key 'type'", "did you mean 'type'?"}},
  {.name = "ZeroLengthToLight", .edit = R"([{"op": "replace", "path": "/lights/0/to_light", "value": [0, 0, 0]}])", .where = "lights[0].to_light", .fragments = {"expected a direction of non-zero length"}},
  {.name = "NegativeIrradiance", .edit = R"([{"op": "replace", "path": "/lights/0/irradiance", "value": [1, 1, -1]}])", .where = "lights[0].irradiance[2]", .fragments = {"expected a non-negative number", "got -1"}},
  {.name = "PointLightWithoutPosition", .edit = R"([{"op": "remove", "path": "/lights/1/position"}])", .where = "lights[1]", .fragments = {"missing required key 'position'"}},
  {.name = "EnvironmentFileMissing", .edit = R"([{"op": "replace", "path": "/lights/1", "value": {"type": "environment", "file": "env/missing.hdr"}}])", .where = "lights[1].file", .fragments = {"cannot read image '{dir}/env/missing.hdr'", "does not exist"}},
  {.name = "EnvironmentLatLongWrongAspect", .edit = R"([{"op": "replace", "path": "/lights/0", "value": {"type": "environment", "file": "square.png"}}])", .file = "square.png", .where = "lights[0].file", .fragments = {"a lat-long map must be twice as wide as it is high", "16x16"}},
  {.name = "EnvironmentAngularNotSquare", .edit = R"([{"op": "replace", "path": "/lights/0", "value": {"type": "environment", "file": "{shared}/envmaps/probulator_grace.hdr", "mapping": "angular"}}])", .file = "shared:envmaps/probulator_grace.hdr", .where = "lights[0].file", .fragments = {"an angular map must be square", "256x128"}},
  {.name = "EnvironmentBothFileAndBuiltin", .edit = R"([{"op": "replace", "path": "/lights/0", "value": {"type": "environment", "file": "sky.hdr", "builtin": "sky"}}])", .where = "lights[0]", .fragments = {"expected one of 'file' or 'builtin', got both"}},
  {.name = "UnknownBuiltinEnvironment", .edit = R"([{"op": "replace", "path": "/lights/0", "value": {"type": "environment", "builtin": "skye"}}])", .where = "lights[0].builtin", .fragments = {"expected one of \"sky\"", "did you mean \"sky\"?"}},
  // ---- render, style, seed
  {.name = "SupersampleZero", .edit = R"({"render": {"supersample": 0}})", .where = "render.supersample", .fragments = {"expected an integer in [1, 16]", "got 0"}},
  {.name = "ExposureNegative", .edit = R"({"render": {"exposure": -0.5}})", .where = "render.exposure", .fragments = {"expected a positive number", "got -0.5"}},
  {.name = "ExposureUnknownWord", .edit = R"({"render": {"exposure": "bright"}})", .where = "render.exposure", .fragments = {"expected one of \"auto\"", "got \"bright\""}},
  {.name = "SeedNegative", .edit = R"({"seed": -7})", .where = "seed", .fragments = {"expected a non-negative integer", "got -7"}},
  {.name = "SeedNotAnInteger", .edit = R"({"seed": 1.5})", .where = "seed", .fragments = {"expected a non-negative integer", "got 1.5"}},
  {.name = "StyleNotAnObject", .edit = R"({"style": "crosshatch"})", .where = "style", .fragments = {"expected an object", "got \"crosshatch\""}},
};
// clang-format on

// ---- the files a case's scene names (BadSceneCase::file) ------------------------------------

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

/// Writes the fixture `name` at `path`; false for a name no writer knows.
bool write_fixture(const std::string& name, const std::string& path) {
  static const std::map<std::string, std::function<void(const std::string&)>> writers = {
      {"points.obj", [](const std::string& p) { write_text(p, "v 0 0 0\nv 1 0 0\nv 0 1 0\n"); }},
      {"garbage.obj", [](const std::string& p) { write_text(p, "v 0 0 0\nv 1 0 0\nv zero 1 0\nf 1 2 3\n"); }},
      {"x.png",
       [](const std::string& p) {
         std::mt19937 rng(12345);
         std::vector<unsigned char> garbage(600);
         for (auto& b : garbage) b = static_cast<unsigned char>(rng() & 0xff);
         garbage[0] = 0x13;  // not the PNG signature by chance
         write_bytes(p, garbage);
       }},
      {"damaged.png",
       [](const std::string& p) {
         write_png(rgb_pattern(16, 16), p);
         std::vector<unsigned char> bytes = read_bytes(p);
         bytes.at(bytes.size() - 20) ^= 0x5a;  // the IDAT data's zlib checksum: it no longer matches the pixels
         write_bytes(p, bytes);
       }},
      {"cut.png",
       [](const std::string& p) {
         write_png(rgb_pattern(32, 32), p);
         std::vector<unsigned char> bytes = read_bytes(p);
         bytes.resize(bytes.size() / 2);
         write_bytes(p, bytes);
       }},
      {"gray.png", [](const std::string& p) { write_png(Image::gray(8, 8, 0.5f), p); }},
      {"square.png", [](const std::string& p) { write_png(rgb_pattern(16, 16), p); }},
  };
  const auto it = writers.find(name);
  if (it == writers.end()) return false;
  it->second(path);
  return true;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

class BadScene : public ::testing::TestWithParam<BadSceneCase> {
 protected:
  TempDir dir;
  std::string scene_path() const { return dir.file("scene.json"); }

  std::string expand(const std::string& s) const {
    return replace_all(replace_all(s, "{dir}", dir.path().lexically_normal().string()), "{shared}", testing::shared_data_dir());
  }

  /// Writes the case's fixture and scene file; skips the test or fails it when it cannot.
  void write_case() {
    const BadSceneCase& c = GetParam();
    if (c.file) {
      const std::string file = c.file;
      if (file.starts_with("shared:")) {
        const std::string relative = file.substr(7);
        if (testing::shared_data_dir().empty() || !fs::exists(testing::shared_data_dir() + "/" + relative)) {
          GTEST_SKIP() << "../shared/data/" << relative << " is absent";
        }
      } else if (!write_fixture(file, dir.file(file))) {
        FAIL() << "no fixture writer for '" << file << "' (write_fixture)";
      }
    }
    if ((c.text == nullptr) == (c.edit == nullptr)) {
      FAIL() << "a case has exactly one of 'edit' and 'text'";
    }
    if (c.text) {
      write_text(scene_path(), expand(c.text));
      return;
    }
    const json edit = json::parse(expand(c.edit));
    const json scene = edit.is_array() ? base_scene().patch(edit) : [&] {
      json s = base_scene();
      s.merge_patch(edit);
      return s;
    }();
    write_text(scene_path(), scene.dump(2));
  }
};

TEST_P(BadScene, ReaderNamesTheFileThePathAndWhatWasExpected) {
  write_case();
  if (IsSkipped() || HasFatalFailure()) return;
  const BadSceneCase& c = GetParam();
  const std::string path = scene_path();
  try {
    load_scene(path);
    ADD_FAILURE() << "load_scene accepted a bad scene:\n" << testing::read_text(path);
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << e.what();
    EXPECT_EQ(e.where(), c.where) << e.what();
    const std::string what = e.what();
    for (const std::string& f : c.fragments)
      EXPECT_NE(what.find(expand(f)), std::string::npos) << "'" << expand(f) << "' not in: " << what;
    for (const std::string& f : c.absent) EXPECT_EQ(what.find(f), std::string::npos) << "'" << f << "' in: " << what;
    // what() is "file: where: expected".
    EXPECT_EQ(what.rfind(path + ": " + c.where + ": ", 0), 0u) << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
  }
}

TEST_P(BadScene, RenderExitsWith2WithTheReadersMessageAndWritesNothing) {
  write_case();
  if (IsSkipped() || HasFatalFailure()) return;
  std::string message;
  try {
    load_scene(scene_path());
  } catch (const InputError& e) {
    message = e.what();
  }
  ASSERT_FALSE(message.empty()) << "the reader accepted the scene (see ReaderNamesTheFileThePathAndWhatWasExpected)";
  const std::string svg = dir.file("out.svg");
  const testing::CommandResult r = testing::run_cli("render -q '" + scene_path() + "' -o '" + svg + "'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("inkmat: error: " + message), std::string::npos) << "expected: " << message << "\ngot: " << r.output;
  EXPECT_FALSE(fs::exists(svg));
  EXPECT_FALSE(fs::exists(dir.file("out.settings.json")));
}

INSTANTIATE_TEST_SUITE_P(Table, BadScene, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadSceneCase>& case_info) { return std::string(case_info.param.name); });

TEST(BadSceneTable, BaseSceneIsValid) {
  TempDir dir;
  write_text(dir.file("scene.json"), base_scene().dump());
  EXPECT_NO_THROW(load_scene(dir.file("scene.json")));
}

TEST(BadSceneTable, CaseNamesAreUnique) {
  std::map<std::string, int> seen;
  for (const BadSceneCase& c : kCases) EXPECT_EQ(++seen[c.name], 1) << c.name;
}

// ---- the file itself ------------------------------------------------------------------------

TEST(BadSceneTable, SceneFileMissing) {
  TempDir dir;
  const std::string path = dir.file("nope.json");
  try {
    load_scene(path);
    ADD_FAILURE() << "load_scene accepted a missing file";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.where(), "");
    EXPECT_NE(std::string(e.what()).find("the file does not exist"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace inkmat
