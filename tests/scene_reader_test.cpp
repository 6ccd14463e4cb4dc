// Scene reader: valid scenes parse into exactly the values they state, defaults fill what is
// absent, named files resolve relative to the scene file, presets merge with overrides, and
// normal-map conventions decode as documented. Bad scenes are in bad_scene_test.cpp.
#include <cmath>
#include <filesystem>
#include <string>
#include <variant>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/material/presets.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::write_text;

void expect_vec3(const Vec3& got, const Vec3& want, double tol = 1e-12) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

std::string normal_path(const fs::path& p) { return p.lexically_normal().string(); }

// A small RGB PNG whose pixels are all different, for normal and diffuse maps.
Image test_pattern(int w, int h) {
  Image img = Image::rgb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.set_rgb(x, y, {0.2 + 0.15 * x, 0.9 - 0.2 * y, 0.6 + 0.05 * (x + y)});
  return img;
}

// What the reader should make of an 8-bit PNG normal-map pixel (OpenGL convention).
Vec3 expected_normal(const Vec3& stored, double strength, bool directx) {
  auto q = [](double v) { return std::lround(v * 255.0) / 255.0; };  // 8-bit quantisation
  Vec3 v{q(stored.x) * 2 - 1, q(stored.y) * 2 - 1, q(stored.z) * 2 - 1};
  if (directx) v.y = -v.y;
  v.x *= strength;
  v.y *= strength;
  v.z = std::max(v.z, 1e-3);
  return normalize(v);
}

Vec3 normal_at(const Image& n, int x, int y) { return {n.at(x, y, 0), n.at(x, y, 1), n.at(x, y, 2)}; }

const char* const kMinimalScene = R"({
  "camera": {},
  "object": {"sphere": {}},
  "material": {"brdf": {"model": "lafortune", "form": "ngan"}},
  "lights": [{"type": "directional", "to_light": [0, 0, 1]}]
})";

