// The G-buffer renderer (paper §4.1) on analytic cases.
#include <algorithm>
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include <inkmat/core/image_io.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

std::string scene_text(const std::string& material, const std::string& lights, int res = 96,
                       const std::string& object = R"({"sphere": {"center": [0,0,0], "radius": 1}})",
                       const std::string& render = R"({"exposure": 1.0})") {
  return R"({"camera": {"projection": "orthographic", "extent": 2.2, "resolution": [)" + std::to_string(res) + "," +
         std::to_string(res) + R"(]}, "object": )" + object + R"(, "material": )" + material + R"(, "lights": )" + lights +
         R"(, "render": )" + render + "}";
}

const char* kLambert = R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.8, "lobes": []}})";
const char* kGlossy = R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.3,
                          "lobes": [{"cxy": -1, "cz": 1, "n": 60, "rho_s": 0.4}]}})";

TEST(Renderer, LambertSphereToneIsProportionalToCosine) {
  const Vec3 l = normalize(Vec3{0.3, 0.4, 0.866});
  const std::string lights = R"([{"type": "directional", "to_light": [0.3, 0.4, 0.866], "irradiance": 2.0}])";
  const Scene scene = load_scene_json(scene_text(kLambert, lights), "lambert.json", "");
  const GBuffer g = render_gbuffer(scene);
  const double k = 0.8 / kPi * 2.0;  // rho_d/pi * E, exposure 1
  int checked = 0;
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x) {
      if (g.mask.at(x, y) == 0) {
        EXPECT_EQ(g.tone.at(x, y), 1.0f) << "off the object the tone is white paper";
        continue;
      }
      const Vec3 n{g.normal_geometric.at(x, y, 0), g.normal_geometric.at(x, y, 1), g.normal_geometric.at(x, y, 2)};
      EXPECT_NEAR(g.tone.at(x, y), k * std::max(0.0, dot(n, l)), 1e-5);
      ++checked;
    }
  EXPECT_GT(checked, 5000);
}

TEST(Renderer, CameraSpaceNormalsPointTowardsTheCamera) {
  const std::string lights = R"([{"type": "directional", "to_light": [0, 0, 1]}])";
  const Scene scene = load_scene_json(scene_text(kLambert, lights, 101), "s.json", "");
  const GBuffer g = render_gbuffer(scene);
  EXPECT_NEAR(g.normal_geometric.at(50, 50, 2), 1.0, 1e-3);  // centre faces the camera (+z)
  EXPECT_GT(g.normal_geometric.at(95, 50, 0), 0.8);           // right edge: +x
  EXPECT_GT(g.normal_geometric.at(50, 5, 1), 0.8);            // top edge: +y (image rows grow downwards)
  EXPECT_EQ(g.mask.at(0, 0), 0.0f);
  EXPECT_EQ(g.mask.at(50, 50), 1.0f);
  // Depth grows away from the camera: the centre is nearer than a point near the rim.
  EXPECT_LT(g.depth.at(50, 50), g.depth.at(90, 50));
}

TEST(Renderer, FlatNormalMapGivesShadingEqualToGeometric) {
  const std::string material = R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.3,
      "lobes": [{"cxy": -1, "cz": 1, "n": 60, "rho_s": 0.4}]}, "normal_map": {"procedural": "flat", "size": 64}})";
  const std::string lights = R"([{"type": "directional", "to_light": [0.2, 0.3, 1]}, {"type": "environment", "builtin": "sky"}])";
  const GBuffer g = render_gbuffer(load_scene_json(scene_text(material, lights), "s.json", ""));
  double max_diff = 0, max_spec_diff = 0;
  for (std::size_t i = 0; i < g.mask.pixel_count(); ++i) {
    for (int c = 0; c < 3; ++c) max_diff = std::max(max_diff, static_cast<double>(std::abs(g.normal_shading.plane(c)[i] - g.normal_geometric.plane(c)[i])));
    max_spec_diff = std::max(max_spec_diff, static_cast<double>(std::abs(g.specular_textured.data()[i] - g.specular_untextured.data()[i])));
  }
  EXPECT_LT(max_diff, 1e-5);
  EXPECT_LT(max_spec_diff, 1e-5);
}

