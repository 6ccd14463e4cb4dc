// A model file's materials in a scene (scene/mesh_materials.h, the scene reader): the MTL and
// glTF mappings, `material` and `materials` overrides, several parts in one view (the
// G-buffer's material_id and per-part shading), embedded textures, height maps, and
// `camera.frame`. Models are written by the tests, or read from Debian's assimp-testmodels.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/abstraction/gloss.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/ink/engine.h>
#include <inkmat/material/procedural.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/mesh_materials.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

using testing::TempDir;
using testing::write_text;

/// Two unit squares side by side facing +z, the left in material "red", the right in "blue".
void write_two_part_model(const TempDir& dir, const std::string& mtl) {
  write_text(dir.file("parts.mtl"), mtl);
  write_text(dir.file("parts.obj"),
             "mtllib parts.mtl\n"
             "v -1 -0.5 0\nv 0 -0.5 0\nv 0 0.5 0\nv -1 0.5 0\nv 1 -0.5 0\nv 1 0.5 0\n"
             "vn 0 0 1\n"
             "usemtl red\nf 1//1 2//1 3//1 4//1\n"
             "usemtl blue\nf 2//1 5//1 6//1 3//1\n");
}
const std::string kParts =
    "newmtl red\nKd 0.7 0.1 0.1\nKs 0.2 0.2 0.2\nNs 120\n"
    "newmtl blue\nKd 0.1 0.1 0.6\nKs 0.3 0.3 0.3\nNs 900\n";

std::string scene_text(const std::string& extra) {
  return R"({"camera": {"extent": 1.2, "resolution": [64, 32]}, "object": {"mesh": "parts.obj"},
             "lights": [{"type": "directional", "to_light": [0.6, 0, 0.8]}])" +
         extra + "}";
}

Scene load(const TempDir& dir, const std::string& extra) {
  write_text(dir.file("scene.json"), scene_text(extra));
  return load_scene(dir.file("scene.json"));
}

/// The same BRDF up to the single precision Assimp reads a file's numbers in.
void expect_same_lobes(const LafortuneBrdf& a, const LafortuneBrdf& b) {
  ASSERT_EQ(a.lobes().size(), b.lobes().size());
  for (std::size_t k = 0; k < a.lobes().size(); ++k) {
    EXPECT_DOUBLE_EQ(a.lobes()[k].n, b.lobes()[k].n);
    EXPECT_DOUBLE_EQ(a.lobes()[k].cxy, b.lobes()[k].cxy);
    EXPECT_DOUBLE_EQ(a.lobes()[k].cz, b.lobes()[k].cz);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.lobes()[k].log_scale[c], b.lobes()[k].log_scale[c], 1e-6);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.rho_d()[c], b.rho_d()[c], 1e-7);
}

TEST(SceneMaterials, EachPartOfTheModelGetsItsOwnMaterialFromTheMtl) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  const Scene s = load(dir, "");
  ASSERT_EQ(s.part_count(), 2u);
  EXPECT_EQ(s.part(0).name, "red");
  EXPECT_EQ(s.part(1).name, "blue");
  // Ns is the Phong exponent of one lobe about the mirror direction: the same lobe as a scene
  // that writes it out in JSON.
  for (std::size_t k = 0; k < 2; ++k) {
    const bool red = k == 0;
    write_text(dir.file("json.json"),
               R"({"camera": {}, "object": {"sphere": {}}, "lights": [{"type": "directional", "to_light": [0, 0, 1]}],
                   "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": )" +
                   std::string(red ? "[0.7, 0.1, 0.1]" : "[0.1, 0.1, 0.6]") +
                   R"(, "lobes": [{"cxy": -1, "cz": 1, "n": )" + (red ? "120" : "900") + R"(, "rho_s": )" +
                   (red ? "[0.2, 0.2, 0.2]" : "[0.3, 0.3, 0.3]") + "}]}}}");
    expect_same_lobes(s.part(k).brdf, load_scene(dir.file("json.json")).material.brdf);
  }
}

