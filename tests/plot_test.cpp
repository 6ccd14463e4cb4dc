// Tests of reports/plot: the charts PLplot draws for us put the axes box, data, markers, points
// and text where plot_area says (data mapped through the axis ranges we resolve); automatic
// ranges hold the data; degenerate plots never crash; compose_figure's size and cell placement;
// and overlay_polylines' strokes. Set INKMAT_PLOT_PREVIEW=<dir> to also get the example pictures.
#include <inkmat/reports/plot.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>

#include "test_support.h"

namespace inkmat {
namespace {

using testing::TempDir;

// ---- helpers ---------------------------------------------------------------------------------

double darkness(const Image& im, int x, int y) {
  const Vec3 c = im.rgb_at(x, y);
  return 1.0 - (c.x + c.y + c.z) / 3.0;
}

/// How strongly a pixel has the hue of `c` (white and gray pixels score ~0).
double likeness(const Image& im, int x, int y, const PlotColour& c) {
  const Vec3 p = im.rgb_at(x, y);
  const double dr = p.x - c.r, dg = p.y - c.g, db = p.z - c.b;
  return 1.0 - std::sqrt(dr * dr + dg * dg + db * db);
}

int dark_pixels(const Image& im, int x0, int y0, int x1, int y1, double threshold = 0.5) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(im.height(), y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(im.width(), x1); ++x) n += darkness(im, x, y) > threshold ? 1 : 0;
  }
  return n;
}

template <typename Pred>
int count_if_pixels(const Image& im, int x0, int y0, int x1, int y1, Pred pred) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(im.height(), y1); ++y)
    for (int x = std::max(0, x0); x < std::min(im.width(), x1); ++x) n += pred(x, y) ? 1 : 0;
  return n;
}

bool all_values_valid(const Image& im) {
  return std::all_of(im.data().begin(), im.data().end(), [](float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; });
}

int count_differences(const Image& a, const Image& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.data().size(); ++i) n += std::abs(a.data()[i] - b.data()[i]) > 0.05f ? 1 : 0;
  return n;
}

Plot unit_plot() {
  Plot p;
  p.x_min = 0;
  p.x_max = 1;
  p.y_min = 0;
  p.y_max = 1;
  return p;
}

PlotSeries constant_series(double y, PlotColour colour) {
  PlotSeries s;
  s.x = {0.0, 0.25, 0.5, 0.75, 1.0};
  s.y = std::vector<double>(5, y);
  s.colour = colour;
  s.line_width = 2.0;
  return s;
}

/// A rich example plot (the kind `inkmat analyze` draws).
Plot example_plot() {
  Plot p;
  p.title = "Gloss profile of the red plastic sphere";
  p.x_label = "angle θ (rad)";
  p.y_label = "luminance";
  PlotSeries a, b, c;
  a.label = "measured";
  b.label = "Lafortune fit";
  c.label = "histogram";
  b.colour = kPlotRed;
  b.dashed = true;
  c.colour = kPlotGrey;
  c.style = PlotSeries::Style::steps;
  for (int i = 0; i <= 200; ++i) {
    const double x = 2 * std::numbers::pi * i / 200.0;
    a.x.push_back(x);
    a.y.push_back(0.6 + 0.35 * std::cos(x) * std::exp(-0.2 * x) + 0.02 * std::sin(37 * x));
    b.x.push_back(x);
    b.y.push_back(0.6 + 0.35 * std::cos(x) * std::exp(-0.2 * x));
  }
  for (int i = 0; i < 24; ++i) {
    c.x.push_back(2 * std::numbers::pi * (i + 0.5) / 24.0);
    c.y.push_back(0.15 + 0.1 * std::sin(i * 0.7));
  }
  p.series = {c, a, b};
  p.vertical_markers = {{std::numbers::pi / 2, "cut-off", kPlotRed, true}, {4.0, "specular peak", kPlotGreen, true}};
  p.horizontal_markers = {{0.6, "mean", kPlotGrey, true}};
  p.points = {{0.0, 0.95, "max 0.95", kPlotRed}};
  p.x_ticks = {{0, "0"}, {std::numbers::pi / 2, "π/2"}, {std::numbers::pi, "π"}, {1.5 * std::numbers::pi, "3π/2"},
               {2 * std::numbers::pi, "2π"}};
  p.x_min = 0;
  p.x_max = 2 * std::numbers::pi;
  return p;
}

void maybe_preview(const Image& im, const std::string& name) {
  if (const char* dir = std::getenv("INKMAT_PLOT_PREVIEW")) write_png(im, std::string(dir) + "/" + name);
}

// ---- render_plot -----------------------------------------------------------------------------

TEST(PlotRender, ReturnsTheRequestedSizeAndIsNotBlank) {
  const Image im = render_plot(example_plot(), 640, 400);
  ASSERT_EQ(im.width(), 640);
  ASSERT_EQ(im.height(), 400);
  ASSERT_EQ(im.channels(), 3);
  EXPECT_TRUE(all_values_valid(im));
  EXPECT_GT(dark_pixels(im, 0, 0, 640, 400), 1000);
  // White background: the corners are white.
  EXPECT_LT(darkness(im, 0, 0), 0.01);
  EXPECT_LT(darkness(im, 639, 399), 0.01);
  maybe_preview(im, "plot_example.png");
}

