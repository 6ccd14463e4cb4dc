// Hostile input to the CLI (issue 15): files that are not files, documents built to exhaust the
// parser, images whose header lies about their size, saved abstractions taken apart, flags at
// and past their bounds, outputs the system refuses. One table (kCases): each case prepares its
// inputs in a fresh folder, runs one command, and must get its exit code, a fragment of its
// message, and leave nothing new behind — no output, no temporary — in the folder.
//
// In `args`, "{dir}" is the case's folder and "{ab}" its copy of a saved abstraction.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/image_io.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::run_cli;
using testing::TempDir;
using testing::write_text;

// A small valid scene, quick to render.
const char* kScene = R"({"camera": {"projection": "orthographic", "extent": 2.4, "resolution": [40, 40]},
  "object": {"sphere": {"radius": 1}},
  "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4,
                        "lobes": [{"cxy": -1, "cz": 1, "n": 50, "rho_s": 0.2}]},
               "normal_map": {"procedural": "fbm", "size": 64, "frequency": 4, "amplitude": 10, "seed": 2}},
  "lights": [{"type": "directional", "to_light": [0, 0, 1], "irradiance": 1}]})";

std::string nested(const std::string& open, const std::string& close, int depth) {
  std::string s;
  for (int i = 0; i < depth; ++i) s += open;
  for (int i = 0; i < depth; ++i) s += close;
  return s;
}

std::string scene_with(const std::string& key_path_json) {
  // key_path_json is merged over kScene (RFC 7386).
  json scene = json::parse(kScene);
  scene.merge_patch(json::parse(key_path_json));
  return scene.dump();
}

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
  }
  return ~c;
}