TEST(SceneReader, FullOrthographicClassicSceneSetsEveryField) {
  TempDir dir;
  fs::create_directories(dir.path() / "maps");
  const Image pattern = test_pattern(4, 3);
  write_png(pattern, dir.file("maps/normals.png"));
  write_png(pattern, dir.file("maps/albedo.png"));
  const std::string path = dir.file("full.json");
  write_text(path, R"({
    "camera": {"projection": "orthographic", "extent": 3.5, "eye": [1, 2, 6], "target": [0, 0.5, 0],
               "up": [0, 1, 0], "resolution": [64, 48]},
    "object": {"sphere": {"center": [0, 0.5, 0], "radius": 1.25}},
    "material": {
      "brdf": {"model": "lafortune", "form": "classic", "rho_d": [0.2, 0.3, 0.4],
               "lobes": [{"cxy": [-0.9, -0.8, -0.7], "cz": [0.6, 0.5, 0.4], "n": 12},
                         {"cxy": 0.3, "cz": 0.2, "n": 3}]},
      "normal_map": "maps/normals.png",
      "normal_map_convention": "opengl",
      "normal_strength": 0.5,
      "diffuse_map": "maps/albedo.png",
      "uv_scale": [3, 2]
    },
    "lights": [
      {"type": "directional", "to_light": [0, 0, 2], "irradiance": [1, 2, 3]},
      {"type": "point", "position": [1, 2, 3], "intensity": 5},
      {"type": "environment", "builtin": "sky", "to_sun": [0, 1, 0], "mapping": "latlong",
       "rotation_deg": 90, "intensity": 0.5}
    ],
    "render": {"exposure": 1.5, "supersample": 3},
    "style": {"pen": "fine", "density": [1, 2]},
    "seed": 42
  })");

  const Scene s = load_scene(path);
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(fs::path(s.base_dir), dir.path());

  EXPECT_EQ(s.camera.projection, Camera::Projection::orthographic);
  EXPECT_DOUBLE_EQ(s.camera.extent, 3.5);
  expect_vec3(s.camera.eye, {1, 2, 6});
  expect_vec3(s.camera.target, {0, 0.5, 0});
  expect_vec3(s.camera.up, {0, 1, 0});
  EXPECT_EQ(s.camera.width, 64);
  EXPECT_EQ(s.camera.height, 48);

  ASSERT_TRUE(std::holds_alternative<Sphere>(s.object.shape));
  const Sphere& sphere = std::get<Sphere>(s.object.shape);
  expect_vec3(sphere.center, {0, 0.5, 0});
  EXPECT_DOUBLE_EQ(sphere.radius, 1.25);

  const Material& m = s.material;
  EXPECT_EQ(m.preset, "");
  const LafortuneParams& p = m.brdf.params();
  EXPECT_EQ(p.form, LafortuneForm::classic);
  expect_vec3(p.rho_d, {0.2, 0.3, 0.4});
  ASSERT_EQ(p.lobes.size(), 2u);
  expect_vec3(p.lobes[0].cxy, {-0.9, -0.8, -0.7});
  expect_vec3(p.lobes[0].cz, {0.6, 0.5, 0.4});
  EXPECT_DOUBLE_EQ(p.lobes[0].n, 12);
  expect_vec3(p.lobes[1].cxy, {0.3, 0.3, 0.3});
  expect_vec3(p.lobes[1].cz, {0.2, 0.2, 0.2});
  EXPECT_DOUBLE_EQ(p.lobes[1].n, 3);
  EXPECT_TRUE(m.brdf.has_lobes());

  EXPECT_EQ(m.normal_map_source, normal_path(dir.path() / "maps/normals.png"));
  EXPECT_EQ(m.normal_map_convention, "opengl");
  EXPECT_DOUBLE_EQ(m.normal_strength, 0.5);
  ASSERT_TRUE(m.normal_map.has_value());
  ASSERT_EQ(m.normal_map->width(), 4);
  ASSERT_EQ(m.normal_map->height(), 3);
  ASSERT_EQ(m.normal_map->channels(), 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) expect_vec3(normal_at(*m.normal_map, x, y), expected_normal(pattern.rgb_at(x, y), 0.5, false), 1e-6);

  EXPECT_EQ(m.diffuse_map_source, normal_path(dir.path() / "maps/albedo.png"));
  ASSERT_TRUE(m.diffuse_map.has_value());
  ASSERT_EQ(m.diffuse_map->width(), 4);
  // A diffuse PNG holds sRGB values: the reader decodes them to linear.
  const double stored = std::lround(static_cast<double>(pattern.at(2, 1, 1)) * 255.0) / 255.0;
  EXPECT_NEAR(m.diffuse_map->at(2, 1, 1), srgb_to_linear(stored), 1e-6);
  EXPECT_DOUBLE_EQ(m.uv_scale_u, 3);
  EXPECT_DOUBLE_EQ(m.uv_scale_v, 2);

  ASSERT_EQ(s.lights.size(), 3u);
  ASSERT_TRUE(std::holds_alternative<DirectionalLight>(s.lights[0]));
  const auto& d = std::get<DirectionalLight>(s.lights[0]);
  expect_vec3(d.to_light, {0, 0, 1});  // normalised
  expect_vec3(d.irradiance, {1, 2, 3});
  ASSERT_TRUE(std::holds_alternative<PointLight>(s.lights[1]));
  const auto& pl = std::get<PointLight>(s.lights[1]);
  expect_vec3(pl.position, {1, 2, 3});
  expect_vec3(pl.intensity, {5, 5, 5});
  ASSERT_TRUE(std::holds_alternative<EnvironmentLight>(s.lights[2]));
  const auto& env = std::get<EnvironmentLight>(s.lights[2]);
  EXPECT_EQ(env.source, "builtin:sky");
  ASSERT_NE(env.map, nullptr);
  EXPECT_DOUBLE_EQ(env.map->rotation_deg(), 90);
  EXPECT_GT(env.map->levels(), 1);
  // intensity 0.5 halves the built-in sky (with the sun moved overhead).
  SkyParams sky;
  sky.to_sun = {0, 1, 0};
  const EnvironmentMap full(make_sky_image(sky), EnvMapping::latlong, 90, 1.0);
  EXPECT_NEAR(env.map->mean_luminance(), 0.5 * full.mean_luminance(), 1e-6 * full.mean_luminance());

  ASSERT_TRUE(s.render.exposure.has_value());
  EXPECT_DOUBLE_EQ(*s.render.exposure, 1.5);
  EXPECT_EQ(s.render.supersample, 3);
  EXPECT_EQ(s.style, nlohmann::json::parse(R"({"pen": "fine", "density": [1, 2]})"));
  EXPECT_EQ(s.seed, 42u);
}