TEST(PlotRender, AxesBoxLiesWherePlotAreaSays) {
  Plot p = unit_plot();
  p.title = "box";
  p.x_label = "x";
  p.y_label = "y";
  const int w = 500, h = 360;
  const PlotArea a = plot_area(p, w, h);
  ASSERT_LT(a.left, a.right);
  ASSERT_LT(a.top, a.bottom);
  EXPECT_GT(a.left, 10);  // room for tick labels and the y label
  EXPECT_LT(a.right, w);
  EXPECT_GT(a.top, 5);    // room for the title
  EXPECT_LT(a.bottom, h - 10);
  const Image im = render_plot(p, w, h);
  // Scanning the middle row from the left, the first dark pixel past the tick labels is the
  // left axis: search from just before the area's left edge.
  const int mid_y = static_cast<int>((a.top + a.bottom) / 2) + 3;  // off any tick
  int found = -1;
  for (int x = static_cast<int>(a.left) - 2; x < w; ++x) {
    if (darkness(im, x, mid_y) > 0.5) {
      found = x;
      break;
    }
  }
  EXPECT_NEAR(found, std::floor(a.left), 1.0);
  // The whole left and right box edges are dark; just inside is white (no data).
  int left_dark = 0, right_dark = 0, inside_dark = 0, rows = 0;
  for (int y = static_cast<int>(a.top) + 1; y < static_cast<int>(a.bottom); ++y) {
    ++rows;
    left_dark += darkness(im, static_cast<int>(std::floor(a.left)), y) > 0.5 ? 1 : 0;
    right_dark += darkness(im, static_cast<int>(std::floor(a.right)), y) > 0.5 ? 1 : 0;
    inside_dark += darkness(im, static_cast<int>(a.left) + 6, y) > 0.1 ? 1 : 0;
  }
  EXPECT_EQ(left_dark, rows);
  EXPECT_EQ(right_dark, rows);
  EXPECT_EQ(inside_dark, 0);
  // Top and bottom edges.
  const int mid_x = static_cast<int>((a.left + a.right) / 2) + 3;
  EXPECT_GT(darkness(im, mid_x, static_cast<int>(std::floor(a.top))), 0.5);
  EXPECT_GT(darkness(im, mid_x, static_cast<int>(std::floor(a.bottom))), 0.5);
  // Major ticks (PLplot draws them inward) at our 0.2 steps: dark just inside the bottom edge
  // at x = 0.4 and 0.6, and just inside the left edge at y = 0.4 and 0.6; white a little further in.
  for (double v : {0.4, 0.6}) {
    const int tx = static_cast<int>(std::floor(a.x_to_pixel(v))), ty = static_cast<int>(std::floor(a.y_to_pixel(v)));
    EXPECT_GT(std::max(darkness(im, tx, static_cast<int>(a.bottom) - 2), darkness(im, tx + 1, static_cast<int>(a.bottom) - 2)), 0.4) << v;
    EXPECT_GT(std::max(darkness(im, static_cast<int>(a.left) + 2, ty), darkness(im, static_cast<int>(a.left) + 2, ty + 1)), 0.4) << v;
    EXPECT_LT(darkness(im, tx, static_cast<int>(a.bottom) - 12), 0.05) << v;
  }
}

TEST(PlotRender, ExplicitRangesAreUsedExactly) {
  Plot p = unit_plot();
  p.x_min = -2;
  p.x_max = 3;
  p.y_min = 10;
  p.y_max = 20;
  p.series = {constant_series(100, kPlotBlue)};  // outside: must not change the ranges
  const PlotArea a = plot_area(p, 400, 300);
  EXPECT_DOUBLE_EQ(a.x_min, -2);
  EXPECT_DOUBLE_EQ(a.x_max, 3);
  EXPECT_DOUBLE_EQ(a.y_min, 10);
  EXPECT_DOUBLE_EQ(a.y_max, 20);
  EXPECT_NEAR(a.x_to_pixel(-2), a.left, 1e-9);
  EXPECT_NEAR(a.x_to_pixel(3), a.right, 1e-9);
  EXPECT_NEAR(a.y_to_pixel(10), a.bottom, 1e-9);
  EXPECT_NEAR(a.y_to_pixel(20), a.top, 1e-9);
}

TEST(PlotRender, AutomaticRangesContainTheDataAndZero) {
  Plot p;
  PlotSeries s;
  s.x = {1, 2, 3};
  s.y = {5, 7, 6};
  p.series = {s};
  const PlotArea a = plot_area(p, 400, 300);
  EXPECT_LT(a.x_min, 1);
  EXPECT_GT(a.x_max, 3);
  EXPECT_LE(a.y_min, 0);  // linear y includes 0
  EXPECT_GT(a.y_max, 7);
  p.log_y = true;
  const PlotArea l = plot_area(p, 400, 300);
  EXPECT_TRUE(l.log_y);
  EXPECT_GT(l.y_min, 0);
  EXPECT_LT(l.y_min, 5);
  EXPECT_GT(l.y_max, 7);
}