std::string be32(std::uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A PNG of a few dozen bytes whose header claims width x height: a valid IHDR, then one IDAT
// chunk of 16 zero bytes (a reader learns the size before it reaches the data).
std::string png_claiming(std::uint32_t width, std::uint32_t height) {
  const std::string ihdr = "IHDR" + be32(width) + be32(height) + std::string("\x08\x02\x00\x00\x00", 5);
  const std::string idat = "IDAT" + std::string(16, '\0');
  return std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + ihdr + be32(crc32(ihdr)) + be32(16) + idat +
         be32(crc32(idat)) + be32(0) + "IEND" + be32(crc32("IEND"));
}

// The files a case works on, all in its own folder.
struct Fixture {
  TempDir dir;
  std::string path(const std::string& name) const { return dir.file(name); }
  void text(const std::string& name, const std::string& content) const { write_text(path(name), content); }
  void fifo(const std::string& name) const { ASSERT_EQ(mkfifo(path(name).c_str(), 0600), 0) << name; }
  void folder(const std::string& name) const { fs::create_directories(path(name)); }
  void exr(const std::string& name, const Image& image) const { write_exr(image, path(name)); }
  // A copy of one saved abstraction (made once) in DIR/ab, and its JSON to edit.
  json abstraction() const;
  void save_abstraction_json(const json& j) const { text("ab/abstraction.json", j.dump()); }
};

const std::string& saved_abstraction_dir() {
  static TempDir* dir = new TempDir();  // lives for the process: the cases copy from it
  static const std::string path = [] {
    const Scene s = load_scene_json(kScene, "hostile.json", "");
    PipelineOptions options;
    options.until = PipelineStop::abstraction;
    save_abstraction(run_pipeline(s, options).abstraction, dir->file("ab"));
    return dir->file("ab");
  }();
  return path;
}

json Fixture::abstraction() const {
  fs::copy(saved_abstraction_dir(), path("ab"), fs::copy_options::recursive);
  std::ifstream in(path("ab/abstraction.json"));
  return json::parse(in);
}

Image gray(int w, int h, float v) {
  Image img = Image::gray(w, h);
  for (float& p : img.data()) p = v;
  return img;
}

struct HostileCase {
  std::string name;
  std::function<void(const Fixture&)> prepare;
  std::string args;
  int exit_code;
  std::string fragment;  // in the message
};

const std::string kRender = "render -q ";
const std::string kOut = " -o {dir}/out.svg --png {dir}/out.png";

std::vector<HostileCase> cases() {
  std::vector<HostileCase> c;
  auto scene_case = [&](std::string name, std::function<void(const Fixture&)> prepare, std::string fragment) {
    c.push_back({std::move(name), std::move(prepare), kRender + "{dir}/scene.json" + kOut, 2, std::move(fragment)});
  };
  auto scene_text = [&](std::string name, std::string text, std::string fragment) {
    scene_case(std::move(name), [text](const Fixture& f) { f.text("scene.json", text); }, std::move(fragment));
  };

  // ---- documents built against the parser
  scene_text("NestedArraysAtTheTop", nested("[", "]", 100000), "nests deeper than 64 levels");
  scene_text("NestedObjectsAtTheTop", nested("{\"a\":", "}", 100000), "nests deeper than 64 levels");
  scene_text("NestedInsideAPresetMaterial",
             R"({"camera": {"resolution": [40, 40]}, "object": {"sphere": {}}, "material": {"preset": "oak", "x": )" +
                 nested("[", "]", 100000) + "}}",
             "material.x");
  scene_text("NestedInsideTheStyle",
             R"({"camera": {"resolution": [40, 40]}, "object": {"sphere": {}}, "style": {"x": )" + nested("{\"y\":", "}", 5000) + "}}",
             "style.x.y");
  scene_text("SixtyFiveLevels", R"({"style": )" + nested("[", "]", 64) + "}", "nests deeper than 64 levels");
  scene_text("DuplicateTopLevelKey",
             R"({"camera": {"resolution": [40, 40]}, "camera": {"resolution": [40, 40]}, "object": {"sphere": {}}})",
             "the key \"camera\" appears twice");
  scene_text("DuplicateKeyWithABadFirstValue",
             R"({"camera": {"resolution": [0, 0], "resolution": [40, 40]}, "object": {"sphere": {}}})",
             "camera.resolution: the key \"resolution\" appears twice");
  scene_text("DuplicateKeyInALobe", scene_with("{}").replace(scene_with("{}").find("\"n\":"), 4, "\"n\":5,\"n\":"),
             "material.brdf.lobes[0].n: the key \"n\" appears twice");
  scene_text("EmptyFile", "", "malformed JSON");
  scene_text("BinaryGarbage", std::string("\x00\xff\xfe\x01{", 5), "malformed JSON");
  scene_text("NumberTooLarge", R"({"camera": {"extent": 1e999}})", "does not fit in a double");
  scene_text("NotAnObject", "[1, 2, 3]", "expected");

  // ---- paths that are not regular files
  scene_case("SceneIsAFifo", [](const Fixture& f) { f.fifo("scene.json"); }, "is a FIFO");
  scene_case("SceneIsAFolder", [](const Fixture& f) { f.folder("scene.json"); }, "is a folder; expected a JSON file");
  scene_case("SceneIsMissing", [](const Fixture&) {}, "does not exist");
  scene_case("SceneIsLargerThanTheLimit", [](const Fixture& f) {
    f.text("scene.json", "{}");
    fs::resize_file(f.path("scene.json"), (std::uintmax_t{64} << 20) + 1);  // sparse: no disk used
  }, "larger than the 64 MiB accepted for a JSON file");
  c.push_back({"SceneIsADevice", [](const Fixture&) {}, kRender + "/dev/zero" + kOut, 2, "is a device"});
  scene_case("NormalMapIsAFifo", [](const Fixture& f) {
    f.fifo("n.png");
    f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.png"}})"));
  }, "is a FIFO");
  scene_case("NormalMapIsAFolder", [](const Fixture& f) {
    f.folder("n.png");
    f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.png"}})"));
  }, "is a folder");
  scene_case("DiffuseMapIsADevice", [](const Fixture& f) {
    f.text("scene.json", scene_with(R"({"material": {"diffuse_map": "/dev/null"}})"));
  }, "is a device");
  scene_case("MeshIsAFifo", [](const Fixture& f) {
    f.fifo("m.obj");
    f.text("scene.json", scene_with(R"({"object": {"sphere": null, "mesh": "m.obj"}})"));
  }, "is a FIFO");
  scene_case("MeshIsAFolder", [](const Fixture& f) {
    f.folder("m.obj");
    f.text("scene.json", scene_with(R"({"object": {"sphere": null, "mesh": "m.obj"}})"));
  }, "is a folder");
  scene_case("ProbeIsAFifo", [](const Fixture& f) {
    f.fifo("p.hdr");
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.hdr"}]})"));
  }, "is a FIFO");

  // ---- images that lie about their size, or hold no numbers
  scene_case("NormalMapPngClaims20000Square", [](const Fixture& f) {
    f.text("n.png", png_claiming(20000, 20000));
    f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.png"}})"));
  }, "20000x20000, larger than the 8192 pixels per side");
  scene_case("NormalMapPngClaims4GigapixelsOfOneRow", [](const Fixture& f) {
    f.text("n.png", png_claiming(0x7fffffffu, 1));
    f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.png"}})"));
  }, "its header (IHDR chunk) is invalid");  // libpng's own limit: a million pixels a row
  scene_case("ProbeHdrClaims32768By16384", [](const Fixture& f) {
    f.text("p.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 16384 +X 32768\n" + std::string(64, '\x01'));
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.hdr"}]})"));
  }, "larger than the 16384 pixels per side");
  // OpenEXR allocates an unknown attribute, or a preview, at the size the header claims (found
  // by fuzz_exr): 60 bytes that claim 1.9 GB, or a 60000 x 60000 preview.
  scene_case("ProbeExrAttributeClaimsGigabytes", [](const Fixture& f) {
    f.text("p.exr", std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + std::string("bomb\0opaque\0", 12) + std::string("\x00\x00\x00\x71", 4) + "abcd");
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.exr"}]})"));
  }, "corrupt OpenEXR header: the attribute 'bomb' (opaque) claims 1895825408 bytes");
  scene_case("ProbeExrPreviewClaimsGigabytes", [](const Fixture& f) {
    f.text("p.exr", std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + std::string("preview\0preview\0", 16) +
                        std::string("\x08\x00\x00\x00\x60\xea\x00\x00\x60\xea\x00\x00", 12) + "abcd");
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.exr"}]})"));
  }, "of 60000x60000 pixels claims 14400000000 bytes");
  scene_case("ProbeExrPreviewOverflowsSixtyFourBits", [](const Fixture& f) {  // 4 x w x h past 2^63
    f.text("p.exr", std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + std::string("preview\0preview\0", 16) +
                        std::string("\x08\x00\x00\x00\xff\xff\xff\xff\xff\xff\xff\xff", 12) + "abcd");
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.exr"}]})"));
  }, "claims more bytes than any file holds");
  scene_case("ProbeExrDataWindowTooWide", [](const Fixture& f) {  // OpenEXR sizes its buffers by it
    f.text("p.exr", std::string("\x76\x2f\x31\x01\x02\x00\x00\x00", 8) + std::string("dataWindow\0box2i\0", 17) +
                        std::string("\x10\x00\x00\x00" "\x00\x00\x00\x00" "\x00\x00\x00\x00" "\x07\x00\x28\x00" "\x07\x00\x00\x00", 20) + "ab");
    f.text("scene.json", scene_with(R"({"lights": [{"type": "environment", "file": "p.exr"}]})"));
  }, "the OpenEXR image is 2621448x8, larger than the 16384 pixels per side");
  scene_case("NormalMapHoldsNaN", [](const Fixture& f) {
    Image n(8, 8, {"R", "G", "B"});
    for (float& v : n.data()) v = 0.5f;
    n.at(3, 3, 2) = std::numeric_limits<float>::quiet_NaN();
    f.exr("n.exr", n);
    f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.exr"}})"));
  }, "holds NaN or infinite values");
  scene_case("DiffuseMapHoldsInfinity", [](const Fixture& f) {
    f.exr("d.exr", gray(8, 8, std::numeric_limits<float>::infinity()));
    f.text("scene.json", scene_with(R"({"material": {"diffuse_map": "d.exr"}})"));
  }, "holds NaN or infinite values");

  // ---- numbers that would overflow downstream
  scene_text("ClassicLobeCoefficientAt1e300",
             scene_with(R"({"material": {"brdf": {"form": "classic", "rho_d": 0.3, "lobes": [{"cxy": -1e300, "cz": 1e300, "n": 10}]}}})"),
             "material.brdf.lobes[0].cxy");
  scene_text("ClassicLobePeakOverflows",
             scene_with(R"({"material": {"brdf": {"form": "classic", "rho_d": 0.3, "lobes": [{"cxy": -2, "cz": 2, "n": 1000}]}}})"),
             "peak value");
  scene_text("NganLobeCoefficientTooLarge",
             scene_with(R"({"material": {"brdf": {"lobes": [{"cxy": -1e7, "cz": 1, "n": 10, "rho_s": 0.1}]}}})"),
             "material.brdf.lobes[0].cxy");
  scene_text("LobeExponentTooLarge",
             scene_with(R"({"material": {"brdf": {"lobes": [{"cxy": -1, "cz": 1, "n": 1e9, "rho_s": 0.1}]}}})"),
             "material.brdf.lobes[0].n");
  scene_text("NegativeSeed", scene_with(R"({"seed": -1})"), "seed");
  scene_text("FractionalSeed", scene_with(R"({"seed": 1.5})"), "seed");
  scene_text("ResolutionBeyondTheMaximum", scene_with(R"({"camera": {"resolution": [100000, 40]}})"), "camera.resolution");
  scene_text("ExtentBeyondTheImplicitBound", scene_with(R"({"camera": {"extent": 1e308}})"),
             "camera.extent: expected a positive number (of magnitude at most 1e+300), got 1e+308");
  scene_text("NaNIsNotJson", R"({"camera": {"extent": NaN}})", "malformed JSON");

  // ---- outputs the system refuses
  c.push_back({"OutputUnderAFile", [](const Fixture& f) { f.text("afile", "x"); },
               kRender + "--default --resolution 32 -o {dir}/afile/out.svg", 2, "does not exist"});
  c.push_back({"OutputNameTooLong", [](const Fixture&) {},
               kRender + "--default --resolution 32 -o {dir}/" + std::string(300, 'a') + ".svg", 2, "too long"});
  c.push_back({"AnalyzeOutUnderAFile", [](const Fixture& f) { f.text("afile", "x"); f.text("scene.json", kScene); },
               "analyze -q {dir}/scene.json --out {dir}/afile/ab", 2, "Not a directory"});
  // The folder-writing commands stage their folder whole (core/image_io.h: stage_output_folder).
  c.push_back({"MaterialFolderWithAFolderWhereAMapGoes",
               [](const Fixture& f) {
                 f.folder("m/normal_map.png");
                 f.text("m/material.json", "{}");
               },
               "materials show oak --out {dir}/m", 2, "normal_map.png: cannot write: expected a file here, and this is a folder"});
  c.push_back({"MaterialFolderIsAFile", [](const Fixture& f) { f.text("afile", "x"); },
               "materials show oak --out {dir}/afile", 2, "--out: expected a folder, and this is a file"});
  c.push_back({"GalleryFolderIsAFile", [](const Fixture& f) { f.text("afile", "x"); },
               "gallery -q --resolution 32 --out {dir}/afile", 2, "--out: expected a folder, and this is a file"});
  c.push_back({"EvalFiguresFolderIsAFile", [](const Fixture& f) { f.text("afile", "x"); },
               "eval --highlights --figures {dir}/afile", 2, "--figures: expected a folder, and this is a file"});
  c.push_back({"OutputAndDebugDirOnOnePath", [](const Fixture&) {},
               kRender + "--default --resolution 32 -o {dir}/x.svg --png {dir}/x.png --debug-dir {dir}/x.svg", 2,
               "Is a directory"});
  c.push_back({"PngInAMissingFolder", [](const Fixture&) {},
               kRender + "--default --resolution 32 -o {dir}/out.svg --png {dir}/no/out.png", 2, "does not exist"});

  c.push_back({"PhotorealToAJpeg", [](const Fixture&) {}, "photoreal -q --default -o {dir}/p.jpg", 2, "expected a .png or .exr"});
  c.push_back({"GbufferOutIsAFile", [](const Fixture& f) { f.text("g", "x"); }, "gbuffer -q --default --out {dir}/g", 2,
               "expected a folder"});
  c.push_back({"SvgNamedPng", [](const Fixture&) {}, kRender + "--default --resolution 32 -o {dir}/out.png", 2,
               "expected a file name ending in .svg"});
  c.push_back({"EmptySceneName", [](const Fixture&) {}, kRender + "'' -o {dir}/out.svg", 2, "expected a scene file"});

  // ---- inkmat tone on hostile images
  auto tone_case = [&](std::string name, std::function<void(const Fixture&)> prepare, std::string extra, std::string fragment) {
    c.push_back({std::move(name), std::move(prepare), "tone -q {dir}/in.png -o {dir}/out.svg " + extra, 2, std::move(fragment)});
  };
  tone_case("ToneImageIsAFifo", [](const Fixture& f) { f.fifo("in.png"); }, "", "is a FIFO");
  tone_case("ToneImageIsAFolder", [](const Fixture& f) { f.folder("in.png"); }, "", "is a folder");
  tone_case("ToneImageClaims20000Square", [](const Fixture& f) { f.text("in.png", png_claiming(20000, 20000)); }, "",
            "pixels per side");
  tone_case("ToneImageIsText", [](const Fixture& f) { f.text("in.png", "hello"); }, "", "unknown image format");
  tone_case("ToneWidthZero", [](const Fixture& f) { f.text("in.png", "hello"); }, "--width-px 0", "width-px");

  // ---- --settings files
  auto settings_case = [&](std::string name, std::function<void(const Fixture&)> prepare, std::string fragment) {
    c.push_back({std::move(name), std::move(prepare),
                 kRender + "--default --resolution 32 --settings {dir}/s.json -o {dir}/out.svg", 2, std::move(fragment)});
  };
  settings_case("SettingsIsAFifo", [](const Fixture& f) { f.fifo("s.json"); }, "is a FIFO");
  settings_case("SettingsIsAFolder", [](const Fixture& f) { f.folder("s.json"); }, "is a folder");
  settings_case("SettingsNestTooDeep", [](const Fixture& f) { f.text("s.json", R"({"style": )" + nested("[", "]", 1000) + "}"); },
                "nests deeper than 64 levels");
  settings_case("SettingsIsEmpty", [](const Fixture& f) { f.text("s.json", ""); }, "malformed JSON");
  settings_case("SettingsIsAnArray", [](const Fixture& f) { f.text("s.json", "[]"); }, "expected");
  settings_case("SettingsStyleUnknownKey", [](const Fixture& f) { f.text("s.json", R"({"style": {"markz": "hatch"}})"); },
                "markz");
  settings_case("SettingsIsADevice", [](const Fixture& f) { fs::create_symlink("/dev/zero", f.path("s.json")); }, "is a device");
  settings_case("SettingsDuplicateStyle", [](const Fixture& f) { f.text("s.json", R"({"style": {}, "style": {}})"); },
                "the key \"style\" appears twice");

  // ---- saved abstractions taken apart
  auto abstraction_case = [&](std::string name, std::function<void(const Fixture&)> prepare, std::string fragment) {
    c.push_back({std::move(name), std::move(prepare), "draw -q {ab}/abstraction.json -o {dir}/out.svg", 2, std::move(fragment)});
  };
  auto edit_abstraction = [&](std::string name, std::function<void(json&)> edit, std::string fragment) {
    abstraction_case(std::move(name), [edit](const Fixture& f) {
      json j = f.abstraction();
      edit(j);
      f.save_abstraction_json(j);
    }, std::move(fragment));
  };
  edit_abstraction("AbstractionWithoutTone", [](json& j) { j["images"].erase("tone"); }, "expected the image \"tone\"");
  edit_abstraction("AbstractionWithoutMask", [](json& j) { j["images"].erase("mask"); }, "expected the image \"mask\"");
  edit_abstraction("AbstractionWithNoImages", [](json& j) { j["images"] = json::object(); }, "images: expected the image");
  edit_abstraction("AbstractionFeaturePointAt1e300", [](json& j) {
    j["feature_lines"] = json::array({{{"closed", false}, {"points", {{1e300, 1e300}, {1, 1}}}}});
  }, "feature_lines[0].points[0]");
  edit_abstraction("AbstractionFeaturePointOffTheTexture", [](json& j) {
    j["feature_lines"] = json::array({{{"closed", false}, {"points", {{5000, 5}, {1, 1}}}}});
  }, "expected points on the");
  edit_abstraction("AbstractionViewOf100000Pixels", [](json& j) { j["inputs"]["view"]["width"] = 100000; }, "inputs.view.width");
  edit_abstraction("AbstractionImageNameClimbsOut", [](json& j) { j["images"]["tone"] = "../tone.exr"; },
                   "expected a file name beside abstraction.json");
  abstraction_case("AbstractionImageIsAFifo", [](const Fixture& f) {
    json j = f.abstraction();
    j["images"]["tone"] = "fifo.exr";
    f.fifo("ab/fifo.exr");
    f.save_abstraction_json(j);
  }, "is a FIFO");
  edit_abstraction("AbstractionWrongFormat", [](json& j) { j["format"] = "something-else"; }, "format");
  edit_abstraction("AbstractionFutureVersion", [](json& j) { j["version"] = 999; }, "version");
  edit_abstraction("AbstractionNegativeExposure", [](json& j) { j["exposure"] = -1; }, "exposure");
  edit_abstraction("AbstractionUnknownIntensitySource", [](json& j) { j["texture"]["intensity_source"] = "magic"; },
                   "texture.intensity_source");
  edit_abstraction("AbstractionPointIsNotAPair", [](json& j) {
    j["feature_lines"] = json::array({{{"closed", false}, {"points", {{1, 2, 3}}}}});
  }, "feature_lines[0].points[0]");
  edit_abstraction("AbstractionUnknownKey", [](json& j) { j["extra"] = 1; }, "extra");
  abstraction_case("AbstractionToneHasThreeChannels", [](const Fixture& f) {
    f.abstraction();
    const Image tone = read_image(f.path("ab/tone.exr"));
    f.exr("ab/tone.exr", Image(tone.width(), tone.height(), {"R", "G", "B"}, 0.5f));
  }, "channel");
  abstraction_case("AbstractionToneOfTheWrongSize", [](const Fixture& f) {
    f.abstraction();
    f.exr("ab/tone.exr", gray(7, 5, 0.5f));
  }, "inputs.view");
  abstraction_case("AbstractionFolderWithoutJson", [](const Fixture& f) { f.folder("ab"); }, "does not exist");
  abstraction_case("AbstractionToneHoldsNaN", [](const Fixture& f) {
    f.abstraction();
    const Image tone = read_image(f.path("ab/tone.exr"));
    f.exr("ab/tone.exr", gray(tone.width(), tone.height(), std::numeric_limits<float>::quiet_NaN()));
  }, "holds NaN or infinity");
  abstraction_case("AbstractionMaskAboveOne", [](const Fixture& f) {
    f.abstraction();
    const Image mask = read_image(f.path("ab/mask.exr"));
    f.exr("ab/mask.exr", gray(mask.width(), mask.height(), 3.0f));
  }, "expected mask values in [0, 1]");
  abstraction_case("AbstractionIsAFifo", [](const Fixture& f) { f.folder("ab"); f.fifo("ab/abstraction.json"); }, "is a FIFO");
  abstraction_case("AbstractionNestsTooDeep", [](const Fixture& f) {
    f.abstraction();
    f.text("ab/abstraction.json", nested("[", "]", 100000));
  }, "nests deeper than 64 levels");
  abstraction_case("AbstractionDuplicateKey", [](const Fixture& f) {
    std::string text = f.abstraction().dump();
    text.insert(1, R"("exposure": -1, )");
    f.text("ab/abstraction.json", text);
  }, "the key \"exposure\" appears twice");

  // ---- flags at and past their bounds
  auto flag_case = [&](std::string name, std::string flags, std::string fragment) {
    c.push_back({std::move(name), [](const Fixture&) {}, kRender + "--default --resolution 32 -o {dir}/out.svg " + flags, 2,
                 std::move(fragment)});
  };
  flag_case("SeedMinusOne", "--seed -1", "digits only");
  flag_case("SeedWithLetters", "--seed 12abc", "digits only");
  flag_case("DpiNaN", "--png {dir}/out.png --dpi nan", "expected a finite number in");
  flag_case("DpiInfinity", "--png {dir}/out.png --dpi inf", "expected a finite number in");
  flag_case("DpiAboveTheMaximum", "--png {dir}/out.png --dpi 4801", "expected a finite number in");
  flag_case("ResolutionZero", "--resolution 0", "resolution");
  flag_case("ResolutionAboveTheMaximum", "--resolution 99999", "resolution");
  flag_case("UnknownStyle", "--style crayon", "crayon");
  flag_case("MaxMemoryNotASize", "--max-memory 4x", "--max-memory: expected a memory size from 64M to 1024T");
  flag_case("MaxMemoryTwoPoints", "--max-memory 1.5.2G", "--max-memory: expected a memory size");
  flag_case("MaxMemoryBelowTheMinimum", "--max-memory 1M", "--max-memory: expected a memory size from 64M");
  flag_case("MaxMemoryNegative", "--max-memory -4G", "--max-memory");

  // ---- jobs beyond the resource budget (core/budget.h): refused before they allocate
  // (8192², the largest view, fits the default 4 GiB: docs/BENCHMARKS.md, "Memory".)
  c.push_back({"ViewBeyondTheBudget",
               [](const Fixture& f) { f.text("scene.json", scene_with(R"({"camera": {"resolution": [8192, 8192]}})")); },
               kRender + "{dir}/scene.json --max-memory 2G" + kOut, 2, "more than the budget of 2.0 GiB (--max-memory)"});
  c.push_back({"ViewBeyondASmallerBudget", [](const Fixture&) {}, kRender + "--default --resolution 2048 --max-memory 128M" + kOut, 2,
               "more than the budget of 128 MiB (--max-memory)"});
  scene_text("TinyPenOnAHugePage", scene_with(R"({"style": {"page": {"width_mm": 10000, "pen_width_mm": 0.01}}})"),
             "stipples of a");
  scene_text("TinyPenOnAHugePageHatched",
             scene_with(R"({"style": {"marks": "hatch", "page": {"width_mm": 10000, "pen_width_mm": 0.01}}})"),
             "px of hatching line");
  scene_text("SixtyFiveLobes", [] {
    json j = json::parse(kScene);
    for (int i = 0; i < 64; ++i) j["material"]["brdf"]["lobes"].push_back(j["material"]["brdf"]["lobes"][0]);
    return j.dump();
  }(), "material.brdf.lobes: expected at most 64 lobes");
  scene_text("BumpsCountTimesRadius",
             scene_with(R"({"material": {"normal_map": {"procedural": "bumps", "size": 8192, "count": 1000000, "radius_px": 200}}})"),
             "texel visits");
  scene_text("BumpsWiderThanTheirMap",
             scene_with(R"({"material": {"normal_map": {"procedural": "bumps", "size": 64, "radius_px": 1000}}})"),
             "material.normal_map.radius_px");
  scene_text("ScratchesDensityTimesSize",
             scene_with(R"({"material": {"normal_map": {"procedural": "scratches", "size": 8192, "density": 1000000}}})"),
             "lower 'density' or 'size'");
  c.push_back({"ProceduralMapBeyondTheBudget",
               [](const Fixture& f) { f.text("scene.json", scene_with(R"({"material": {"normal_map": {"procedural": "fbm", "size": 8192}}})")); },
               kRender + "{dir}/scene.json --max-memory 512M" + kOut, 2, "the 8192x8192 procedural fbm map"});
  c.push_back({"ImageHeaderBeyondTheBudget",
               [](const Fixture& f) {
                 f.text("n.png", png_claiming(8000, 8000));
                 f.text("scene.json", scene_with(R"({"material": {"normal_map": "n.png"}})"));
               },
               kRender + "{dir}/scene.json --max-memory 256M" + kOut, 2, "more than the memory budget of 256 MiB"});
  c.push_back({"PngPageTooLargeRefusedBeforeTheRender",
               [](const Fixture& f) { f.text("scene.json", scene_with(R"({"style": {"page": {"width_mm": 2000}}})")); },
               kRender + "{dir}/scene.json -o {dir}/out.svg --png {dir}/out.png --dpi 4800", 2, "lower --dpi or page.width_mm"});
  c.push_back({"PngRasterBeyondASmallerBudget", [](const Fixture&) {},
               kRender + "--default --resolution 64 --max-memory 256M -o {dir}/out.svg --png {dir}/out.png --dpi 2400", 2,
               "PNG raster"});
  abstraction_case("AbstractionViewBeyondTheBudget", [](const Fixture& f) {
    json j = f.abstraction();
    j["inputs"]["view"]["width"] = j["inputs"]["view"]["height"] = 8192;
    f.save_abstraction_json(j);
  }, "");
  c.back().args += " --max-memory 1G";
  c.back().fragment = "the maps of the 8192x8192 view";
  c.push_back({"DrawTinyPenFromASettingsFile",
               [](const Fixture& f) {
                 (void)f.abstraction();
                 f.text("s.json", R"({"style": {"page": {"width_mm": 10000, "pen_width_mm": 0.01}}})");
               },
               "draw -q {ab}/abstraction.json --settings {dir}/s.json -o {dir}/out.svg", 2, "Raise page.pen_width_mm"});
  c.push_back({"ToneImageWithATinyPen",
               [](const Fixture& f) {
                 write_png(gray(64, 64, 0.3f), f.path("in.png"));
                 f.text("s.json", R"({"style": {"page": {"width_mm": 10000, "pen_width_mm": 0.01}}})");
               },
               "tone -q {dir}/in.png --settings {dir}/s.json -o {dir}/out.svg", 2, "stipples of a"});
  return c;
}