TEST(SceneReader, FullPerspectiveNganSceneWithProceduralMaps) {
  const Scene s = load_scene_json(R"({
    "camera": {"projection": "perspective", "fov_deg": 45, "eye": [0, 3, 4], "target": [0, 0, 0],
               "up": [0, 0, -1], "resolution": [32, 16]},
    "object": {"sphere": {"center": [0, 0, 0], "radius": 2}},
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.25,
               "lobes": [{"cxy": -1, "cz": 0.9, "n": 50, "rho_s": [0.1, 0.2, 0.3]}]},
      "normal_map": {"procedural": "fbm", "size": 32, "frequency": 4, "octaves": 2, "gain": 0.6,
                     "amplitude": 4, "seed": 5},
      "normal_map_convention": "directx",
      "normal_strength": 2,
      "diffuse_map": {"procedural": "bumps", "size": 16, "count": 5, "radius_px": 3, "seed": 3,
                      "low": [0.1, 0.2, 0.3], "high": 0.8},
      "uv_scale": 2.5
    },
    "lights": [{"type": "environment", "builtin": "sky"}],
    "render": {"exposure": "auto", "supersample": 16},
    "style": {},
    "seed": 18446744073709551615
  })", "inline.json", "/nowhere");
  EXPECT_EQ(s.file, "inline.json");
  EXPECT_EQ(s.base_dir, "/nowhere");
  EXPECT_EQ(s.camera.projection, Camera::Projection::perspective);
  EXPECT_DOUBLE_EQ(s.camera.fov_deg, 45);
  expect_vec3(s.camera.eye, {0, 3, 4});
  expect_vec3(s.camera.up, {0, 0, -1});
  EXPECT_EQ(s.camera.width, 32);
  EXPECT_EQ(s.camera.height, 16);
  EXPECT_DOUBLE_EQ(std::get<Sphere>(s.object.shape).radius, 2);

  const LafortuneParams& p = s.material.brdf.params();
  EXPECT_EQ(p.form, LafortuneForm::ngan);
  expect_vec3(p.rho_d, {0.25, 0.25, 0.25});
  ASSERT_EQ(p.lobes.size(), 1u);
  expect_vec3(p.lobes[0].cxy, {-1, -1, -1});
  expect_vec3(p.lobes[0].cz, {0.9, 0.9, 0.9});
  EXPECT_DOUBLE_EQ(p.lobes[0].n, 50);
  expect_vec3(p.lobes[0].rho_s, {0.1, 0.2, 0.3});

  const Material& m = s.material;
  EXPECT_EQ(m.normal_map_source, "procedural:fbm");
  EXPECT_EQ(m.normal_map_convention, "directx");
  EXPECT_DOUBLE_EQ(m.normal_strength, 2);
  ASSERT_TRUE(m.normal_map.has_value());
  EXPECT_EQ(m.normal_map->width(), 32);
  EXPECT_EQ(m.normal_map->height(), 32);
  EXPECT_EQ(m.diffuse_map_source, "procedural:bumps");
  ASSERT_TRUE(m.diffuse_map.has_value());
  EXPECT_EQ(m.diffuse_map->width(), 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) {
      // Between "low" and "high" per channel.
      EXPECT_GE(m.diffuse_map->at(x, y, 0), 0.1f - 1e-6f);
      EXPECT_LE(m.diffuse_map->at(x, y, 0), 0.8f + 1e-6f);
      EXPECT_GE(m.diffuse_map->at(x, y, 2), 0.3f - 1e-6f);
    }
  EXPECT_DOUBLE_EQ(m.uv_scale_u, 2.5);
  EXPECT_DOUBLE_EQ(m.uv_scale_v, 2.5);

  ASSERT_EQ(s.lights.size(), 1u);
  EXPECT_EQ(std::get<EnvironmentLight>(s.lights[0]).source, "builtin:sky");
  EXPECT_FALSE(s.render.exposure.has_value());
  EXPECT_EQ(s.render.supersample, 16);
  EXPECT_EQ(s.style, nlohmann::json::object());
  EXPECT_EQ(s.seed, 18446744073709551615ull);
}