TEST(SceneMaterials, EachPartIsShadedWithItsOwnMaterial) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  const GBuffer g = render_gbuffer(load(dir, ""));
  // Left half red (part 0), right half blue (part 1), seen face on, lit from 37 degrees aside
  // (so that the lobes send no highlight to the camera).
  int left = 0, right = 0;
  for (int y = 8; y < 24; ++y) {
    for (int x = 8; x < 28; ++x) left += g.material_id.at(x, y) == 0 && g.mask.at(x, y) > 0;
    for (int x = 36; x < 56; ++x) right += g.material_id.at(x, y) == 1 && g.mask.at(x, y) > 0;
  }
  EXPECT_EQ(left, 16 * 20);
  EXPECT_EQ(right, 16 * 20);
  const Vec3 red = g.photoreal.rgb_at(16, 16), blue = g.photoreal.rgb_at(48, 16);
  EXPECT_GT(red.x, 2 * red.z);
  EXPECT_GT(blue.z, 2 * blue.x);
}

TEST(SceneMaterials, SceneMaterialCoversEveryPartAndMaterialsOverrideOneByName) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  const std::string plain = R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.5, 0.5, 0.5]}})";
  const Scene all = load(dir, ", \"material\": " + plain);
  EXPECT_EQ(all.part_count(), 1u);
  const GBuffer g = render_gbuffer(all);
  EXPECT_EQ(g.material_id.at(48, 16), 0.0f);  // every triangle is part 0 now

  // A named override merges key by key over the file's material; the other part keeps its own.
  const Scene one = load(dir, R"(, "materials": {"blue": {"brdf": {"rho_d": [0.2, 0.9, 0.2]}}})");
  ASSERT_EQ(one.part_count(), 2u);
  EXPECT_DOUBLE_EQ(one.part(1).brdf.rho_d().y, 0.9);
  EXPECT_DOUBLE_EQ(one.part(1).brdf.lobes()[0].n, 900);  // from the MTL still
  EXPECT_NEAR(one.part(0).brdf.rho_d().x, 0.7, 1e-7);

  // A preset replaces the file's material.
  const Scene preset = load(dir, R"(, "materials": {"red": {"preset": "lambert-white"}})");
  EXPECT_EQ(preset.part(0).preset, "lambert-white");
  EXPECT_TRUE(preset.part(0).brdf.lobes().empty());

  // A name the file does not have is an error at its JSON path, with the closest name.
  write_text(dir.file("scene.json"), scene_text(R"(, "materials": {"bleu": {}})"));
  try {
    load_scene(dir.file("scene.json"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("scene.json"));
    EXPECT_EQ(e.where(), "materials.bleu");
    EXPECT_NE(e.expected().find("did you mean \"blue\""), std::string::npos) << e.what();
  }
}

TEST(SceneMaterials, GltfRoughnessGivesLowerSharpnessTheRougherItIs) {
  double previous_n = 1e300, previous_sharpness = 1e300;
  for (const double roughness : {0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0}) {
    SCOPED_TRACE(roughness);
    const double n = lobe_exponent_from_roughness(roughness);
    EXPECT_LT(n, previous_n);
    previous_n = n;
    // Through the whole mapping: a sphere in the mapped material, its sharpness (§4.2).
    MeshMaterial m;
    m.model = MeshMaterial::Model::metallic_roughness;
    m.base_color = {0.8, 0.8, 0.8};
    m.metallic = 0;
    m.roughness = roughness;
    const std::string text = R"({"camera": {}, "object": {"sphere": {}}, "lights": [{"type": "directional", "to_light": [0, 0, 1]}],
                                 "material": )" + material_json_from_file(m, "").dump() + "}";
    const Scene s = load_scene_json(text, "gltf.json", "");
    const double sharpness = specular_sharpness(s.material.brdf, nullptr).sharpness;
    EXPECT_LT(sharpness, previous_sharpness);
    previous_sharpness = sharpness;
  }
  // Roughness 0 is a mirror up to the cap; roughness 1 the cosine lobe.
  EXPECT_DOUBLE_EQ(lobe_exponent_from_roughness(0), 1e4);
  EXPECT_DOUBLE_EQ(lobe_exponent_from_roughness(1), 1);
}