TEST(Renderer, DirectXConventionFlipsTheGreenTilt) {
  // A normal map tilted towards +green everywhere: with the OpenGL convention the shading
  // normal at the sphere's centre leans towards +v (up on screen); with DirectX, down.
  testing::TempDir dir;
  Image tilt = Image::rgb(8, 8);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) tilt.set_rgb(x, y, (normalize(Vec3{0, 0.5, 1}) + Vec3{1, 1, 1}) * 0.5);
  write_png(tilt, dir.file("tilt.png"), {16, false});
  const std::string lights = R"([{"type": "directional", "to_light": [0, 0, 1]}])";
  auto render_with = [&](const char* convention) {
    const std::string material = std::string(R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.5, "lobes": []},
        "normal_map": "tilt.png", "normal_map_convention": ")") + convention + "\"}";
    return render_gbuffer(load_scene_json(scene_text(material, lights, 65), dir.file("s.json"), dir.path().string()));
  };
  const GBuffer gl = render_with("opengl");
  const GBuffer dx = render_with("directx");
  const double gl_y = gl.normal_shading.at(32, 32, 1), dx_y = dx.normal_shading.at(32, 32, 1);
  EXPECT_GT(gl_y, 0.3);
  EXPECT_LT(dx_y, -0.3);
  EXPECT_NEAR(gl_y, -dx_y, 1e-3);
  EXPECT_NEAR(gl.normal_shading.at(32, 32, 0), dx.normal_shading.at(32, 32, 0), 1e-3);
}

TEST(Renderer, MeshSphereMatchesAnalyticSphere) {
  testing::TempDir dir;
  {
    std::ofstream obj(dir.file("ball.obj"));
    const int rings = 48, segments = 96;
    for (int i = 0; i <= rings; ++i)
      for (int j = 0; j < segments; ++j) {
        const double th = kPi * i / rings, ph = 2 * kPi * j / segments;
        obj << "v " << std::sin(th) * std::cos(ph) << " " << std::cos(th) << " " << std::sin(th) * std::sin(ph) << "\n";
      }
    for (int i = 0; i < rings; ++i)
      for (int j = 0; j < segments; ++j) {
        const int a = i * segments + j + 1, b = i * segments + (j + 1) % segments + 1;
        const int c = a + segments, d = b + segments;
        // Counter-clockwise seen from outside (OBJ's convention): the normals face outwards.
        obj << "f " << a << " " << b << " " << d << "\nf " << a << " " << d << " " << c << "\n";
      }
  }
  const std::string lights = R"([{"type": "directional", "to_light": [0.3, 0.4, 0.866]}])";
  const GBuffer mesh = render_gbuffer(load_scene_json(scene_text(kLambert, lights, 96, R"({"mesh": "ball.obj"})"),
                                                      dir.file("s.json"), dir.path().string()));
  const GBuffer sphere = render_gbuffer(load_scene_json(scene_text(kLambert, lights, 96), "s.json", ""));
  int both = 0, either = 0;
  double tone_err = 0;
  for (std::size_t i = 0; i < mesh.mask.pixel_count(); ++i) {
    const bool a = mesh.mask.data()[i] > 0, b = sphere.mask.data()[i] > 0;
    both += a && b;
    either += a || b;
    if (a && b) tone_err = std::max(tone_err, static_cast<double>(std::abs(mesh.tone.data()[i] - sphere.tone.data()[i])));
  }
  EXPECT_GT(static_cast<double>(both) / either, 0.98);
  EXPECT_LT(tone_err, 0.02);  // smooth normals of a 48x96 tessellation
}

TEST(Renderer, GlossyToneIncludesHighlightAndSpecularMapsAreLobesOnly) {
  const std::string lights = R"([{"type": "directional", "to_light": [0, 0, 1], "irradiance": 1.0}])";
  const GBuffer g = render_gbuffer(load_scene_json(scene_text(kGlossy, lights, 65), "s.json", ""));
  // At the centre the mirror direction points at the light: the lobe peaks there.
  const double centre = g.specular_untextured.at(32, 32), off = g.specular_untextured.at(50, 32);
  EXPECT_GT(centre, 10 * off);
  // tone = diffuse + lobes (no normal map, so textured == untextured)
  const double diffuse = 0.3 / kPi * 1.0;  // n·l = 1 at the centre
  EXPECT_NEAR(g.tone.at(32, 32), std::min(1.0, diffuse + centre), 1e-4);
  EXPECT_NEAR(g.specular_textured.at(32, 32), centre, 1e-6);
}

TEST(Renderer, AutomaticExposureAndDeterminism) {
  const std::string lights = R"([{"type": "environment", "builtin": "sky"}])";
  const std::string text = scene_text(kGlossy, lights, 64, R"({"sphere": {"center": [0,0,0], "radius": 1}})",
                                      R"({"exposure": "auto", "supersample": 2})");
  const Scene scene = load_scene_json(text, "s.json", "");
  const GBuffer a = render_gbuffer(scene);
  const GBuffer b = render_gbuffer(scene);
  EXPECT_EQ(a.photoreal, b.photoreal);
  EXPECT_GT(a.exposure, 0);
  // Under automatic exposure the tone map uses its range: some pixel is near white, none above 1.
  float hi = 0;
  for (std::size_t i = 0; i < a.tone.pixel_count(); ++i)
    if (a.mask.data()[i] > 0) hi = std::max(hi, a.tone.data()[i]);
  EXPECT_GT(hi, 0.75f);
  EXPECT_LE(hi, 1.0f);
}