TEST(SceneReader, ProceduralNormalMapKinds) {
  for (const char* kind : {"fbm", "bumps", "flat"}) {
    SCOPED_TRACE(kind);
    const std::string text = std::string(R"({
      "camera": {}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan"},
                   "normal_map": {"procedural": ")") + kind + R"(", "size": 24}},
      "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})";
    const Scene s = load_scene_json(text, "proc.json", "");
    const Material& m = s.material;
    EXPECT_EQ(m.normal_map_source, std::string("procedural:") + kind);
    ASSERT_TRUE(m.normal_map.has_value());
    ASSERT_EQ(m.normal_map->width(), 24);
    ASSERT_EQ(m.normal_map->height(), 24);
    ASSERT_EQ(m.normal_map->channels(), 3);
    double max_tilt = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        const Vec3 n = normal_at(*m.normal_map, x, y);
        EXPECT_NEAR(length(n), 1.0, 1e-5);
        EXPECT_GT(n.z, 0);
        max_tilt = std::max(max_tilt, std::hypot(n.x, n.y));
      }
    if (std::string(kind) == "flat") EXPECT_LT(max_tilt, 1e-6);
    else EXPECT_GT(max_tilt, 0.01);
  }
}

TEST(SceneReader, DefaultsWhenOptionalFieldsAreAbsent) {
  const Scene s = load_scene_json(kMinimalScene, "minimal.json", "");
  const Camera def;
  EXPECT_EQ(s.camera.projection, Camera::Projection::orthographic);
  EXPECT_DOUBLE_EQ(s.camera.extent, def.extent);
  EXPECT_DOUBLE_EQ(s.camera.fov_deg, def.fov_deg);
  expect_vec3(s.camera.eye, def.eye);
  expect_vec3(s.camera.target, def.target);
  expect_vec3(s.camera.up, def.up);
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.camera.height, 512);
  const Sphere& sphere = std::get<Sphere>(s.object.shape);
  expect_vec3(sphere.center, {0, 0, 0});
  EXPECT_DOUBLE_EQ(sphere.radius, 1);
  EXPECT_EQ(s.material.preset, "");
  EXPECT_TRUE(s.material.brdf.params().lobes.empty());
  expect_vec3(s.material.brdf.params().rho_d, {0, 0, 0});
  EXPECT_FALSE(s.material.normal_map.has_value());
  EXPECT_EQ(s.material.normal_map_source, "");
  EXPECT_FALSE(s.material.diffuse_map.has_value());
  EXPECT_EQ(s.material.normal_map_convention, "opengl");
  EXPECT_DOUBLE_EQ(s.material.normal_strength, 1);
  EXPECT_DOUBLE_EQ(s.material.uv_scale_u, 1);
  EXPECT_DOUBLE_EQ(s.material.uv_scale_v, 1);
  ASSERT_EQ(s.lights.size(), 1u);
  expect_vec3(std::get<DirectionalLight>(s.lights[0]).irradiance, {1, 1, 1});
  EXPECT_FALSE(s.render.exposure.has_value());
  EXPECT_EQ(s.render.supersample, 1);
  EXPECT_EQ(s.style, nlohmann::json::object());
  EXPECT_EQ(s.seed, 1u);

  // Defaults of a point light and a perspective camera too.
  const Scene p = load_scene_json(R"({
    "camera": {"projection": "perspective"}, "object": {"sphere": {"radius": 0.5}},
    "material": {"brdf": {"model": "lafortune", "form": "classic", "lobes": [{"cxy": -1, "cz": 1, "n": 4}]}},
    "lights": [{"type": "point", "position": [0, 4, 0]}],
    "render": {}})", "p.json", "");
  EXPECT_EQ(p.camera.projection, Camera::Projection::perspective);
  EXPECT_DOUBLE_EQ(p.camera.fov_deg, 30);
  expect_vec3(std::get<PointLight>(p.lights[0]).intensity, {1, 1, 1});
  expect_vec3(std::get<Sphere>(p.object.shape).center, {0, 0, 0});
  EXPECT_FALSE(p.render.exposure.has_value());
  EXPECT_EQ(p.render.supersample, 1);
}

