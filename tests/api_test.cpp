// The public API (include/inkmat/inkmat.h): the same maps, abstraction and drawing as the
// pipeline the CLI runs, errors as the public types with the JSON path, objects that share
// their contents, scenes from structs equal to the JSON they stand for.
#include <inkmat/inkmat.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/pipeline/pipeline.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace im = inkmat::api;

const char* kSmallScene = R"({"camera": {"resolution": [96, 96]}, "object": {"sphere": {}},
  "material": {"preset": "smooth-plastic"}, "lights": [{"type": "environment", "builtin": "sky"}]})";

TEST(PublicApi, MapsAreThePipelinesOwnBitForBit) {
  const im::Scene scene = im::Scene::from_json(kSmallScene);
  const im::GBuffer g = im::render(scene);
  PipelineOptions until_gbuffer;
  until_gbuffer.until = PipelineStop::gbuffer;
  until_gbuffer.supersample = 0;  // the scene's, as api::render's default
  const Scene internal = load_scene_json(kSmallScene, "<string>", "");
  const PipelineResult full = run_pipeline(internal, until_gbuffer);
  ASSERT_EQ(g.names().size(), full.gbuffer.named().size());
  for (const auto& [name, image] : full.gbuffer.named()) {
    const im::Image m = g.map(name);
    ASSERT_EQ(m.width(), image->width()) << name;
    ASSERT_EQ(m.channels(), image->channels()) << name;
    EXPECT_EQ(std::memcmp(m.data(), image->data().data(), image->data().size() * sizeof(float)), 0) << name;
  }
  EXPECT_EQ(g.exposure(), full.gbuffer.exposure);
  // Past the G-buffer the pipeline renders only the maps the analysis reads and moves them into
  // the abstraction: the same maps, bit for bit, as analysing the full G-buffer.
  PipelineOptions until_abstraction = until_gbuffer;
  until_abstraction.until = PipelineStop::abstraction;
  const PipelineResult run = run_pipeline(internal, until_abstraction);
  EXPECT_TRUE(run.gbuffer.photoreal.empty() && run.gbuffer.mask.empty() && run.gbuffer.depth.empty());
  EXPECT_EQ(run.gbuffer.exposure, full.gbuffer.exposure);
  EXPECT_EQ(run.abstraction, compute_abstraction(internal, full.gbuffer));
  const im::Abstraction a = im::analyze(g);
  EXPECT_EQ(a.specular_sharpness(), run.abstraction.sharpness.sharpness);
  EXPECT_EQ(a.specular_contrast(), run.abstraction.contrast.contrast);
  const im::Image tone = a.map("tone");
  EXPECT_EQ(std::memcmp(tone.data(), run.abstraction.tone.data().data(), run.abstraction.tone.data().size() * sizeof(float)), 0);
}

TEST(PublicApi, ImagesShareTheirPixelsAndOutliveTheirSource) {
  im::Image tone;
  {
    const im::GBuffer g = im::render(im::Scene::from_json(kSmallScene));
    tone = g.map("tone");
    EXPECT_EQ(g.map("tone").data(), tone.data()) << "a second get copies nothing";
  }
  // The G-buffer is gone; the image still holds its pixels (the sphere's centre is lit).
  ASSERT_EQ(tone.width(), 96);
  EXPECT_LT(tone.at(48, 48), 1.0f);
  EXPECT_EQ(tone.at(0, 0), 1.0f) << "white paper off the object";
  EXPECT_THROW(tone.at(96, 0), im::InputError);
}

TEST(PublicApi, ErrorsArePublicTypesWithTheJsonPath) {
  try {
    im::Scene::from_json(R"({"camera": {"resolution": [0, 5]}, "object": {"sphere": {}},
      "material": {"preset": "smooth-plastic"}, "lights": [{"type": "environment", "builtin": "sky"}]})",
                         "", "my-scene.json");
    ADD_FAILURE() << "a zero resolution was accepted";
  } catch (const im::InputError& e) {
    EXPECT_EQ(e.file(), "my-scene.json");
    EXPECT_EQ(e.json_path().rfind("camera.resolution", 0), 0u) << e.json_path();
    EXPECT_NE(std::string(e.what()).find(e.message()), std::string::npos);
  }
  try {
    im::Scene::from_json(R"({"camera": {}, "object": {"sphere": {}}, "material": {"preset": "brushed-metl"},
      "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})");
    ADD_FAILURE() << "an unknown preset was accepted";
  } catch (const im::Error& e) {
    EXPECT_EQ(e.json_path(), "material.preset");
    EXPECT_NE(e.message().find("brushed-metal"), std::string::npos) << "did you mean: " << e.message();
  }
  EXPECT_THROW(im::Scene::from_file("/nonexistent/scene.json"), im::InputError);
  EXPECT_THROW(im::render(im::Scene{}), im::InputError) << "an empty object is an error, not a crash";
  EXPECT_THROW(im::draw(im::analyze(im::render(im::Scene::from_json(kSmallScene))), R"({"marks": "crayon"})"), im::InputError);
  im::set_memory_budget(std::uint64_t{64} << 20);
  EXPECT_THROW(im::render(im::Scene::from_json(kSmallScene).with_resolution(4096, 4096)), im::BudgetError);
  im::set_memory_budget(std::uint64_t{4} << 30);
}