// What a shell command prints on stdout.
std::string shell_output(const std::string& command) {
  std::string output;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;) output.append(buffer, n);
    pclose(pipe);
  }
  return output;
}

// Every path under dir, relative, files and folders.
std::set<std::string> entries(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::string expand(std::string args, const Fixture& f) {
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{dir}", f.dir.path().string()},
                                   std::pair<std::string, std::string>{"{ab}", f.path("ab")}})
    for (std::size_t at; (at = args.find(key)) != std::string::npos;) args.replace(at, key.size(), value);
  return args;
}

// Printed by name, not as gtest's byte dump.
void PrintTo(const HostileCase& hc, std::ostream* os) { *os << hc.name; }

class Hostile : public ::testing::TestWithParam<HostileCase> {};

TEST_P(Hostile, ExitsWithItsCodeAndMessageAndLeavesNothing) {
  const HostileCase& hc = GetParam();
  Fixture f;
  hc.prepare(f);
  if (::testing::Test::HasFatalFailure()) return;
  const std::set<std::string> before = entries(f.dir.path());
  // stdin from /dev/null: nothing may wait for a terminal (a FIFO read would hang the case until
  // ctest's timeout).
  const testing::CommandResult r = run_cli(expand(hc.args, f) + " < /dev/null");
  EXPECT_EQ(r.exit_code, hc.exit_code) << r.output;
  EXPECT_NE(r.output.find(hc.fragment), std::string::npos) << "expected \"" << hc.fragment << "\" in:\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  EXPECT_EQ(entries(f.dir.path()), before) << "the command left files behind";
}

