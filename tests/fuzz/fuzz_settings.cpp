// libFuzzer target: the settings reader (ink/style.h: parse_draw_settings) — the
// NAME.settings.json that `--settings FILE` reads back — with its style section; and what the
// output stage makes of a read style: the sheet's layout, the plotting order, the plot report,
// SVG, G-code and HPGL text of a small fixed drawing (output/plot.h).
#include <cmath>
#include <cstdint>
#include <string>

#include <inkmat/core/error.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/ink/style.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/output/plot.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat_fuzz::apply_fuzz_budget();
  return 0;
}

namespace {
/// Marks of every kind in every layer: open and closed strokes, a one-point stroke, dots.
inkmat::Drawing small_drawing() {
  inkmat::Drawing d;
  d.width = 40;
  d.height = 30;
  for (const std::string& id : inkmat::drawing_layer_ids()) {
    inkmat::DrawingLayer layer{id, {}, {}};
    layer.strokes.push_back({{{1, 1}, {10, 2}, {20, 8}}, false});
    layer.strokes.push_back({{{10, 2.05}, {3, 25}}, false});  // meets the first within a small tolerance
    layer.strokes.push_back({{{30, 10}, {35, 15}, {30, 20}}, true});
    layer.strokes.push_back({{{5, 5}}, false});
    layer.dots = {{2, 28}, {39, 29}, {20, 15}};
    d.layers.push_back(std::move(layer));
  }
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const inkmat::DrawSettings settings = inkmat::parse_draw_settings(inkmat::parse_json_text(text, "settings.json"), "settings.json");
    // Written back and read again, a style is the same style (style.h's round trip).
    if (settings.style) {
      const inkmat::InkStyle s = inkmat::parse_style(*settings.style, "settings.json", "style", 1);
      if (!(inkmat::parse_style(inkmat::style_to_json(s), "written", "style", 1) == s)) __builtin_trap();
      static const inkmat::Drawing engine_order = small_drawing();
      inkmat::Drawing d = engine_order;
      const inkmat::PlotReport before = inkmat::reorder_for_plotting(d, s.page, s.plotter);
      const inkmat::PlotPlan plan = inkmat::plan_plot(d, s.page, s.plotter);
      const inkmat::PlotReport after = inkmat::plot_report(plan, s.plotter);
      // The same marks: pen-down length kept, up to the joints (each within the tolerance).
      const double joints_mm = static_cast<double>(before.total.lifts - after.total.lifts) * s.plotter.merge_tolerance_mm;
      if (!(std::abs(after.total.pen_down_mm - before.total.pen_down_mm) <= joints_mm + 1e-6 * (1 + before.total.pen_down_mm)))
        __builtin_trap();
      (void)inkmat::drawing_to_svg(d, s.page);
      (void)inkmat::plan_to_gcode(plan, s.plotter);
      (void)inkmat::plan_to_hpgl(plan);
    }
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
