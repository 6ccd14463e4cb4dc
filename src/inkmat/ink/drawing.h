#pragma once
// The ink engine's output (stage 4 → output): a drawing as layers of ink marks, in the pixel
// coordinates of the drawing ((0,0) the top-left corner, x right, y down; width x height px).
// Every mark is made with one pen: strokes are polylines of the pen's width, dots are round
// marks of the pen's width (stipples). Ink is black on white paper.
#include <algorithm>
#include <array>
#include <utility>
#include <string>
#include <vector>

#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct DrawingLayer {
  std::string id;  // "contour", "texture", "tone", "highlight"
  std::vector<Polyline> strokes;
  std::vector<Vec2> dots;
  bool operator==(const DrawingLayer&) const = default;
};

struct Drawing {
  int width = 0, height = 0;  // pixels
  /// In drawing order (first is drawn first); the engine makes the four layers of the paper's
  /// depictions in the order contour, texture, tone, highlight.
  std::vector<DrawingLayer> layers;
  bool operator==(const Drawing&) const = default;
};

/// One pen of a plotter or a hand: how a layer's marks are drawn by the writers (an SVG stroke
/// colour and width, an HPGL pen number, a G-code pen change). The engine places marks by the
/// page's pen_width_mm alone, so changing a layer's pen changes how it is drawn, not where.
struct Pen {
  int number = 1;             // 1..8: HPGL's SP n, the SVG layer "n", a G-code pen change between numbers
  double width_mm = 0;        // 0: the page's pen_width_mm
  std::string color = "#000";  // an SVG colour, "#rgb" or "#rrggbb"
  bool operator==(const Pen&) const = default;
};

/// The drawing on paper. Without a paper size (the default) the page is the drawing itself,
/// width_mm wide. With one (A4, letter, ... or custom), the drawing is placed on that sheet
/// inside the margins: `width_mm` wide (or scaled to fill the margins with `fit`), centred or
/// at the top-left margin. The engine sizes its marks by the pen (pen_width_px); the writers
/// (output/) place the page by page_layout().
struct PageSettings {
  /// Width of the drawing in mm; 0 = the drawing's larger side is 200 mm. The height follows the
  /// drawing's aspect ratio. Ignored with `fit`.
  double width_mm = 0;
  double pen_width_mm = 0.35;
  enum class Paper { none, a5, a4, a3, a2, letter, legal, tabloid, custom };
  Paper paper = Paper::none;
  double paper_width_mm = 0, paper_height_mm = 0;  // custom paper only (portrait: width <= height is not required)
  enum class Orientation { automatic, portrait, landscape };
  Orientation orientation = Orientation::automatic;  // automatic: the drawing's own (landscape if wider than tall)
  double margin_mm = 15;
  bool fit = false;     // scale the drawing to the largest size inside the margins
  bool center = true;   // false: at the top-left margin
  /// The pens of the four layers, in drawing_layer_ids() order (contour, texture, tone, highlight).
  std::array<Pen, 4> pens{};
  bool operator==(const PageSettings&) const = default;
};

/// How the drawing goes through a pen plotter (output/plot.h): the order of its marks, how a
/// dot is drawn, the motion model of the plot-time estimate, and the G-code dialect.
struct PlotterSettings {
  bool optimize = true;              // reorder, reverse and join marks to cut pen-up travel
  double merge_tolerance_mm = 0.1;   // strokes whose ends lie this close are joined
  enum class Dots { point, circle };
  Dots dots = Dots::point;           // a dot: a pen-down at a point, or a circle of the pen's width
  // The plotter's step: every mark's points are put on this grid of the sheet (from its
  // bottom-left corner, as HPGL counts) before any output, so that the SVG and PNG show where the
  // plotter will draw. kPlotterStepAuto: the HPGL unit when an HPGL file is written (the command
  // line resolves it), none otherwise; 0: none.
  static constexpr double kPlotterStepAuto = -1;
  double step_mm = kPlotterStepAuto;
  // The motion model (AxiDraw-like defaults): trapezoidal moves at these speeds and acceleration,
  // and a fixed time for each pen lift (raise + lower).
  double pen_down_speed_mm_s = 95;
  double pen_up_speed_mm_s = 285;
  double acceleration_mm_s2 = 1500;
  double pen_lift_s = 0.25;
  // G-code (GRBL, millimetres, absolute).
  enum class Lift { servo, z };
  Lift gcode_lift = Lift::servo;
  std::string gcode_pen_up = "M5";         // servo lift: the commands that raise and lower the pen
  std::string gcode_pen_down = "M3 S1000";
  double gcode_z_up_mm = 5, gcode_z_down_mm = 0;  // z lift
  double gcode_dwell_s = 0.15;             // G4 pause after each raise and lower (servo settle)
  enum class Origin { bottom_left, top_left };
  Origin gcode_origin = Origin::bottom_left;
  enum class YAxis { up, down };
  YAxis gcode_y_axis = YAxis::up;
  bool operator==(const PlotterSettings&) const = default;
};

/// Where a width x height px drawing lies on its sheet (PageSettings): a point (x, y) in drawing
/// pixels is at (offset_x + x * mm_per_px, offset_y + y * mm_per_px) mm from the sheet's top-left
/// corner, y down.
struct PageLayout {
  double sheet_width_mm = 0, sheet_height_mm = 0;
  double mm_per_px = 0;
  double offset_x_mm = 0, offset_y_mm = 0;
  Vec2 to_sheet(const Vec2& px) const { return {offset_x_mm + px.x * mm_per_px, offset_y_mm + px.y * mm_per_px}; }
  Vec2 to_drawing(const Vec2& mm) const { return {(mm.x - offset_x_mm) / mm_per_px, (mm.y - offset_y_mm) / mm_per_px}; }
};
/// The sheet of these settings, portrait (width <= height) for the named sizes; {0, 0} without
/// a paper size.
std::pair<double, double> paper_size_mm(const PageSettings& page);
/// The layout of a width x height drawing. Throws InputError (path "style.page.width_mm") when
/// the drawing at width_mm does not fit inside the margins, or (style.page.margin_mm) when the
/// margins leave no room.
PageLayout page_layout(int width, int height, const PageSettings& page);

/// Millimetres per drawing pixel for these settings.
inline double mm_per_pixel(const Drawing& d, const PageSettings& page) { return page_layout(d.width, d.height, page).mm_per_px; }
/// The pen's width in drawing pixels.
inline double pen_width_px(const Drawing& d, const PageSettings& page) { return page.pen_width_mm / mm_per_pixel(d, page); }

/// The four layer ids, in drawing order.
inline const std::vector<std::string>& drawing_layer_ids() {
  static const std::vector<std::string> ids = {"contour", "texture", "tone", "highlight"};
  return ids;
}
/// The pen of a layer by its id (the first pen for an id not among drawing_layer_ids()).
const Pen& layer_pen(const PageSettings& page, const std::string& layer_id);
/// A layer's pen width in mm (its pen's, or the page's when the pen says 0).
inline double layer_pen_width_mm(const PageSettings& page, const std::string& layer_id) {
  const double w = layer_pen(page, layer_id).width_mm;
  return w > 0 ? w : page.pen_width_mm;
}

}  // namespace inkmat