INSTANTIATE_TEST_SUITE_P(Table, Hostile, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<HostileCase>& param) { return param.param.name; });

// SIGTERM and SIGINT at several moments of a render (the pipeline, the writing): exit 143 or
// 130 and nothing in the folder, no output and no temporary.
TEST(Interrupted, RenderKilledMidwayLeavesNothing) {
  const std::vector<double> delays_s = testing::sanitized() ? std::vector<double>{1.0, 3.0} : std::vector<double>{0.3, 0.9, 1.6};
  for (const char* signal_name : {"TERM", "INT"}) {
    for (double delay : delays_s) {
      TempDir dir;
      const std::string out = dir.file("out");
      const std::string command = std::string("sh -c '\"") + INKMAT_CLI + "\" render -q --default --resolution 1024 --style hatch -o " +
                                  out + ".svg --png " + out + ".png --pdf " + out + ".pdf --debug-dir " + out +
                                  "-stages </dev/null >/dev/null 2>&1 & pid=$!; sleep " + std::to_string(delay) +
                                  "; kill -" + signal_name + " $pid; wait $pid; echo $?'";
      const int code = std::atoi(shell_output(command).c_str());
      const std::set<std::string> left = entries(dir.path());
      if (code == 0) {
        // The render finished before the signal: then every output is there.
        EXPECT_EQ(left.count("out.svg") + left.count("out.png") + left.count("out.pdf"), 3u);
        continue;
      }
      EXPECT_EQ(code, std::string(signal_name) == "TERM" ? 143 : 130) << signal_name << " after " << delay << " s";
      EXPECT_TRUE(left.empty()) << signal_name << " after " << delay << " s left " << left.size() << " entries, e.g. "
                                << (left.empty() ? "" : *left.begin());
    }
  }
}

