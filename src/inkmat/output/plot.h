#pragma once
// Pen-plotter output (issue 18): the drawing as a plotter draws it, what that costs, and the two
// languages plotters read.
//
//   input:  Drawing (ink/drawing.h, pixels), its PageSettings (sheet, margins, pens) and
//           PlotterSettings (path order, dots, motion model, G-code dialect)
//   output: PlotPlan — per layer, the pen-down paths in millimetres on the sheet, in plotting
//           order; PlotReport — pen-down length, pen-up travel, lifts and an estimated time;
//           G-code (GRBL) and HPGL (HP 7475A) text (write it with write_text_atomically)
//
// Sheet coordinates are millimetres from the sheet's top-left corner, x right, y down (as the
// SVG's); each writer turns them to its machine's axes. The pen starts at the sheet's top-left
// corner (an AxiDraw's home) and every layer starts where the one before ended. The pipeline
// puts every drawing in plotting order (plot_order, output/plot_paths.h) before any writer sees
// it, unless PlotterSettings::optimize is off. A path of one point is a dot: the pen lowered and
// raised there. Every number is printed to 0.001 mm (HPGL: whole
// plotter units), so the same drawing and settings give byte-identical files.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/core/vec.h>
#include <inkmat/ink/drawing.h>

namespace inkmat {

struct PlotLayer {
  std::string id;  // "contour", "texture", "tone", "highlight"
  Pen pen;         // with its width resolved (never 0)
  std::vector<std::vector<Vec2>> paths;  // pen-down paths on the sheet (mm); one point: a dot
};

struct PlotPlan {
  PageLayout layout;
  std::vector<PlotLayer> layers;  // the drawing's order; empty layers are kept (no moves)
};

/// The drawing's marks as pen-down paths on the sheet, in the drawing's order: closed strokes
/// closed by repeating their first point, dots as points or as circles of the dot's diameter
/// (page.pen_width_mm) by `plotter.dots`. Throws InputError as page_layout does.
PlotPlan plan_plot(const Drawing& d, const PageSettings& page, const PlotterSettings& plotter);

/// The same marks in plotting order (optimize_paths: reordered, reversed, joined within
/// `plotter.merge_tolerance_mm`, from the sheet's top-left corner); `d` itself when
/// `plotter.optimize` is off.
Drawing plot_order(const Drawing& d, const PageSettings& page, const PlotterSettings& plotter);

/// What a plot costs, under the motion model of PlotterSettings: each pen-down path and each
/// pen-up move is one trapezoidal move (accelerate, cruise, brake) at its speed; every path
/// costs one pen lift. Travel starts at the sheet's top-left corner; the return home is not
/// counted.
struct PlotMotion {
  double pen_down_mm = 0, pen_up_mm = 0;
  long long lifts = 0;  // pen-down paths: each lowers and raises the pen once
  double seconds = 0;
  PlotMotion& operator+=(const PlotMotion& o);
};
struct PlotReport {
  std::vector<std::pair<std::string, PlotMotion>> layers;  // per layer, in plotting order
  PlotMotion total;
};
PlotReport plot_report(const PlotPlan& plan, const PlotterSettings& plotter);
/// The time of one trapezoidal move of `length_mm` from rest to rest.
double move_seconds(double length_mm, double speed_mm_s, double acceleration_mm_s2);

/// HPGL's plotter unit: 40 a millimetre, the HP 7475A's step.
inline constexpr double kHpglUnitsPerMm = 40;

/// The step `plotter.step_mm` asks for: kPlotterStepAuto is HPGL's unit when an HPGL file is
/// written, else 0 (none).
double resolved_plotter_step_mm(const PlotterSettings& plotter, bool writes_hpgl);

/// Puts every point of every mark of `d` on the sheet grid of `step_mm`, counted from the
/// sheet's bottom-left corner (HPGL's origin), so that each moves by at most step/2 along each
/// axis and the plotter's rounding moves it no further. Nothing happens for step_mm <= 0.
void snap_to_plotter_step(Drawing& d, const PageSettings& page, double step_mm);

/// Puts `d` on the plotter's step (snap_to_plotter_step, when `plotter.step_mm` > 0) and in
/// plotting order (plot_order), and returns the report of the order it had (the engine's), for
/// the before-and-after of `inkmat render`. `d` keeps its order when not optimising.
PlotReport reorder_for_plotting(Drawing& d, const PageSettings& page, const PlotterSettings& plotter);

/// {"layers": {id: {...}}, "total": {...}} with pen_down_mm, pen_up_mm, lifts, seconds.
nlohmann::json plot_report_json(const PlotReport& report);
/// "pen-down 1234 mm, pen-up 567 mm, 89 lifts, 1 h 02 min".
std::string plot_report_line(const PlotMotion& m);

/// GRBL-style G-code of the layers whose index is in `layer_indices` (all when empty): G21
/// millimetres, G90 absolute, the pen lifted as PlotterSettings says, travel by G0, drawing by
/// G1 at the pen-down feed; where the pen number changes between layers, the pen is raised,
/// parked at the origin and an M0 pause asks for the next pen. A header comment gives the
/// sheet, the pens and the report.
std::string plan_to_gcode(const PlotPlan& plan, const PlotterSettings& plotter, const std::vector<std::size_t>& layer_indices = {});
/// HP 7475A HPGL: IN; then per layer SP n; PU/PD in plotter units (40 per mm, origin at the
/// sheet's bottom-left corner, y up); SP0; at the end.
std::string plan_to_hpgl(const PlotPlan& plan);

}  // namespace inkmat