TEST(PlotRender, ConstantSeriesIsDrawnAtTheExpectedRow) {
  Plot p = unit_plot();
  p.series = {constant_series(0.3, kPlotRed)};
  const int w = 420, h = 320;
  const PlotArea a = plot_area(p, w, h);
  const Image im = render_plot(p, w, h);
  const double expected = a.y_to_pixel(0.3);
  for (double fx : {0.2, 0.5, 0.8}) {
    const int x = static_cast<int>(a.x_to_pixel(fx));
    int best_y = -1;
    double best = -1;
    for (int y = 0; y < h; ++y) {
      const double l = likeness(im, x, y, kPlotRed);
      if (l > best) {
        best = l;
        best_y = y;
      }
    }
    EXPECT_GT(best, 0.6);  // a 1.5-pixel anti-aliased line off the pixel grid: not fully saturated
    EXPECT_NEAR(best_y + 0.5, expected, 1.5) << "column " << x;
  }
  // Nothing red far from the line.
  const int x = static_cast<int>(a.x_to_pixel(0.5));
  EXPECT_LT(likeness(im, x, static_cast<int>(a.y_to_pixel(0.8)), kPlotRed), 0.9);
}

TEST(PlotRender, KnownCurveIsDrawnWhereItsDataMapAndNowhereElse) {
  // y = sin(x) over automatic ranges: every blue pixel of the plot area lies within a few pixels
  // of the curve as plot_area maps it, and every sampled column has the curve where it maps.
  Plot p;
  PlotSeries s;
  s.colour = kPlotBlue;
  for (int i = 0; i <= 400; ++i) {
    s.x.push_back(2 * std::numbers::pi * i / 400.0);
    s.y.push_back(std::sin(s.x.back()));
  }
  p.series = {s};
  const int w = 640, h = 420;
  const PlotArea a = plot_area(p, w, h);
  EXPECT_LE(a.x_min, 0);
  EXPECT_GE(a.x_max, 2 * std::numbers::pi);
  EXPECT_LE(a.y_min, -1);
  EXPECT_GE(a.y_max, 1);
  const Image im = render_plot(p, w, h);
  // Distance (pixels) from (px, py) to the polyline of the data as plot_area maps it.
  const auto distance_to_curve = [&](double px, double py) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < s.x.size(); ++i)
      best = std::min(best, std::hypot(px - a.x_to_pixel(s.x[i]), py - a.y_to_pixel(s.y[i])));
    return best;
  };
  int blue = 0, stray = 0;
  for (int y = static_cast<int>(a.top) + 2; y < static_cast<int>(a.bottom) - 1; ++y) {
    for (int x = static_cast<int>(a.left) + 2; x < static_cast<int>(a.right) - 1; ++x) {
      if (likeness(im, x, y, kPlotBlue) < 0.85) continue;
      ++blue;
      stray += distance_to_curve(x + 0.5, y + 0.5) > 3.0 ? 1 : 0;
    }
  }
  EXPECT_GT(blue, 500);
  EXPECT_EQ(stray, 0);
  for (double x : {0.5, 1.5, 2.5, 3.5, 4.5, 5.5}) {
    const int col = static_cast<int>(a.x_to_pixel(x));
    int best_y = -1;
    double best = -1;
    for (int y = 0; y < h; ++y) {
      if (likeness(im, col, y, kPlotBlue) > best) {
        best = likeness(im, col, y, kPlotBlue);
        best_y = y;
      }
    }
    EXPECT_GT(best, 0.85) << x;
    EXPECT_LT(distance_to_curve(col + 0.5, best_y + 0.5), 2.0) << x;
  }
}

TEST(PlotRender, AutomaticRangesContainRandomData) {
  // Property: whatever the data, the resolved ranges hold every drawable value, and the data
  // maps inside the axes box.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Plot p;
    p.log_y = trial % 2 == 1;
    const double scale = std::pow(10.0, 6 * u(rng)), offset = 1e3 * u(rng);
    PlotSeries s;
    for (int i = 0; i < 30; ++i) {
      s.x.push_back(offset + scale * u(rng));
      s.y.push_back(p.log_y ? std::pow(10.0, 8 * u(rng)) : scale * u(rng));
    }
    p.series = {s};
    const PlotArea a = plot_area(p, 400, 300);
    SCOPED_TRACE("trial " + std::to_string(trial));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      EXPECT_GE(s.x[i], a.x_min);
      EXPECT_LE(s.x[i], a.x_max);
      EXPECT_GE(s.y[i], a.y_min);
      EXPECT_LE(s.y[i], a.y_max);
      EXPECT_GE(a.x_to_pixel(s.x[i]), a.left - 1e-6);
      EXPECT_LE(a.x_to_pixel(s.x[i]), a.right + 1e-6);
      EXPECT_GE(a.y_to_pixel(s.y[i]), a.top - 1e-6);
      EXPECT_LE(a.y_to_pixel(s.y[i]), a.bottom + 1e-6);
    }
    if (!p.log_y) {
      EXPECT_LE(a.y_min, 0);
      EXPECT_GE(a.y_max, 0);
    }
  }
}