TEST(SceneMaterials, AHeightMapBecomesTheNormalMap) {
  TempDir dir;
  // A vertical sinusoid of heights: the normals lean along x only.
  Image height = Image::gray(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) height.at(x, y) = static_cast<float>(0.5 + 0.5 * std::sin(2 * kPi * x / 16.0));
  write_png(height, dir.file("bumps.png"));
  write_two_part_model(dir, kParts + "map_Bump -bm 1.5 bumps.png\n");
  const Scene s = load(dir, "");
  ASSERT_TRUE(s.part(1).normal_map.has_value());
  EXPECT_FALSE(s.part(0).normal_map.has_value());
  const Image expected = normals_from_height(read_image(dir.file("bumps.png")), 3.0);  // 2 x -bm
  double worst = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) worst = std::max(worst, length(s.part(1).normal_map->rgb_at(x, y) - expected.rgb_at(x, y)));
  EXPECT_LT(worst, 1e-5);
}

TEST(SceneMaterials, AMissingTextureIsAnErrorNamingIt) {
  TempDir dir;
  write_two_part_model(dir, kParts + "map_Kd absent.png\n");
  write_text(dir.file("scene.json"), scene_text(""));
  try {
    load_scene(dir.file("scene.json"));
    ADD_FAILURE() << "loaded without its texture";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("absent.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("blue"), std::string::npos) << e.what();
  }
}

TEST(SceneMaterials, EmbeddedTexturesOfAGlbAreDecoded) {
  const std::string model = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  if (!std::filesystem::is_regular_file(model)) GTEST_SKIP() << model << " is absent (assimp-testmodels): skipping";
  const Scene s = load_scene_json(R"({"camera": {"frame": "auto"}, "object": {"mesh": ")" + model +
                                      R"("}, "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
                                  "glb.json", "");
  ASSERT_TRUE(s.material.diffuse_map.has_value());
  EXPECT_GT(s.material.diffuse_map->width(), 1);
  EXPECT_EQ(s.material.diffuse_map_source, model + "#0");
}

TEST(SceneMaterials, FromFileTakesTheModelFilesCamera) {
  TempDir dir;
  // One triangle in z = 0, and a camera "Side" placed by its node 4 units along +z and
  // 1 along +x, looking down -z (glTF cameras look along their node's -z).
  const std::string base64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  write_text(dir.file("camera.gltf"),
             R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
  "nodes": [{"mesh": 0}, {"name": "Side", "camera": 0, "translation": [1, 0, 4]}],
  "cameras": [{"name": "Side", "type": "perspective", "perspective": {"yfov": 0.5, "aspectRatio": 1, "znear": 0.1}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                 base64 + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})");
  const auto scene = [&](const std::string& camera) {
    write_text(dir.file("scene.json"), R"({"camera": )" + camera + R"(, "object": {"mesh": "camera.gltf"},
                                          "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})");
    return load_scene(dir.file("scene.json"));
  };
  const Scene s = scene(R"({"from_file": "Side", "resolution": [64, 64]})");
  EXPECT_EQ(s.camera.projection, Camera::Projection::perspective);
  EXPECT_NEAR(s.camera.eye.x, 1, 1e-6);
  EXPECT_NEAR(s.camera.eye.z, 4, 1e-6);
  EXPECT_NEAR(normalize(s.camera.target - s.camera.eye).z, -1, 1e-6);
  EXPECT_NEAR(s.camera.fov_deg, 0.5 * 180 / kPi, 1e-4);
  // A name the file does not have, and a scene object not read from a file, are errors.
  try {
    scene(R"({"from_file": "Sid"})");
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "camera.from_file");
    EXPECT_NE(e.expected().find("did you mean \"Side\""), std::string::npos) << e.what();
  }
}

