// Benchmarks of the abstraction stage (issue: the whole analysis of a 1024² view with a 1024²
// normal map in ≤ 0.3 s on the 2-core machine), and of its measures one by one, so that a
// slow-down can be traced. The G-buffer is rendered once, outside the timed loop.
#include <memory>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/abstraction/analyze.h>
#include <inkmat/abstraction/gloss.h>
#include <inkmat/abstraction/texture.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

namespace {

// The default scene's material (glossy-bumps: ngan n = 180, fBm normal map) at a 1024² map.
inkmat::Scene analysis_scene(int view, int map) {
  const std::string text =
      R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [)" + std::to_string(view) + "," +
      std::to_string(view) + R"(]}, "object": {"sphere": {"center": [0,0,0], "radius": 1}},
         "material": {"preset": "glossy-bumps", "normal_map": {"procedural": "fbm", "size": )" +
      std::to_string(map) + R"(}}, "lights": [{"type": "environment", "builtin": "sky"}]})";
  return inkmat::load_scene_json(text, "bench", "");
}

struct Fixture {
  inkmat::Scene scene;
  inkmat::GBuffer gbuffer;
};
const Fixture& fixture(int view, int map) {
  static std::vector<std::pair<std::pair<int, int>, std::unique_ptr<Fixture>>> cache;
  for (const auto& [key, f] : cache)
    if (key == std::make_pair(view, map)) return *f;
  auto f = std::make_unique<Fixture>();
  f->scene = analysis_scene(view, map);
  f->gbuffer = inkmat::render_gbuffer(f->scene);
  cache.emplace_back(std::make_pair(view, map), std::move(f));
  return *cache.back().second;
}

void BM_Analysis_Whole(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    inkmat::Abstraction a = inkmat::compute_abstraction(f.scene, f.gbuffer);
    benchmark::DoNotOptimize(a.sharpness.sharpness);
  }
}

const inkmat::Image& normal_map(int map) { return *fixture(64, map).scene.material.normal_map; }

void BM_Analysis_Sharpness(benchmark::State& state) {
  const inkmat::Scene& scene = fixture(64, static_cast<int>(state.range(0))).scene;
  for (auto _ : state) {
    auto s = inkmat::specular_sharpness(scene.material.brdf, &*scene.material.normal_map);
    benchmark::DoNotOptimize(s.sharpness);
  }
}
// The sharpest MERL fit's exponent (~7700) needs band ~350: the worst case of the SH path.
void BM_Analysis_SharpnessSharpLobe(benchmark::State& state) {
  inkmat::LafortuneParams p;
  p.form = inkmat::LafortuneForm::ngan;
  p.rho_d = {0.05, 0.05, 0.05};
  p.lobes.push_back({{-1, -1, -1}, {1, 1, 1}, 7700, {0.5, 0.5, 0.5}});
  const inkmat::LafortuneBrdf brdf(p);
  const inkmat::Image& map = normal_map(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto s = inkmat::specular_sharpness(brdf, &map);
    benchmark::DoNotOptimize(s.sharpness);
  }
}
void BM_Analysis_Roughness(benchmark::State& state) {
  const inkmat::Image& map = normal_map(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::measure_roughness(map).omega_max);
}
void BM_Analysis_IntensityFromNormals(benchmark::State& state) {
  const inkmat::Image& map = normal_map(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::intensity_from_normals(map).data().data());
}
void BM_Analysis_Orientations(benchmark::State& state) {
  const inkmat::Image intensity = inkmat::intensity_from_normals(normal_map(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::measure_orientations(intensity).histogram.data());
}
void BM_Analysis_FeatureLines(benchmark::State& state) {
  const inkmat::Image intensity = inkmat::intensity_from_normals(normal_map(static_cast<int>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::extract_feature_lines(intensity).size());
}

}  // namespace

BENCHMARK(BM_Analysis_Whole)->Args({1024, 1024})->Args({512, 512})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_Sharpness)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_SharpnessSharpLobe)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_Roughness)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_IntensityFromNormals)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_Orientations)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Analysis_FeatureLines)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