TEST(PlotRender, PeakPointsAreCircledAtTheirData) {
  Plot p = unit_plot();
  p.points = {{0.25, 0.5, "peak", kPlotRed}, {0.98, 0.97, "edge", kPlotRed}};  // the second: labelled inwards
  const int w = 500, h = 360;
  const PlotArea a = plot_area(p, w, h);
  const Image im = render_plot(p, w, h);
  for (const PlotPoint& pt : p.points) {
    const int cx = static_cast<int>(a.x_to_pixel(pt.x)), cy = static_cast<int>(a.y_to_pixel(pt.y));
    int red_near = 0;
    for (int y = cy - 8; y <= cy + 8; ++y)
      for (int x = cx - 8; x <= cx + 8; ++x) red_near += likeness(im, x, y, kPlotRed) > 0.8 ? 1 : 0;
    EXPECT_GT(red_near, 8) << pt.label;
  }
  // Far from both points and their labels there is no red.
  EXPECT_EQ(count_if_pixels(im, static_cast<int>(a.x_to_pixel(0.5)), static_cast<int>(a.y_to_pixel(0.3)),
                            static_cast<int>(a.x_to_pixel(0.8)), static_cast<int>(a.y_to_pixel(0.05)),
                            [&](int x, int y) { return likeness(im, x, y, kPlotRed) > 0.8; }),
            0);
  // The edge point's label is drawn inside the image, left of the point (red text there).
  const int ex = static_cast<int>(a.x_to_pixel(0.98)), ey = static_cast<int>(a.y_to_pixel(0.97));
  EXPECT_GT(count_if_pixels(im, ex - 60, ey, ex - 6, ey + 30, [&](int x, int y) { return likeness(im, x, y, kPlotRed) > 0.6; }),
            5);
}

TEST(PlotRender, LogAxisMapsDecadesLinearly) {
  Plot p = unit_plot();
  p.log_y = true;
  p.y_min = 1e-3;
  p.y_max = 10;
  p.series = {constant_series(0.1, kPlotRed), constant_series(0.0, kPlotBlue)};  // zeros are left out
  p.series[1].y[2] = -1;
  const int w = 400, h = 300;
  const PlotArea a = plot_area(p, w, h);
  EXPECT_NEAR(a.y_to_pixel(0.1), 0.5 * (a.top + a.bottom), 1e-9);
  const Image im = render_plot(p, w, h);
  const int x = static_cast<int>(a.x_to_pixel(0.5));
  int best_y = -1;
  double best = -1;
  for (int y = 0; y < h; ++y) {
    if (likeness(im, x, y, kPlotRed) > best) {
      best = likeness(im, x, y, kPlotRed);
      best_y = y;
    }
  }
  EXPECT_NEAR(best_y + 0.5, a.y_to_pixel(0.1), 1.5);
  // Decade tick labels left of the axis.
  EXPECT_GT(dark_pixels(im, 0, static_cast<int>(a.top), static_cast<int>(a.left) - 3, static_cast<int>(a.bottom)), 30);
}

TEST(PlotRender, VerticalMarkerAppearsInItsColumn) {
  Plot p = unit_plot();
  p.vertical_markers = {{0.3, "threshold", kPlotGreen, true}};
  p.horizontal_markers = {{0.7, "level", kPlotBlue, false}};
  const int w = 500, h = 360;
  const PlotArea a = plot_area(p, w, h);
  const Image im = render_plot(p, w, h);
  const int col = static_cast<int>(std::floor(a.x_to_pixel(0.3)));
  int green = 0, rows = 0;
  for (int y = static_cast<int>(a.top) + 1; y < static_cast<int>(a.bottom); ++y) {
    ++rows;
    const double l = std::max({likeness(im, col - 1, y, kPlotGreen), likeness(im, col, y, kPlotGreen),
                               likeness(im, col + 1, y, kPlotGreen)});
    green += l > 0.8 ? 1 : 0;
  }
  EXPECT_GT(green, rows / 3);  // dashed: a good part of the column
  EXPECT_LT(green, rows);      // ... but not all of it
  // Far from the marker there is no green.
  int far_green = 0;
  for (int y = static_cast<int>(a.top) + 1; y < static_cast<int>(a.bottom); ++y) {
    far_green += likeness(im, static_cast<int>(a.x_to_pixel(0.8)), y, kPlotGreen) > 0.8 ? 1 : 0;
  }
  EXPECT_EQ(far_green, 0);
  // The horizontal marker (solid) fills its row; its label is drawn inside the plot.
  const int row = static_cast<int>(std::floor(a.y_to_pixel(0.7)));
  int blue = 0;
  for (int x = static_cast<int>(a.left) + 2; x < static_cast<int>(a.right) - 1; ++x) {
    blue += std::max(likeness(im, x, row, kPlotBlue), likeness(im, x, row + 1, kPlotBlue)) > 0.8 ? 1 : 0;
  }
  EXPECT_GT(blue, 0.6 * (a.right - a.left));
  // The marker label (green text) lies inside the plot area, near the top.
  int label_green = 0;
  for (int y = static_cast<int>(a.top) + 2; y < static_cast<int>(a.top) + 40; ++y) {
    for (int x = col + 2; x < std::min(w, col + 120); ++x) label_green += likeness(im, x, y, kPlotGreen) > 0.7 ? 1 : 0;
  }
  EXPECT_GT(label_green, 20);
}