TEST(SceneMaterials, FrameAutoFitsTheObjectInTheView) {
  for (const std::string projection : {"orthographic", "perspective"}) {
    SCOPED_TRACE(projection);
    const Scene s = load_scene_json(R"({"camera": {"projection": ")" + projection +
                                        R"(", "frame": {"margin": 0.1}, "eye": [0, 0, 1], "resolution": [96, 64]},
                                        "object": {"sphere": {"center": [5, -3, 2], "radius": 2}},
                                        "lights": [{"type": "directional", "to_light": [0, 0, 1]}],
                                        "material": {"preset": "lambert-white"}})",
                                    "frame.json", "");
    const GBuffer g = render_gbuffer(s);
    int x0 = 96, x1 = -1, y0 = 64, y1 = -1;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 96; ++x)
        if (g.mask.at(x, y) > 0) x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    // Centred, whole, and filling the height but for the margin.
    EXPECT_NEAR((x0 + x1) / 2.0, 47.5, 1.0);
    EXPECT_NEAR((y0 + y1) / 2.0, 31.5, 1.0);
    EXPECT_GT(y0, 0);
    EXPECT_LT(y1, 63);
    EXPECT_GT(y1 - y0 + 1, 64 / 1.1 - 4);
  }
}


TEST(SceneMaterials, EachPartHasItsOwnAbstractionAndItRoundTrips) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  Scene s = load(dir, "");
  s.camera.width = 128;
  s.camera.height = 64;
  PipelineOptions options;
  options.until = PipelineStop::abstraction;
  const Abstraction a = run_pipeline(s, options).abstraction;
  ASSERT_EQ(a.part_count(), 2u);
  EXPECT_EQ(a.part(0).name, "red");
  EXPECT_EQ(a.part(1).name, "blue");
  // Ns 120 against Ns 900: the blue part's highlight is the sharper (§4.2), and its lobe the
  // stronger against its darker diffuse (Pellacini contrast).
  EXPECT_GT(a.part(1).sharpness.sharpness, 1.5 * a.part(0).sharpness.sharpness);
  EXPECT_GT(a.part(1).contrast.contrast, a.part(0).contrast.contrast);
  EXPECT_FALSE(a.material_id.empty());
  // Saved and read back exactly, parts and ids included.
  save_abstraction(a, dir.file("abstraction"));
  EXPECT_EQ(load_abstraction(dir.file("abstraction")), a);
  // A part alone: its own measures, and the mask held to its pixels.
  const Abstraction blue = part_view(a, 1);
  EXPECT_EQ(blue.sharpness, a.part(1).sharpness);
  EXPECT_TRUE(blue.further_materials.empty());
  for (int x = 0; x < 128; ++x)
    if (blue.mask.at(x, 32) > 0) {
      EXPECT_GT(x, 60);
    }
}

TEST(SceneMaterials, TheDrawingHasALineBetweenThePartsWhenAsked) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  Scene s = load(dir, "");
  s.camera.width = 256;
  s.camera.height = 128;
  PipelineOptions options;
  options.until = PipelineStop::abstraction;
  const Abstraction a = run_pipeline(s, options).abstraction;
  InkStyle style = scene_style(s);
  style.sketchy_strokes = 1;
  InkStats with_stats, without_stats;
  const Drawing with = draw_ink(a, style, &with_stats);
  style.material_boundaries = false;
  const Drawing without = draw_ink(a, style, &without_stats);
  // Without boundaries the contour is the object's outline alone; with them, strokes more,
  // and they run down the middle, where the red part meets the blue.
  EXPECT_GT(with_stats.contour_strokes, without_stats.contour_strokes);
  double inside_length = 0;
  for (const Polyline& stroke : with.layers[0].strokes)
    for (std::size_t i = 1; i < stroke.points.size(); ++i) {
      const Vec2 m = (stroke.points[i] + stroke.points[i - 1]) * 0.5;
      if (std::abs(m.x - 128) < 6 && m.y > 30 && m.y < 98) inside_length += length(stroke.points[i] - stroke.points[i - 1]);
    }
  EXPECT_GT(inside_length, 50);  // the boundary is about 107 px long (one unit at 107 px per unit)
  for (const Polyline& stroke : without.layers[0].strokes)
    for (const Vec2& p : stroke.points) EXPECT_FALSE(std::abs(p.x - 128) < 4 && p.y > 40 && p.y < 88);
  // Both parts have tone marks.
  int left = 0, right = 0;
  for (const Vec2& p : with.layers[2].dots) (p.x < 128 ? left : right) += 1;
  EXPECT_GT(left, 20);
  EXPECT_GT(right, 20);
}

