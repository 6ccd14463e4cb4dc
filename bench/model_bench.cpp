// Benchmarks of real models (issue 13): loading a 1-million-triangle model, drawing it at
// 1024² end to end, loading a scene of built-in presets, and a perspective camera against an
// orthographic one for a wide and a sharp lobe. Figures go to docs/BENCHMARKS.md.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include <inkmat/pipeline/pipeline.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/mesh.h>
#include <inkmat/scene/scene.h>

namespace {

/// A UV sphere of 1000 x 500 quads (1 million triangles) with normals and UVs, as an OBJ of
/// about 100 MB, written once per process into the temporary folder.
const std::string& million_triangle_obj() {
  static const std::string path = [] {
    const std::string p = (std::filesystem::temp_directory_path() / "inkmat-bench-sphere-1m.obj").string();
    std::FILE* f = std::fopen(p.c_str(), "w");
    const int nu = 1000, nv = 500;
    for (int pass = 0; pass < 3; ++pass)
      for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
          const double th = M_PI * j / nv, ph = 2 * M_PI * i / nu;
          const double x = std::sin(th) * std::cos(ph), y = std::cos(th), z = std::sin(th) * std::sin(ph);
          if (pass == 0) std::fprintf(f, "v %.6f %.6f %.6f\n", x, y, z);
          if (pass == 1) std::fprintf(f, "vt %.6f %.6f\n", 1.0 * i / nu, 1 - 1.0 * j / nv);
          if (pass == 2) std::fprintf(f, "vn %.6f %.6f %.6f\n", x, y, z);
        }
    const int w = nu + 1;
    for (int j = 0; j < nv; ++j)
      for (int i = 0; i < nu; ++i) {
        const int a = j * w + i + 1, b = a + 1, c = a + w, d = c + 1;
        std::fprintf(f, "f %d/%d/%d %d/%d/%d %d/%d/%d\nf %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, c, c, c, d, d, d, a, a, a, d,
                     d, d, b, b, b);
      }
    std::fclose(f);
    return p;
  }();
  return path;
}

void BM_LoadMesh_ObjMillionTriangles(benchmark::State& state) {
  const std::string& path = million_triangle_obj();
  for (auto _ : state) {
    const inkmat::TriangleMesh m = inkmat::load_mesh(path);
    benchmark::DoNotOptimize(m.positions.data());
  }
}

// The whole pipeline, scene load included, stippled, at 1024²: the issue's "a 1-million-
// triangle mesh draws at 1024² in <= 3 s end to end".
void BM_Pipeline_MillionTriangles1024(benchmark::State& state) {
  const std::string text = R"({"camera": {"frame": "auto", "resolution": [1024, 1024]}, "object": {"mesh": ")" +
                           million_triangle_obj() + R"("}, "material": {"preset": "smooth-plastic"},
                           "lights": [{"type": "environment", "builtin": "sky"}]})";
  for (auto _ : state) {
    const inkmat::Scene scene = inkmat::load_scene_json(text, "bench", "");
    const inkmat::PipelineResult r = inkmat::run_pipeline(scene);
    benchmark::DoNotOptimize(r.drawings.data());
  }
}

// Loading a scene of built-in presets (the issue: <= 0.15 s): oak's grain maps under a
// directional light, and the same under the built-in sky.
void load_scene(benchmark::State& state, const char* lights) {
  const std::string text = R"({"camera": {}, "object": {"sphere": {}}, "material": {"preset": "oak"}, "lights": [)" +
                           std::string(lights) + "]}";
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::load_scene_json(text, "bench", "").material.normal_map);
}
void BM_LoadScene_OakPreset(benchmark::State& state) { load_scene(state, R"({"type": "directional", "to_light": [0, 0, 1]})"); }
void BM_LoadScene_OakPresetUnderSky(benchmark::State& state) { load_scene(state, R"({"type": "environment", "builtin": "sky"})"); }

// Perspective against orthographic, 768², for a lobe of exponent range(0).
void render_camera(benchmark::State& state, bool perspective) {
  const std::string camera = perspective ? R"({"projection": "perspective", "fov_deg": 30, "eye": [0, 0, 4.6])"
                                         : R"({"projection": "orthographic", "extent": 2.4)";
  const std::string text = R"({"camera": )" + camera + R"(, "resolution": [768, 768]}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.3, "lobes": [{"cxy": -1, "cz": 1, "n": )" +
                           std::to_string(state.range(0)) + R"(, "rho_s": 0.3}]}},
      "lights": [{"type": "environment", "builtin": "sky"}]})";
  const inkmat::Scene scene = inkmat::load_scene_json(text, "bench", "");
  for (auto _ : state) {
    inkmat::GBuffer g = inkmat::render_gbuffer(scene);
    benchmark::DoNotOptimize(g.tone.data().data());
  }
}
void BM_Render768_Orthographic(benchmark::State& state) { render_camera(state, false); }
void BM_Render768_Perspective(benchmark::State& state) { render_camera(state, true); }

}  // namespace

BENCHMARK(BM_LoadMesh_ObjMillionTriangles)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_Pipeline_MillionTriangles1024)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_LoadScene_OakPreset)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LoadScene_OakPresetUnderSky)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render768_Orthographic)->Arg(2)->Arg(20)->Arg(60)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Render768_Perspective)->Arg(2)->Arg(20)->Arg(60)->Arg(200)->Unit(benchmark::kMillisecond)->UseRealTime();