TEST(PlotRender, TitleAndLabelTextRenders) {
  // If no font could be loaded the text bands would stay white: this catches it.
  Plot bare = unit_plot();
  Plot titled = bare;
  titled.title = "A title with text";
  titled.x_label = "x label";
  titled.y_label = "y label";
  const int w = 500, h = 360;
  const PlotArea a = plot_area(titled, w, h);
  const Image with = render_plot(titled, w, h);
  const int title_dark = dark_pixels(with, 0, 0, w, static_cast<int>(a.top) - 1, 0.4);
  EXPECT_GT(title_dark, 80);
  // Title is centred over the plot area.
  int sum_x = 0, n = 0;
  for (int y = 0; y < static_cast<int>(a.top) - 1; ++y) {
    for (int x = 0; x < w; ++x) {
      if (darkness(with, x, y) > 0.4) {
        sum_x += x;
        ++n;
      }
    }
  }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(static_cast<double>(sum_x) / n, 0.5 * (a.left + a.right), 25);
  // The x label sits below the tick labels, the y label at the far left.
  EXPECT_GT(dark_pixels(with, static_cast<int>(a.left), h - 20, static_cast<int>(a.right), h), 20);
  EXPECT_GT(dark_pixels(with, 0, static_cast<int>(a.top), 22, static_cast<int>(a.bottom)), 20);
  const Image without = render_plot(bare, w, h);
  const PlotArea b = plot_area(bare, w, h);
  EXPECT_EQ(dark_pixels(without, 0, 0, w, static_cast<int>(b.top) - 8, 0.4), 0);
  // Tick labels (numbers) render too: below the bottom axis.
  EXPECT_GT(dark_pixels(without, 0, static_cast<int>(b.bottom) + 4, w, h), 50);
}

TEST(PlotRender, ExplicitTicksAreLabelledAtTheirValues) {
  Plot p = example_plot();
  p.title.clear();
  p.x_label.clear();
  const int w = 600, h = 360;
  const PlotArea a = plot_area(p, w, h);
  const Image im = render_plot(p, w, h);
  for (const auto& [v, label] : p.x_ticks) {
    const int x = static_cast<int>(a.x_to_pixel(v));
    EXPECT_GT(dark_pixels(im, x - 12, static_cast<int>(a.bottom) + 5, x + 12, h), 5) << label;
  }
  // Between two ticks the label band is empty.
  const int between = static_cast<int>(a.x_to_pixel(0.75 * std::numbers::pi));
  EXPECT_EQ(dark_pixels(im, between - 3, static_cast<int>(a.bottom) + 5, between + 3, h), 0);
}

TEST(PlotRender, LegendAppearsOnlyWithLabels) {
  Plot p = unit_plot();
  PlotSeries s;
  s.x = {0, 1};
  s.y = {1, 0};  // falling: the top-right corner is free
  p.series = {s};
  const int w = 500, h = 360;
  const PlotArea a = plot_area(p, w, h);
  const Image plain = render_plot(p, w, h);
  p.series[0].label = "falling line";
  const Image legend = render_plot(p, w, h);
  const int ax = static_cast<int>(a.left + 0.55 * (a.right - a.left)), ay = static_cast<int>(a.top + 0.3 * (a.bottom - a.top));
  // The legend is inside the top-right quarter of the plot area.
  int diff_tr = 0, diff_elsewhere = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const bool changed = std::abs(plain.at(x, y, 0) - legend.at(x, y, 0)) > 0.05f;
      if (!changed) continue;
      if (x >= ax && x < a.right && y > a.top && y < ay) ++diff_tr;
      else ++diff_elsewhere;
    }
  }
  EXPECT_GT(diff_tr, 100);
  EXPECT_EQ(diff_elsewhere, 0);
}

TEST(PlotRender, AllSeriesStylesDraw) {
  for (auto style : {PlotSeries::Style::line, PlotSeries::Style::steps, PlotSeries::Style::points}) {
    Plot p = unit_plot();
    PlotSeries s;
    s.style = style;
    s.colour = kPlotRed;
    s.x = {0.1, 0.3, 0.5, 0.7, 0.9};
    s.y = {0.2, 0.8, 0.4, 0.6, 0.3};
    p.series = {s};
    const Image im = render_plot(p, 300, 240);
    int red = 0;
    for (int y = 0; y < 240; ++y) {
      for (int x = 0; x < 300; ++x) red += likeness(im, x, y, kPlotRed) > 0.8 ? 1 : 0;
    }
    EXPECT_GT(red, style == PlotSeries::Style::points ? 20 : 100) << static_cast<int>(style);
  }
}

TEST(PlotRender, FontSizeScalesWithHeight) {
  Plot p = unit_plot();
  p.title = "Scaling";
  const PlotArea small = plot_area(p, 600, 240), large = plot_area(p, 600, 720);
  // Larger fonts need larger margins (font ∝ height/40 in [9, 18]).
  EXPECT_GT(large.top, small.top);
  EXPECT_GT(large.left, small.left);
  EXPECT_GT(720 - large.bottom, 240 - small.bottom);
}

// ---- degenerate input ------------------------------------------------------------------------