TEST(SceneMaterials, PartsFreedAsTheyAreDrawnGiveTheSameDrawing) {
  // Without stages each part's view (a copy of the maps) is freed as it is drawn; with them
  // it is kept. The drawing is the same, stipples and hatching alike.
  TempDir dir;
  write_two_part_model(dir, kParts);
  Scene s = load(dir, "");
  s.camera.width = 192;
  s.camera.height = 96;
  PipelineOptions options;
  options.until = PipelineStop::abstraction;
  const Abstraction a = run_pipeline(s, options).abstraction;
  ASSERT_EQ(a.part_count(), 2u);
  for (const InkStyle::Marks marks : {InkStyle::Marks::stipple, InkStyle::Marks::hatch}) {
    InkStyle style = scene_style(s);
    style.marks = marks;
    InkStages stages;
    const Drawing kept = draw_ink(a, style, nullptr, &stages);
    EXPECT_EQ(draw_ink(a, style), kept);
    Abstraction given_up = a;
    EXPECT_EQ(draw_ink_releasing_maps(given_up, style), kept);
  }
}

TEST(SceneMaterials, ABrokenModelExitsWith2AndWritesNothing) {
  // Broken files of assimp-testmodels, and ones the test writes: each a message naming the
  // file, exit 2, and nothing in the output folder.
  std::vector<std::string> models = {"missing_mtl.obj", "utf16.obj", "points.ply", "nan.obj"};
  const std::string set = "/usr/share/assimp/models";
  for (const char* broken : {"glTF2/MissingBin/BoxTextured.gltf", "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf",
                             "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "glTF2/wrongTypes/badArray.gltf",
                             "invalid/malformed.obj", "invalid/empty.ply"})
    if (std::filesystem::exists(set + "/" + broken)) models.push_back(set + "/" + broken);
  TempDir dir;
  write_text(dir.file("missing_mtl.obj"), "mtllib absent.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  write_text(dir.file("utf16.obj"), std::string("\xff\xfev\0 \0" "0\0", 8));
  write_text(dir.file("points.ply"), "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                     "property float z\nend_header\n0 0 0\n");
  write_text(dir.file("nan.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  for (const std::string& model : models) {
    SCOPED_TRACE(model);
    const std::string out = dir.file("out");
    std::filesystem::create_directories(out);
    write_text(dir.file("scene.json"), R"({"camera": {"frame": "auto"}, "object": {"mesh": ")" + model +
                                           R"("}, "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})");
    const testing::CommandResult r = testing::run_cli("render -q " + dir.file("scene.json") + " -o " + out + "/d.svg --png " + out + "/d.png");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << r.output;
    EXPECT_TRUE(std::filesystem::is_empty(out)) << r.output;
  }
}

TEST(SceneMaterials, AnalyzeWritesOneBlockPerMaterial) {
  TempDir dir;
  write_two_part_model(dir, kParts);
  write_text(dir.file("scene.json"), scene_text(""));
  const testing::CommandResult r =
      testing::run_cli("analyze -q " + dir.file("scene.json") + " --no-figures --out " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("material 1 of 2: red"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("material 2 of 2: blue"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(testing::read_text(dir.file("out/abstraction.json")));
  EXPECT_EQ(j.at("material_name"), "red");
  ASSERT_EQ(j.at("further_materials").size(), 1u);
  EXPECT_EQ(j.at("further_materials")[0].at("material_name"), "blue");
  EXPECT_NE(j.at("specular_sharpness"), j.at("further_materials")[0].at("specular_sharpness"));
  EXPECT_EQ(j.at("images").at("material_id"), "material_id.exr");
}

}  // namespace
}  // namespace inkmat
