// Benchmarks of the plotter output (issue 18: optimising and writing 30k stipples and 2k
// strokes in <= 0.3 s on the 2-core machine): plotting order, the plan in sheet millimetres, the
// report, G-code, HPGL and the SVG, written to files; on a synthetic drawing of that size and
// on the default scene's stipple and hatch drawings at 1024². Counters: pen-up travel of the
// engine's order over the plotted one, and the plot's estimated minutes.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include <inkmat/core/image_io.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/output/plot.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

namespace {

using inkmat::Drawing;

/// 30 000 dots (a jittered grid, denser to the right) and 2 000 short strokes in scrambled
/// order over a 1024² drawing.
Drawing synthetic_drawing() {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Drawing d;
  d.width = d.height = 1024;
  inkmat::DrawingLayer tone{"tone", {}, {}};
  while (tone.dots.size() < 30000) {
    const inkmat::Vec2 p{1024 * u(rng), 1024 * u(rng)};
    if (u(rng) < 0.2 + 0.8 * p.x / 1024) tone.dots.push_back(p);
  }
  inkmat::DrawingLayer texture{"texture", {}, {}};
  for (int i = 0; i < 2000; ++i) {
    const inkmat::Vec2 a{1024 * u(rng), 1024 * u(rng)};
    const double angle = 0.3 * u(rng);
    inkmat::Polyline line;
    for (int k = 0; k <= 10; ++k) line.points.push_back({a.x + 3.0 * k * std::cos(angle), a.y + 3.0 * k * std::sin(angle)});
    texture.strokes.push_back(std::move(line));
  }
  d.layers = {{"contour", {}, {}}, std::move(texture), std::move(tone), {"highlight", {}, {}}};
  return d;
}

/// The default scene's drawing at 1024² in the engine's own order.
Drawing default_drawing(inkmat::InkStyle::Marks marks) {
  inkmat::Scene scene = inkmat::default_scene();
  scene.camera.width = scene.camera.height = 1024;
  inkmat::InkStyle style = inkmat::scene_style(scene);
  style.marks = marks;
  style.plotter.optimize = false;
  inkmat::PipelineOptions options;
  options.supersample = 1;
  options.styles = {style};
  return inkmat::run_pipeline(scene, options).drawings.front().drawing;
}

void run(benchmark::State& state, const Drawing& engine_order) {
  inkmat::InkStyle style;
  const std::string dir = (std::filesystem::temp_directory_path() / "inkmat-plot-bench").string();
  std::filesystem::create_directories(dir);
  inkmat::PlotReport before, after;
  for (auto _ : state) {
    Drawing d = engine_order;
    before = inkmat::reorder_for_plotting(d, style.page, style.plotter);
    const inkmat::PlotPlan plan = inkmat::plan_plot(d, style.page, style.plotter);
    after = inkmat::plot_report(plan, style.plotter);
    inkmat::write_svg(d, style.page, dir + "/d.svg");
    inkmat::write_text_atomically(dir + "/d.gcode", inkmat::plan_to_gcode(plan, style.plotter));
    inkmat::write_text_atomically(dir + "/d.hpgl", inkmat::plan_to_hpgl(plan));
  }
  state.counters["travel_engine_over_plotted"] = before.total.pen_up_mm / after.total.pen_up_mm;
  state.counters["plot_minutes"] = after.total.seconds / 60;
  state.counters["plot_minutes_engine_order"] = before.total.seconds / 60;
  state.counters["lifts"] = static_cast<double>(after.total.lifts);
  std::filesystem::remove_all(dir);
}

void BM_Plotter_OrderAndWrite_30kDots2kStrokes(benchmark::State& state) {
  static const Drawing d = synthetic_drawing();
  run(state, d);
}
void BM_Plotter_OrderAndWrite_DefaultStipple1024(benchmark::State& state) {
  static const Drawing d = default_drawing(inkmat::InkStyle::Marks::stipple);
  run(state, d);
}
void BM_Plotter_OrderAndWrite_DefaultHatch1024(benchmark::State& state) {
  static const Drawing d = default_drawing(inkmat::InkStyle::Marks::hatch);
  run(state, d);
}

BENCHMARK(BM_Plotter_OrderAndWrite_30kDots2kStrokes)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plotter_OrderAndWrite_DefaultStipple1024)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Plotter_OrderAndWrite_DefaultHatch1024)->Unit(benchmark::kMillisecond);

}  // namespace