TEST(PlotDegenerate, NeverCrashesAndKeepsTheSize) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  std::vector<Plot> plots;
  plots.emplace_back();  // empty
  {
    Plot p;
    p.title = "empty with title";
    plots.push_back(p);
  }
  {
    Plot p;
    PlotSeries s;
    s.x = {1};
    s.y = {2};
    p.series = {s};
    plots.push_back(p);  // one point
    p.series[0].style = PlotSeries::Style::points;
    plots.push_back(p);
    p.series[0].style = PlotSeries::Style::steps;
    plots.push_back(p);
  }
  {
    Plot p;
    PlotSeries s;
    s.x = {0, 1, 2, nan, 4, inf, 6};
    s.y = {1, nan, 3, 4, -inf, 6, 1e300};
    s.label = "nan and inf";
    p.series = {s, s};
    p.series[1].style = PlotSeries::Style::steps;
    p.points = {{nan, 1, "p"}, {1, inf, "q"}};
    p.vertical_markers = {{nan, "v"}};
    p.horizontal_markers = {{inf, "h"}};
    plots.push_back(p);
    p.log_y = true;
    plots.push_back(p);
  }
  {
    Plot p;
    PlotSeries s;
    s.x = {3, 3, 3};
    s.y = {5, 5, 5};  // all equal
    p.series = {s};
    plots.push_back(p);
    p.log_y = true;
    plots.push_back(p);
    p.series[0].y = {0, 0, 0};  // log axis with zeros only
    plots.push_back(p);
    p.series[0].y = {0, -1, 1e-300};
    plots.push_back(p);
  }
  {
    Plot p;
    p.x_min = 1;
    p.x_max = 1;  // zero range
    p.y_min = 5;
    p.y_max = -5;  // reversed
    p.log_y = true;
    p.x_ticks = {{1, "one"}, {nan, "nan"}, {2, ""}};
    plots.push_back(p);
    p.log_y = false;
    p.x_min = nan;
    p.y_max = inf;
    plots.push_back(p);
  }
  {
    Plot p;
    p.title = std::string("bad \xff\xfe utf-8 \xe2\x82 and \x01 control\n");
    p.x_label = std::string(500, 'x');
    p.y_label = "\xc0\xaf";
    PlotSeries s;
    s.label = "\xed\xa0\x80";  // a surrogate
    s.x = {0, 1e-300, 2e-300};
    s.y = {1e-300, 0, 1e-300};
    s.line_width = -3;
    p.series = {s};
    p.points = {{0, 0, std::string(300, 'p')}};
    plots.push_back(p);
  }
  {
    Plot p;
    PlotSeries s;
    s.x = {-1e150, 1e150};
    s.y = {-1e150, 1e150};
    s.line_width = nan;
    s.x.resize(1);  // mismatched lengths
    p.series = {s};
    p.x_min = 0.5;
    p.x_max = 0.5 + 1e-13;
    plots.push_back(p);
  }
  const int sizes[][2] = {{1, 1}, {0, 0}, {-5, 7}, {2, 300}, {300, 2}, {40, 30}, {120, 90}, {640, 480}};
  for (std::size_t i = 0; i < plots.size(); ++i) {
    for (const auto& sz : sizes) {
      SCOPED_TRACE("plot " + std::to_string(i) + " size " + std::to_string(sz[0]) + "x" + std::to_string(sz[1]));
      const Image im = render_plot(plots[i], sz[0], sz[1]);
      EXPECT_EQ(im.width(), std::max(1, sz[0]));
      EXPECT_EQ(im.height(), std::max(1, sz[1]));
      EXPECT_TRUE(all_values_valid(im));
      const PlotArea a = plot_area(plots[i], sz[0], sz[1]);
      EXPECT_TRUE(std::isfinite(a.x_min) && std::isfinite(a.x_max) && a.x_min < a.x_max);
      EXPECT_TRUE(std::isfinite(a.y_min) && std::isfinite(a.y_max) && a.y_min < a.y_max);
      if (a.log_y) {
        EXPECT_GT(a.y_min, 0);
      }
    }
  }
}

TEST(PlotDegenerate, EmptyPlotShowsAxesAndTitle) {
  Plot p;
  p.title = "Nothing yet";
  const int w = 400, h = 300;
  const PlotArea a = plot_area(p, w, h);
  const Image im = render_plot(p, w, h);
  EXPECT_GT(darkness(im, static_cast<int>(a.left), static_cast<int>((a.top + a.bottom) / 2) + 2), 0.5);
  EXPECT_GT(dark_pixels(im, 0, 0, w, static_cast<int>(a.top) - 1, 0.4), 40);
}

TEST(PlotDegenerate, ConcurrentRendersAgree) {
  const Plot p = example_plot();
  const Image reference = render_plot(p, 320, 200);
  std::vector<Image> results(4);
  std::vector<std::thread> threads;
  for (std::size_t t = 0; t < results.size(); ++t) {
    threads.emplace_back([&, t] { results[t] = render_plot(p, 320, 200); });
  }
  for (auto& t : threads) t.join();
  for (const Image& r : results) EXPECT_EQ(count_differences(r, reference), 0);
}

// ---- compose_figure --------------------------------------------------------------------------

Image solid(int w, int h, float r, float g, float b) {
  Image im = Image::rgb(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) im.set_rgb(x, y, {r, g, b});
  }
  return im;
}

TEST(FigureCompose, SizeIsAsDocumented) {
  const std::vector<FigurePanel> panels = {{solid(200, 100, 1, 0, 0), ""}, {solid(50, 25, 0, 1, 0), ""}, {solid(80, 40, 0, 0, 1), ""}};
  // cell 100 -> margin max(6, round(100/16) = 6) = 6; panels 2:1 -> 100 x 50.
  const Image im = compose_figure(panels, 2, 100);
  EXPECT_EQ(im.width(), 2 * 100 + 3 * 6);
  EXPECT_EQ(im.height(), 6 + 50 + 6 + 50 + 6);
  EXPECT_EQ(im.channels(), 3);
  // Fewer panels than columns: only the used columns; a bigger cell gets a bigger margin.
  const Image one = compose_figure({panels[0]}, 4, 320);
  EXPECT_EQ(one.width(), 320 + 2 * 20);
  EXPECT_EQ(one.height(), 20 + 160 + 20);
  // Captions and a title make it taller, never wider.
  const Image captioned = compose_figure({{solid(200, 100, 1, 0, 0), "caption"}}, 1, 100, "Title");
  EXPECT_EQ(captioned.width(), 100 + 2 * 6);
  EXPECT_GT(captioned.height(), 6 + 50 + 6 + 20);
}