// The gallery writes a folder of about a hundred files: killed at any moment, it leaves neither
// the folder nor its staged copy.
TEST(Interrupted, GalleryKilledMidwayLeavesNothing) {
  const std::vector<double> delays_s = testing::sanitized() ? std::vector<double>{2.0, 6.0} : std::vector<double>{0.5, 2.0, 4.0};
  for (double delay : delays_s) {
    TempDir dir;
    const std::string command = std::string("sh -c '\"") + INKMAT_CLI + "\" gallery -q --resolution 48 --materials oak --out " +
                                dir.file("g") + " </dev/null >/dev/null 2>&1 & pid=$!; sleep " + std::to_string(delay) +
                                "; kill -TERM $pid; wait $pid; echo $?'";
    const int code = std::atoi(shell_output(command).c_str());
    const std::set<std::string> left = entries(dir.path());
    if (code == 0) {
      EXPECT_TRUE(left.count("g/index.html")) << "finished before the signal, without its index";
      continue;
    }
    EXPECT_EQ(code, 143) << "after " << delay << " s";
    EXPECT_TRUE(left.empty()) << "after " << delay << " s left " << left.size() << " entries, e.g. " << (left.empty() ? "" : *left.begin());
  }
}

// std::bad_alloc anywhere becomes exit code 3 and a message, with nothing written: an 8192²
// render under a 1.2 GB address-space limit. (The sanitizers reserve terabytes of address
// space, so there the limit cannot be set.)
TEST(OutOfMemory, RenderBeyondTheAddressSpaceLimitExitsWith3AndWritesNothing) {
  if (testing::sanitized()) GTEST_SKIP() << "ulimit -v is not usable under AddressSanitizer";
  TempDir dir;
  // --max-memory above the job's estimate: the budget lets it through, the system does not.
  const std::string command = std::string("sh -c 'ulimit -v 1200000; \"") + INKMAT_CLI +
                              "\" render -q --max-memory 64G --default --resolution 8192 -o " +
                              dir.file("out.svg") + " --png " + dir.file("out.png") + " </dev/null 2>&1; echo exit=$?'";
  const std::string output = shell_output(command);
  EXPECT_NE(output.find("out of memory while running 'render'"), std::string::npos) << output;
  EXPECT_NE(output.find("exit=3"), std::string::npos) << output;
  EXPECT_TRUE(entries(dir.path()).empty()) << output;
}

