// Benchmarks of the ink engine (issue: `inkmat render` of the default scene at 1024² end to end
// in <= 2 s on the 2-core machine, peak memory <= 500 MB; the peak is printed by
// `inkmat render --timings`, which `make bench` runs after these). Figures go to
// docs/BENCHMARKS.md.
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/ink/engine.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

namespace {

inkmat::Scene default_scene_at(int size) {
  inkmat::Scene s = inkmat::default_scene();
  s.camera.width = s.camera.height = size;
  return s;
}

inkmat::InkStyle style_of(int marks) {
  inkmat::InkStyle s;
  s.marks = marks == 0 ? inkmat::InkStyle::Marks::stipple : inkmat::InkStyle::Marks::hatch;
  return s;
}

// What `inkmat render --default --resolution 1024 -o d.svg --png d.png` does, minus parsing
// the command line: run_pipeline (scene, G-buffer at one sample per pixel, abstraction,
// drawing), then SVG + PNG.
void BM_Render_DefaultScene_EndToEnd(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const inkmat::InkStyle style = style_of(static_cast<int>(state.range(1)));
  const std::string dir = (std::filesystem::temp_directory_path() / "inkmat_bench_render").string();
  std::filesystem::create_directories(dir);
  inkmat::PipelineOptions options;
  options.styles = {style};
  inkmat::InkStats stats;
  for (auto _ : state) {
    const inkmat::Scene scene = default_scene_at(size);
    const inkmat::PipelineResult run = inkmat::run_pipeline(scene, options);
    const inkmat::Drawing& d = run.drawings.front().drawing;
    inkmat::write_svg(d, style.page, dir + "/d.svg");
    inkmat::write_drawing_png(d, style.page, dir + "/d.png");
    stats = run.drawings.front().stats;
  }
  std::filesystem::remove_all(dir);
  state.counters["tone_marks"] = stats.tone_marks;
  state.counters["texture_marks"] = stats.texture_marks;
}

// The engine alone (§5) on the default scene's abstraction.
void BM_DrawInk_DefaultScene(benchmark::State& state) {
  const int size = static_cast<int>(state.range(0));
  const inkmat::InkStyle style = style_of(static_cast<int>(state.range(1)));
  const inkmat::Scene scene = default_scene_at(size);
  inkmat::PipelineOptions options;
  options.until = inkmat::PipelineStop::abstraction;
  const inkmat::Abstraction a = inkmat::run_pipeline(scene, options).abstraction;
  inkmat::InkStats stats;
  for (auto _ : state) {
    inkmat::Drawing d = inkmat::draw_ink(a, style, &stats);
    benchmark::DoNotOptimize(d.layers.data());
  }
  for (const auto& [stage, seconds] : stats.timings) state.counters[stage] = seconds * 1e3;
  state.counters["tone_marks"] = stats.tone_marks;
}

}  // namespace

// Second argument: 0 = stipples, 1 = hatching.
BENCHMARK(BM_Render_DefaultScene_EndToEnd)->Args({1024, 0})->Args({1024, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DrawInk_DefaultScene)->Args({1024, 0})->Args({1024, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