TEST(SceneReader, PathsResolveRelativeToTheSceneFile) {
  TempDir dir;
  fs::create_directories(dir.path() / "scenes/maps");
  fs::create_directories(dir.path() / "env");
  write_png(test_pattern(3, 2), dir.file("scenes/maps/n.png"));
  write_exr(Image::rgb(32, 16, 0.25f), dir.file("env/const.exr"));
  const std::string path = dir.file("scenes/s.json");
  write_text(path, R"({
    "camera": {}, "object": {"sphere": {}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan"}, "normal_map": "maps/n.png",
                 "diffuse_map": "./maps/../maps/n.png"},
    "lights": [{"type": "environment", "file": "../env/const.exr", "intensity": 2}]})");
  const Scene s = load_scene(path);
  EXPECT_EQ(s.material.normal_map_source, normal_path(dir.path() / "scenes/maps/n.png"));
  EXPECT_EQ(s.material.diffuse_map_source, normal_path(dir.path() / "scenes/maps/n.png"));
  ASSERT_TRUE(s.material.normal_map.has_value());
  EXPECT_EQ(s.material.normal_map->width(), 3);
  const auto& env = std::get<EnvironmentLight>(s.lights[0]);
  EXPECT_EQ(env.source, normal_path(dir.path() / "env/const.exr"));
  ASSERT_NE(env.map, nullptr);
  EXPECT_EQ(env.map->level(0).width(), 32);
  expect_vec3(env.map->radiance(normalize(Vec3{0.3, 0.5, -0.2})), {0.5, 0.5, 0.5}, 1e-6);

  // The same scene text read from a different folder fails: the paths are not relative to
  // the working directory but to the scene file.
  const std::string elsewhere = dir.file("s2.json");
  write_text(elsewhere, testing::read_text(path));
  EXPECT_THROW(load_scene(elsewhere), InputError);
}

TEST(SceneReader, EnvironmentFileByAbsolutePath) {
  INKMAT_REQUIRE_SHARED(hdr, "envmaps/probulator_grace.hdr");
  const std::string absolute = fs::absolute(hdr).lexically_normal().string();
  nlohmann::json j = nlohmann::json::parse(kMinimalScene);
  j["lights"] = nlohmann::json::array({{{"type", "environment"}, {"file", absolute}, {"rotation_deg", -30}}});
  TempDir dir;
  const std::string path = dir.file("env.json");
  write_text(path, j.dump());
  const Scene s = load_scene(path);
  const auto& env = std::get<EnvironmentLight>(s.lights.at(0));
  EXPECT_EQ(env.source, absolute);
  ASSERT_NE(env.map, nullptr);
  EXPECT_EQ(env.map->level(0).width(), 256);
  EXPECT_EQ(env.map->level(0).height(), 128);
  EXPECT_DOUBLE_EQ(env.map->rotation_deg(), -30);
  EXPECT_GT(env.map->mean_luminance(), 0);
}