// INKMAT_THREADS is input too: anything but a thread count from 1 to 1024 stops with exit 2.
TEST(HostileEnvironment, BadThreadCountIsAnInputError) {
  for (const char* value : {"abc", "-2", "0", "99999", "4x"}) {
    TempDir dir;
    const std::string command = std::string("INKMAT_THREADS='") + value + "' '" + INKMAT_CLI +
                                "' render -q --default --resolution 32 -o " + dir.file("out.svg") + " </dev/null 2>&1; echo exit=$?";
    const std::string output = shell_output(command);
    EXPECT_NE(output.find("INKMAT_THREADS: expected a whole number of threads from 1 to 1024"), std::string::npos)
        << value << ":\n" << output;
    EXPECT_NE(output.find("exit=2"), std::string::npos) << value << ":\n" << output;
    EXPECT_TRUE(entries(dir.path()).empty()) << value;
  }
}

// A full disk: each writer's failure says why, and nothing is left, in a 64 KiB tmpfs (skipped
// where this process may not mount one).
TEST(HostileEnvironment, FullDiskSaysWhyAndLeavesNothing) {
  TempDir dir;
  const std::string full = dir.file("full");
  fs::create_directories(full);
  if (std::system(("mount -t tmpfs -o size=64k tmpfs '" + full + "' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)";
  struct Unmount {
    std::string path;
    ~Unmount() { (void)std::system(("umount '" + path + "'").c_str()); }
  } unmount{full};
  for (const std::string& outputs : {" -o " + full + "/out.svg --resolution 512",
                                     " -o " + dir.file("out.svg") + " --png " + full + "/out.png --resolution 512",
                                     " -o " + dir.file("out.svg") + " --pdf " + full + "/out.pdf --resolution 512"}) {
    const std::string output = shell_output("'" + std::string(INKMAT_CLI) + "' render -q --default" + outputs + " </dev/null 2>&1; echo exit=$?");
    EXPECT_NE(output.find("No space left on device"), std::string::npos) << outputs << ":\n" << output;
    EXPECT_NE(output.find("exit=2"), std::string::npos) << outputs << ":\n" << output;
    EXPECT_TRUE(entries(full).empty()) << outputs;
    EXPECT_FALSE(fs::exists(dir.file("out.svg"))) << outputs;
  }
  const std::string output =
      shell_output("'" + std::string(INKMAT_CLI) + "' analyze -q --default --out " + full + "/ab </dev/null 2>&1; echo exit=$?");
  EXPECT_NE(output.find("No space left on device"), std::string::npos) << output;
  EXPECT_TRUE(entries(full).empty());
}

// libpng prints its own "libpng error: ..." on stderr besides returning it; ours is the one
// message. (Sanitizer builds keep stderr open during a decode, for the sanitizers' reports.)
TEST(HostileEnvironment, ImageLibrariesPrintNothingOfTheirOwn) {
  if (testing::sanitized()) GTEST_SKIP() << "the codec keeps stderr open under the sanitizers";
  TempDir dir;
  write_png(gray(16, 16, 0.5f), dir.file("in.png"));
  std::string bytes = testing::read_text(dir.file("in.png"));
  bytes[37] = 'X';  // the IDAT chunk's type: "invalid chunk type"
  write_text(dir.file("in.png"), bytes);
  const std::string output =
      shell_output("'" + std::string(INKMAT_CLI) + "' tone -q " + dir.file("in.png") + " -o " + dir.file("out.svg") + " </dev/null 2>&1");
  EXPECT_NE(output.find("inkmat: error: " + dir.file("in.png")), std::string::npos) << output;
  EXPECT_EQ(output.find("libpng"), std::string::npos) << output;
  EXPECT_EQ(std::count(output.begin(), output.end(), '\n'), 1) << output;
}

TEST(HostileTable, HasAtLeastAHundredCasesWithUniqueNames) {
  std::set<std::string> names;
  for (const HostileCase& hc : cases()) EXPECT_TRUE(names.insert(hc.name).second) << hc.name;
  EXPECT_GE(names.size(), 100u);
}

}  // namespace
}  // namespace inkmat
