// Benchmarks of the render stage (issue: G-buffer + maps + photoreal of a 1024² sphere under an
// environment map in ≤ 0.5 s on the 2-core machine). Figures go to docs/BENCHMARKS.md.
#include <benchmark/benchmark.h>

#include <memory>

#include <inkmat/render/env_lighting.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

namespace {

inkmat::Scene sphere_scene(int resolution, const char* material) {
  const std::string text = R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [)" +
                           std::to_string(resolution) + "," + std::to_string(resolution) +
                           R"(]}, "object": {"sphere": {"center": [0,0,0], "radius": 1}}, "material": )" + material +
                           R"(, "lights": [{"type": "environment", "builtin": "sky"}], "render": {"supersample": 1}})";
  return inkmat::load_scene_json(text, "bench", "");
}

void run(benchmark::State& state, const char* material) {
  const inkmat::Scene scene = sphere_scene(static_cast<int>(state.range(0)), material);
  for (auto _ : state) {
    inkmat::GBuffer g = inkmat::render_gbuffer(scene);
    benchmark::DoNotOptimize(g.tone.data().data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0) * state.range(0));
}

// The default scene's material: glossy (n = 180, sharp path) with an fBm normal map.
void BM_RenderSphere_GlossyBumps(benchmark::State& state) { run(state, R"({"preset": "glossy-bumps"})"); }
// A wide lobe (n = 20): the per-normal table path.
void BM_RenderSphere_WideLobe(benchmark::State& state) {
  run(state, R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.4, "lobes": [{"cxy": -1, "cz": 1, "n": 20, "rho_s": 0.3}]},
                 "normal_map": {"procedural": "fbm", "size": 1024, "amplitude": 24}})");
}
// A sharp lobe (n = 1000).
void BM_RenderSphere_SharpLobe(benchmark::State& state) {
  run(state, R"({"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.2, "lobes": [{"cxy": -1, "cz": 1, "n": 1000, "rho_s": 0.6}]},
                 "normal_map": {"procedural": "fbm", "size": 1024, "amplitude": 24}})");
}

// The lighting's precomputation alone for one sharp lobe under the sky (the moment map, the
// sky's spikes splatted into it, the irradiance table): no cache in this process.
void BM_SharpLobePreconvolution(benchmark::State& state) {
  inkmat::LafortuneParams p;
  p.form = inkmat::LafortuneForm::ngan;
  p.rho_d = {0.2, 0.2, 0.2};
  inkmat::LafortuneLobeParams l;
  l.cxy = {-1, -1, -1};
  l.cz = {1, 1, 1};
  l.n = static_cast<double>(state.range(0));
  l.rho_s = {0.6, 0.6, 0.6};
  p.lobes.push_back(l);
  const inkmat::LafortuneBrdf brdf(p);
  const auto sky = std::make_shared<inkmat::EnvironmentMap>(inkmat::make_sky_image(), inkmat::EnvMapping::latlong);
  for (auto _ : state) {
    const inkmat::EnvironmentIntegrator integrator(sky, brdf, inkmat::Vec3{0, 0, 1}, inkmat::Vec3{1, 0, 0}, inkmat::Vec3{0, 1, 0});
    benchmark::DoNotOptimize(integrator.lobe_radiance({0, 0, 1}, {0, 0, 1}));
  }
}

}  // namespace

BENCHMARK(BM_SharpLobePreconvolution)->Arg(1000)->Arg(6600)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderSphere_GlossyBumps)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderSphere_WideLobe)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderSphere_SharpLobe)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