TEST(SceneReader, PresetGlossyBumpsLoads) {
  const Scene s = load_scene_json(R"({
    "camera": {}, "object": {"sphere": {}}, "material": {"preset": "glossy-bumps"},
    "lights": [{"type": "environment", "builtin": "sky"}]})", "preset.json", "");
  const Material& m = s.material;
  EXPECT_EQ(m.preset, "glossy-bumps");
  const LafortuneParams& p = m.brdf.params();
  EXPECT_EQ(p.form, LafortuneForm::ngan);
  expect_vec3(p.rho_d, {0.45, 0.45, 0.47});
  ASSERT_EQ(p.lobes.size(), 1u);
  EXPECT_DOUBLE_EQ(p.lobes[0].n, 180);
  expect_vec3(p.lobes[0].rho_s, {0.12, 0.12, 0.12});
  EXPECT_EQ(m.normal_map_source, "procedural:fbm");
  ASSERT_TRUE(m.normal_map.has_value());
  EXPECT_EQ(m.normal_map->width(), 512);
  EXPECT_DOUBLE_EQ(m.normal_strength, 1);
  EXPECT_DOUBLE_EQ(m.uv_scale_u, 4);
  EXPECT_DOUBLE_EQ(m.uv_scale_v, 2);
  ASSERT_NE(find_material_preset("glossy-bumps"), nullptr);
  ASSERT_NE(find_material_preset("lambert-white"), nullptr);
}

TEST(SceneReader, PresetOverrideChangesOneFieldAndKeepsTheRest) {
  auto scene_with = [](const std::string& material) {
    return load_scene_json(R"({"camera": {}, "object": {"sphere": {}}, "material": )" + material +
                               R"(, "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})",
                           "override.json", "");
  };
  const Scene base = scene_with(R"({"preset": "glossy-bumps"})");
  const Scene over = scene_with(R"({"preset": "glossy-bumps", "normal_strength": 0.25})");
  const Material &a = base.material, &b = over.material;
  EXPECT_EQ(b.preset, "glossy-bumps");
  EXPECT_DOUBLE_EQ(b.normal_strength, 0.25);
  EXPECT_EQ(b.normal_map_source, a.normal_map_source);
  EXPECT_DOUBLE_EQ(b.uv_scale_u, a.uv_scale_u);
  EXPECT_DOUBLE_EQ(b.uv_scale_v, a.uv_scale_v);
  expect_vec3(b.brdf.params().rho_d, a.brdf.params().rho_d);
  ASSERT_EQ(b.brdf.params().lobes.size(), 1u);
  EXPECT_DOUBLE_EQ(b.brdf.params().lobes[0].n, a.brdf.params().lobes[0].n);
  ASSERT_TRUE(b.normal_map.has_value());
  EXPECT_EQ(b.normal_map->width(), a.normal_map->width());
  // The strength is applied: the same map, flatter.
  double tilt_a = 0, tilt_b = 0;
  for (int y = 0; y < a.normal_map->height(); y += 7)
    for (int x = 0; x < a.normal_map->width(); x += 7) {
      tilt_a += std::hypot(static_cast<double>(a.normal_map->at(x, y, 0)), static_cast<double>(a.normal_map->at(x, y, 1)));
      tilt_b += std::hypot(static_cast<double>(b.normal_map->at(x, y, 0)), static_cast<double>(b.normal_map->at(x, y, 1)));
    }
  EXPECT_LT(tilt_b, 0.5 * tilt_a);

  // A nested override merges into the preset's object: rho_d changes, the lobes stay.
  const Scene nested = scene_with(R"({"preset": "glossy-bumps", "brdf": {"rho_d": 0.1}})");
  expect_vec3(nested.material.brdf.params().rho_d, {0.1, 0.1, 0.1});
  ASSERT_EQ(nested.material.brdf.params().lobes.size(), 1u);
  EXPECT_DOUBLE_EQ(nested.material.brdf.params().lobes[0].n, 180);
  EXPECT_EQ(nested.material.normal_map_source, "procedural:fbm");
}