TEST(Renderer, TheExposureAndTheMapsDoNotDependOnSupersampling) {
  // A mirror-like metal under the sky: its exposure comes from the photoreal percentile (little
  // diffuse light), so a supersampled photoreal luminance would move it.
  const std::string text = scene_text(R"({"preset": "polished-metal"})", R"([{"type": "environment", "builtin": "sky"}])",
                                      96, R"({"sphere": {"center": [0,0,0], "radius": 1}})", R"({"exposure": "auto", "supersample": 1})");
  const Scene scene = load_scene_json(text, "metal.json", "");
  const GBuffer one = render_gbuffer(scene);
  for (const int k : {2, 3}) {
    RenderOptions options;
    options.supersample = k;
    const GBuffer many = render_gbuffer(scene, options);
    EXPECT_EQ(many.exposure, one.exposure) << k;
    EXPECT_EQ(many.tone, one.tone) << k;
    EXPECT_EQ(many.specular_textured, one.specular_textured) << k;
    EXPECT_NE(many.photoreal, one.photoreal) << k << ": the photoreal image is supersampled";
  }
}

TEST(Renderer, TheDrawingsMapsAreThoseOfTheFullRenderBitForBit) {
  // A normal map (two normals to shade), supersampled photoreal and automatic exposure: the
  // maps the drawing reads, and the exposure, do not depend on which maps a render keeps.
  const std::string text = scene_text(R"({"preset": "leather"})", R"([{"type": "environment", "builtin": "sky"}])", 128,
                                      R"({"sphere": {"center": [0,0,0], "radius": 1}})", R"({"exposure": "auto", "supersample": 2})");
  const Scene scene = load_scene_json(text, "leather.json", "");
  const GBuffer full = render_gbuffer(scene);
  for (const GBufferMaps maps : {GBufferMaps::drawing, GBufferMaps::drawing_and_photoreal}) {
    RenderOptions options;
    options.maps = maps;
    const GBuffer lean = render_gbuffer(scene, options);
    EXPECT_EQ(lean.exposure, full.exposure);
    EXPECT_EQ(lean.mask, full.mask);
    EXPECT_EQ(lean.uv, full.uv);
    EXPECT_EQ(lean.normal_geometric, full.normal_geometric);
    EXPECT_EQ(lean.tone, full.tone);
    EXPECT_EQ(lean.specular_textured, full.specular_textured);
    EXPECT_EQ(lean.specular_untextured, full.specular_untextured);
    EXPECT_TRUE(lean.depth.empty() && lean.normal_shading.empty() && lean.material_id.empty()) << "one part: no ids";
    if (maps == GBufferMaps::drawing) EXPECT_TRUE(lean.photoreal.empty());
    else EXPECT_EQ(lean.photoreal, full.photoreal);
  }
}

TEST(Renderer, GBufferFilesHaveTheIssueNames) {
  testing::TempDir dir;
  const std::string lights = R"([{"type": "directional", "to_light": [0, 0, 1]}])";
  const GBuffer g = render_gbuffer(load_scene_json(scene_text(kGlossy, lights, 32), "s.json", ""));
  write_gbuffer(g, dir.file("out"));
  for (const char* name : {"mask", "depth", "uv", "normal_geometric", "normal_shading", "tone", "specular_textured",
                           "specular_untextured", "photoreal"}) {
    const Image raw = read_image(dir.file(std::string("out/") + name + ".exr"));
    EXPECT_EQ(raw.width(), 32) << name;
    // The PNG is the same view, and not blank: the sphere's buffers vary over the picture.
    const Image png = read_image(dir.file(std::string("out/") + name + ".png"));
    EXPECT_EQ(png.width(), raw.width()) << name;
    EXPECT_EQ(png.height(), raw.height()) << name;
    const auto [lo, hi] = std::minmax_element(png.data().begin(), png.data().end());
    EXPECT_GT(*hi - *lo, 0.1f) << name;
  }
  // The raw EXR round-trips the float buffer exactly.
  EXPECT_EQ(read_image(dir.file("out/tone.exr")).data(), g.tone.data());
}

}  // namespace
}  // namespace inkmat
