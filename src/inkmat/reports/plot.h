#pragma once
// Charts (drawn by PLplot) and figure sheets (drawn with cairo), for the pictures of
// `inkmat analyze` (the paper's Figs. 4, 6, 7 and 8). Images here are display-referred: RGB values in [0,1] meant to be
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
  /// line: a polyline (a NaN breaks it); steps: each y held over the interval centred on its x
  /// (a histogram over bin centres); points: dots.
  enum class Style { line, steps, points };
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

/// Draws the plot with PLplot (white background, axes with ticks and numbers, axis labels,
/// title, legend, markers) into an RGB image of the given size. Never fails on empty or
/// degenerate data: an empty plot shows its axes and title. Thread-safe (PLplot is used by one
/// chart at a time); the same plot gives the same pixels.
/// The legend (series with labels) goes to the top-right corner of the plot area, or to another
/// corner where it hides less of the data and labels. Sizes are clamped to [1, 16384]; images
/// too small for text show the data and the axes box only.
/// Throws std::runtime_error when PLplot's cairo driver (plplot-driver-cairo) is missing.
Image render_plot(const Plot& plot, int width, int height);

/// Where render_plot(plot, width, height) puts the data: the pixel coordinates (x to the right,
/// y downwards, (0,0) the top-left corner of the image) of the centre lines of the axes box, and
/// the axis ranges it shows (explicit ones as given, the others resolved from the data, with a
/// 5% margin; a linear y axis includes 0).
struct PlotArea {
  double left = 0, top = 0, right = 0, bottom = 0;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool log_y = false;
  /// x_min -> left, x_max -> right; y_min -> bottom, y_max -> top (log10-linear when log_y).
  double x_to_pixel(double x) const;
  double y_to_pixel(double y) const;
};
PlotArea plot_area(const Plot& plot, int width, int height);

/// One picture of a figure sheet with a caption under it. `image` is gray ("Y") or RGB,
/// display-referred [0,1].
struct FigurePanel {
  Image image;
  std::string caption;
};

/// Lays panels out left to right in rows of `columns`, each scaled (aspect kept, smooth
/// filtering) to fit `cell_width` pixels wide, with captions under them and an optional title
/// on top; white background. Returns an RGB image.
/// Size: with c = min(columns, panels) (at least 1) and margin m = max(6, round(cell_width / 16)),
/// the width is c * cell_width + (c + 1) * m; the height is the rows' tallest panels plus the
/// caption bands, the title band and m around and between them. Panels taller than 4 cells are
/// fitted into cell_width x 4 * cell_width. cell_width is clamped to [16, 4096] (and narrowed so
/// that the sheet stays within 16384 pixels wide). Shorter panels of a row are bottom-aligned, so
/// that every caption sits right under its picture. No panels: a one-cell-wide sheet with the title.
Image compose_figure(const std::vector<FigurePanel>& panels, int columns, int cell_width, const std::string& title = "");

/// Draws polylines (pixel coordinates of `background`, (0,0) top-left) over a copy of the
/// background (gray or RGB, display-referred), anti-aliased, `line_width` in pixels. Returns RGB.
/// Round joins and caps; line i is closed when closed[i] is true (missing entries: open). Pixels
/// no stroke touches keep the background's values exactly; non-finite points break a line.
Image overlay_polylines(const Image& background, const std::vector<std::vector<Vec2>>& lines, PlotColour colour,
                        double line_width, const std::vector<bool>& closed = {});

}  // namespace inkmat