TEST(PublicApi, ASceneFromStructsIsTheSceneOfItsJson) {
  im::SceneSpec spec;
  spec.camera.width = spec.camera.height = 64;
  spec.material.preset = "";
  spec.material.rho_d = std::array<double, 3>{0.2, 0.2, 0.2};
  spec.material.lobes = {im::LobeSpec{-1, 1, 80, 0.4}};
  spec.lights = {im::LightSpec{im::LightSpec::Type::directional, "", {0.3, 0.5, 1}, {}, 2.0}};
  const im::GBuffer from_spec = im::render(im::Scene::from_spec(spec));
  const im::GBuffer from_json = im::render(im::Scene::from_json(R"({"camera": {"resolution": [64, 64]}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.2, 0.2, 0.2],
                            "lobes": [{"cxy": -1, "cz": 1, "n": 80, "rho_s": 0.4}]}},
      "lights": [{"type": "directional", "to_light": [0.3, 0.5, 1], "irradiance": 2}]})"));
  ASSERT_EQ(from_json.names().size(), 10u);
  EXPECT_LT(from_spec.map("tone").at(32, 32), 1.0f) << "the sphere is there";
  for (const std::string& name : from_json.names()) {
    const im::Image a = from_spec.map(name), b = from_json.map(name);
    ASSERT_EQ(a.width(), b.width());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<std::size_t>(a.width()) * a.height() * a.channels()), 0) << name;
  }
}

TEST(PublicApi, DrawingsFollowTheStyleAndTheSeed) {
  const im::Abstraction a = im::analyze(im::render(im::Scene::from_json(kSmallScene).with_resolution(160, 160)));
  const im::Drawing stipples = im::draw(a, "", 3), again = im::draw(a, "", 3), other = im::draw(a, "", 4);
  EXPECT_EQ(stipples.svg(), again.svg());
  EXPECT_NE(stipples.svg(), other.svg());
  std::size_t dots = 0, strokes = 0;
  for (const auto& layer : stipples.layers()) dots += layer.dots.size();
  EXPECT_GT(dots, 100u);
  const im::Drawing hatch = im::draw(a, R"({"marks": "hatch"})");
  for (const auto& layer : hatch.layers())
    if (layer.id == "tone") strokes += layer.strokes.size();
  EXPECT_GT(strokes, 10u);
  EXPECT_NE(hatch.style_json().find("\"hatch\""), std::string::npos);
  EXPECT_NE(hatch.stats_json().find("tone_marks"), std::string::npos);
  testing::TempDir dir;
  hatch.write_png(dir.file("hatch.png"));
  hatch.write_pdf(dir.file("hatch.pdf"));
  std::ifstream png(dir.file("hatch.png"), std::ios::binary);
  char head[4] = {};
  png.read(head, 4);
  EXPECT_EQ(std::string(head + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(dir.file("hatch.pdf")), 1000u);
}

TEST(PublicApi, ObjectsMayBeUsedFromSeveralThreads) {
  const im::Scene scene = im::Scene::from_json(kSmallScene);
  std::vector<std::string> svgs(2);
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] { svgs[static_cast<std::size_t>(t)] = im::draw(im::analyze(im::render(scene)), "", 5).svg(); });
  for (auto& th : threads) th.join();
  EXPECT_EQ(svgs[0], svgs[1]);
  EXPECT_EQ(im::version(), INKMAT_VERSION);
  const auto names = im::material_names();
  EXPECT_NE(std::find(names.begin(), names.end(), "oak"), names.end());
}

}  // namespace
}  // namespace inkmat
