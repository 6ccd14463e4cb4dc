#pragma once
// Charts and figure sheets drawn with cairo, for the pictures of `inkmat analyze` (the paper's
// Figs. 4, 6, 7 and 8). Images here are display-referred: RGB values in [0,1] meant to be
// written as-is (write_png without sRGB encoding).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct PlotColour {
  double r = 0, g = 0, b = 0;
};
inline constexpr PlotColour kPlotBlack{0, 0, 0};
inline constexpr PlotColour kPlotBlue{0.12, 0.35, 0.75};
inline constexpr PlotColour kPlotRed{0.80, 0.15, 0.10};
inline constexpr PlotColour kPlotGreen{0.10, 0.55, 0.20};
inline constexpr PlotColour kPlotGrey{0.55, 0.55, 0.55};

struct PlotSeries {
  enum class Style { line, steps, bars, points };
  std::string label;  // shown in the legend when not empty
  std::vector<double> x, y;
  PlotColour colour = kPlotBlue;
  Style style = Style::line;
  double line_width = 1.5;
  bool dashed = false;
};

/// A straight marker line across the plot area with a label next to it.
struct PlotMarker {
  double value = 0;   // x for a vertical marker, y for a horizontal one
  std::string label;
  PlotColour colour = kPlotRed;
  bool dashed = true;
};

/// A point marked with a circle and a label (a detected peak).
struct PlotPoint {
  double x = 0, y = 0;
  std::string label;
  PlotColour colour = kPlotRed;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotMarker> vertical_markers, horizontal_markers;
  std::vector<PlotPoint> points;
  /// Axis ranges; empty = from the data (y includes 0 for linear axes), with a small margin.
  std::optional<double> x_min, x_max, y_min, y_max;
  bool log_y = false;  // non-positive values are left out of a log axis
  /// Explicit x ticks (value, label), e.g. multiples of pi; empty = "nice" ticks (1, 2, 5 x 10^k).
  std::vector<std::pair<double, std::string>> x_ticks;
};

/// Draws the plot (white background, axes with ticks and numbers, axis labels, title, legend,
/// markers) into an RGB image of the given size. Never fails on empty or degenerate data: an
/// empty plot shows its axes and title.
Image render_plot(const Plot& plot, int width, int height);

/// One picture of a figure sheet with a caption under it. `image` is gray ("Y") or RGB,
/// display-referred [0,1].
struct FigurePanel {
  Image image;
  std::string caption;
};

/// Lays panels out left to right in rows of `columns`, each scaled (aspect kept, smooth
/// filtering) to fit `cell_width` pixels wide, with captions under them and an optional title
/// on top; white background. Returns an RGB image.
Image compose_figure(const std::vector<FigurePanel>& panels, int columns, int cell_width, const std::string& title = "");

/// Draws polylines (pixel coordinates of `background`, (0,0) top-left) over a copy of the
/// background (gray or RGB, display-referred), anti-aliased, `line_width` in pixels. Returns RGB.
Image overlay_polylines(const Image& background, const std::vector<std::vector<Vec2>>& lines, PlotColour colour,
                        double line_width, const std::vector<bool>& closed = {});

}  // namespace inkmat