TEST(FigureCompose, PanelsLandInTheirCells) {
  const std::vector<FigurePanel> panels = {{solid(64, 64, 1, 0, 0), "red panel"}, {solid(32, 32, 0, 0, 1), "blue panel"},
                                           {Image::gray(16, 16, 0.0f), "black"}};
  const int cell = 120, m = 8;  // round(120/16) = 8
  const Image im = compose_figure(panels, 2, cell, "Sheet title");
  ASSERT_EQ(im.width(), 2 * cell + 3 * m);
  // Find the red cell's vertical extent in the first column.
  const int lx = m + cell / 2, rx = 2 * m + cell + cell / 2;
  int red_top = -1, red_bottom = -1;
  for (int y = 0; y < im.height(); ++y) {
    if (likeness(im, lx, y, {1, 0, 0}) > 0.95) {
      if (red_top < 0) red_top = y;
      red_bottom = y;
    }
  }
  ASSERT_GE(red_top, 0);
  EXPECT_EQ(red_bottom - red_top + 1, cell);  // square panel scaled to the cell width
  EXPECT_GT(red_top, m + 10);                // the title is above
  const int mid = (red_top + red_bottom) / 2;
  EXPECT_GT(likeness(im, rx, mid, {0, 0, 1}), 0.95);   // blue to the right, same row
  EXPECT_LT(likeness(im, lx, mid, {0, 0, 1}), 0.5);
  EXPECT_GT(likeness(im, m + 2, mid, {1, 0, 0}), 0.95);  // panel fills the cell width
  EXPECT_LT(darkness(im, m / 2, mid), 0.01);            // white margin
  EXPECT_LT(darkness(im, m + cell + m / 2, mid), 0.01);  // white gap between cells
  // Second row: the gray panel, black, below both.
  int black_top = -1;
  for (int y = red_bottom + 1; y < im.height(); ++y) {
    if (darkness(im, lx, y) > 0.95 && dark_pixels(im, m, y, m + cell, y + 1, 0.95) == cell) {
      black_top = y;
      break;
    }
  }
  EXPECT_GT(black_top, red_bottom + m);
  // Captions: dark text under each panel of the first row, in its own cell.
  EXPECT_GT(dark_pixels(im, m, red_bottom + 2, m + cell, black_top - m), 20);
  EXPECT_GT(dark_pixels(im, 2 * m + cell, red_bottom + 2, 2 * m + 2 * cell, black_top - m), 20);
  // Title: dark pixels in the top band.
  EXPECT_GT(dark_pixels(im, 0, 0, im.width(), red_top - 2), 30);
  maybe_preview(im, "figure_cells.png");
}

TEST(FigureCompose, LongCaptionsWrapOntoTwoLines) {
  const Image p = solid(100, 100, 0.5f, 0.5f, 0.5f);
  const Image shortc = compose_figure({{p, "short"}}, 1, 160);
  const Image longc = compose_figure({{p, "a rather long caption that cannot fit on one line of this cell"}}, 1, 160);
  EXPECT_EQ(shortc.width(), longc.width());
  EXPECT_GT(longc.height(), shortc.height() + 8);
  // The text stays inside the image width and off the margins.
  EXPECT_EQ(dark_pixels(longc, 0, 0, 3, longc.height()), 0);
  EXPECT_EQ(dark_pixels(longc, longc.width() - 3, 0, longc.width(), longc.height()), 0);
}

TEST(FigureCompose, DegenerateInputsDoNotCrash) {
  const Image none = compose_figure({}, 3, 100);
  EXPECT_GT(none.width(), 0);
  EXPECT_GT(none.height(), 0);
  const Image titled = compose_figure({}, 3, 100, "only a title");
  EXPECT_GT(dark_pixels(titled, 0, 0, titled.width(), titled.height()), 10);
  const std::vector<FigurePanel> odd = {{Image(), "empty image"},
                                        {Image::gray(1, 1, 0.5f), ""},
                                        {Image::gray(1, 1000, 0.5f), "very tall"},
                                        {Image::rgb(1000, 1, 0.5f), std::string(400, 'w')},
                                        {Image(3, 3, {"A", "B"}, 2.0f), "\xff bad"}};
  for (int columns : {-1, 0, 1, 2, 100}) {
    for (int cell : {-5, 0, 1, 50}) {
      const Image im = compose_figure(odd, columns, cell, "t");
      EXPECT_GT(im.width(), 0);
      EXPECT_TRUE(all_values_valid(im));
    }
  }
}

// ---- overlay_polylines -----------------------------------------------------------------------