TEST(SceneReader, DirectXConventionFlipsTheGreenChannel) {
  TempDir dir;
  const Image pattern = test_pattern(4, 3);
  write_png(pattern, dir.file("n.png"));
  auto load_with = [&](const std::string& convention) {
    const std::string path = dir.file(convention + ".json");
    write_text(path, R"({"camera": {}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan"}, "normal_map": "n.png",
                   "normal_map_convention": ")" + convention + R"("},
      "lights": [{"type": "directional", "to_light": [0, 0, 1]}]})");
    return load_scene(path);
  };
  const Scene gl = load_with("opengl"), dx = load_with("directx");
  ASSERT_TRUE(gl.material.normal_map.has_value());
  ASSERT_TRUE(dx.material.normal_map.has_value());
  EXPECT_EQ(dx.material.normal_map_convention, "directx");
  int nonzero_y = 0;
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      const Vec3 g = normal_at(*gl.material.normal_map, x, y), d = normal_at(*dx.material.normal_map, x, y);
      EXPECT_FLOAT_EQ(static_cast<float>(d.x), static_cast<float>(g.x));
      EXPECT_FLOAT_EQ(static_cast<float>(d.y), static_cast<float>(-g.y));
      EXPECT_FLOAT_EQ(static_cast<float>(d.z), static_cast<float>(g.z));
      expect_vec3(g, expected_normal(pattern.rgb_at(x, y), 1, false), 1e-6);
      expect_vec3(d, expected_normal(pattern.rgb_at(x, y), 1, true), 1e-6);
      if (std::abs(g.y) > 0.05) ++nonzero_y;
    }
  EXPECT_GT(nonzero_y, 6);  // the pattern really has a green tilt to flip
}

TEST(SceneReader, ExposureAndUvScaleForms) {
  auto with = [](const std::string& material_extra, const std::string& render) {
    return load_scene_json(R"({"camera": {}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan"})" + material_extra + R"(},
      "lights": [{"type": "directional", "to_light": [0, 0, 1]}], "render": )" + render + "}",
                           "forms.json", "");
  };
  const Scene a = with(R"(, "uv_scale": 3)", R"({"exposure": "auto"})");
  EXPECT_DOUBLE_EQ(a.material.uv_scale_u, 3);
  EXPECT_DOUBLE_EQ(a.material.uv_scale_v, 3);
  EXPECT_FALSE(a.render.exposure.has_value());
  const Scene b = with(R"(, "uv_scale": [0.5, 7])", R"({"exposure": 0.02})");
  EXPECT_DOUBLE_EQ(b.material.uv_scale_u, 0.5);
  EXPECT_DOUBLE_EQ(b.material.uv_scale_v, 7);
  ASSERT_TRUE(b.render.exposure.has_value());
  EXPECT_DOUBLE_EQ(*b.render.exposure, 0.02);
}

TEST(SceneReader, DefaultSceneLoads) {
  const Scene s = default_scene();
  EXPECT_EQ(s.file, "<built-in default scene>");
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.camera.height, 512);
  EXPECT_DOUBLE_EQ(s.camera.extent, 2.3);
  ASSERT_TRUE(std::holds_alternative<Sphere>(s.object.shape));
  EXPECT_EQ(s.material.preset, "glossy-bumps");
  EXPECT_TRUE(s.material.normal_map.has_value());
  ASSERT_EQ(s.lights.size(), 1u);
  ASSERT_TRUE(std::holds_alternative<EnvironmentLight>(s.lights[0]));
  EXPECT_EQ(std::get<EnvironmentLight>(s.lights[0]).source, "builtin:sky");
  EXPECT_FALSE(s.render.exposure.has_value());
  EXPECT_EQ(s.render.supersample, 2);
  EXPECT_EQ(s.seed, 1u);
  // Its JSON is a scene file like any other.
  TempDir dir;
  const std::string path = dir.file("default.json");
  write_text(path, default_scene_json());
  const Scene f = load_scene(path);
  EXPECT_EQ(f.camera.width, s.camera.width);
  EXPECT_EQ(f.material.preset, s.material.preset);
  EXPECT_EQ(*f.material.normal_map, *s.material.normal_map);
}

}  // namespace
}  // namespace inkmat