TEST(PlotOverlay, LineColoursItsRowAndLeavesTheRestExactly) {
  const Image bg = Image::gray(100, 100, 0.8f);
  const Image out = overlay_polylines(bg, {{{10, 10}, {90, 10}}}, kPlotRed, 2.0);
  ASSERT_EQ(out.width(), 100);
  ASSERT_EQ(out.height(), 100);
  ASSERT_EQ(out.channels(), 3);
  for (int x = 15; x <= 85; x += 5) {
    EXPECT_GT(likeness(out, x, 10, kPlotRed), 0.9) << x;  // the line covers rows 9 and 10
    EXPECT_GT(likeness(out, x, 9, kPlotRed), 0.9) << x;
  }
  EXPECT_EQ(out.rgb_at(50, 50), Vec3(0.8f, 0.8f, 0.8f));
  EXPECT_EQ(out.rgb_at(50, 13), Vec3(0.8f, 0.8f, 0.8f));
  EXPECT_EQ(out.rgb_at(95, 10), Vec3(0.8f, 0.8f, 0.8f));  // past the round cap
  // An RGB background keeps its colours (values written as-is, not quantised).
  Image rgb = Image::rgb(50, 50);
  for (int y = 0; y < 50; ++y) {
    for (int x = 0; x < 50; ++x) rgb.set_rgb(x, y, {0.123, 0.456, 0.789});
  }
  const Image o2 = overlay_polylines(rgb, {{{0, 0}, {10, 0}}}, kPlotBlack, 1.0);
  EXPECT_EQ(o2.rgb_at(40, 40), rgb.rgb_at(40, 40));
}

TEST(PlotOverlay, ClosedSquareDrawsAllFourSides) {
  const Image bg = Image::gray(100, 100, 1.0f);
  const std::vector<std::vector<Vec2>> square = {{{20, 20}, {80, 20}, {80, 80}, {20, 80}}};
  const Image closed = overlay_polylines(bg, square, kPlotBlack, 2.0, {true});
  const Image open = overlay_polylines(bg, square, kPlotBlack, 2.0);
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{{50, 20}, {80, 50}, {50, 80}, {20, 50}}) {
    EXPECT_GT(std::max(darkness(closed, x, y), darkness(closed, x - 1, y - 1)), 0.9) << x << "," << y;
  }
  EXPECT_LT(std::max(darkness(open, 20, 50), darkness(open, 19, 49)), 0.01);  // open: no fourth side
  EXPECT_GT(darkness(open, 80, 50) + darkness(open, 79, 50), 0.9);
  EXPECT_EQ(darkness(closed, 50, 50), 0.0);  // inside stays untouched
  maybe_preview(overlay_polylines(Image::gray(100, 100, 0.9f), square, kPlotRed, 3.0, {true}), "overlay_square.png");
}

TEST(PlotOverlay, DegenerateLinesDoNotCrash) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Image bg = Image::gray(40, 30, 0.5f);
  const std::vector<std::vector<Vec2>> lines = {{}, {{5.5, 5.5}}, {{nan, 1}, {2, nan}}, {{-1e300, 0}, {1e300, 30}},
                                                {{1, 1}, {nan, nan}, {30, 20}, {35, 25}}};
  const Image out = overlay_polylines(bg, lines, {2, -1, nan}, nan, {true, true, true, true, true, true});
  EXPECT_EQ(out.width(), 40);
  EXPECT_EQ(out.height(), 30);
  EXPECT_TRUE(all_values_valid(out));
  EXPECT_GT(out.at(5, 5, 0), 0.6f);  // the lone point is a dot (colour clamped to (1, 0, 0))
  const Image empty = overlay_polylines(Image(), lines, kPlotRed, 1.0);
  EXPECT_TRUE(empty.empty());
  const Image none = overlay_polylines(bg, {}, kPlotRed, 1.0);
  EXPECT_EQ(none.rgb_at(10, 10), Vec3(0.5f, 0.5f, 0.5f));
}

// ---- pictures --------------------------------------------------------------------------------

TEST(PlotPictures, ExamplePlotWritesAReadablePng) {
  TempDir dir;
  const Image im = render_plot(example_plot(), 800, 480);
  write_png(im, dir.file("plot.png"));
  const Image back = read_image(dir.file("plot.png"));
  ASSERT_EQ(back.width(), 800);
  ASSERT_EQ(back.height(), 480);
  EXPECT_LE(count_differences(back, im), 0);
  maybe_preview(im, "plot_800.png");
  Plot log_plot;
  log_plot.title = "Power spectrum";
  log_plot.x_label = "frequency (cycles / pixel)";
  log_plot.y_label = "power";
  log_plot.log_y = true;
  PlotSeries s;
  s.label = "radial average";
  PlotSeries st = s;
  st.label = "steps";
  st.style = PlotSeries::Style::steps;
  st.colour = kPlotGreen;
  for (int i = 1; i <= 64; ++i) {
    s.x.push_back(i / 128.0);
    s.y.push_back(1.0 / (i * i) + 1e-4 * (1 + 0.5 * std::sin(i)));
  }
  for (int i = 1; i <= 16; ++i) {
    st.x.push_back((4 * i - 2) / 128.0);
    st.y.push_back(0.5 / (i * i * 16.0) + 2e-4);
  }
  log_plot.series = {s, st};
  log_plot.points = {{s.x[0], s.y[0], "peak"}};
  log_plot.horizontal_markers = {{1e-3, "noise floor", kPlotGrey, true}};
  log_plot.vertical_markers = {{0.25, "Nyquist/2", kPlotRed, true}};
  const Image li = render_plot(log_plot, 640, 400);
  EXPECT_TRUE(all_values_valid(li));
  maybe_preview(li, "plot_log.png");
}

}  // namespace
}  // namespace inkmat
