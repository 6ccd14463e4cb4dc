// Tests of output/plot: G-code and HPGL read back by small readers written here (independent of
// the writers) and rasterised with the pen's width match the PNG of the same drawing; the
// motion model's analytic cases; sheets, margins and fitting; bad pen, page and plotter settings
// name their JSON path; same seed, same bytes.
#include <inkmat/output/plot.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

using testing::TempDir;

/// A pen-down mark read back from a plotter file, in sheet millimetres (y down from the top).
struct ReadPath {
  std::vector<Vec2> points;  // one point: a dot
};

/// G-code of the servo or z dialect back to sheet paths.
std::vector<ReadPath> read_gcode(const std::string& text, const PlotterSettings& plotter, double sheet_h) {
  std::vector<ReadPath> paths;
  bool down = false;
  Vec2 at{0, 0};
  const auto to_sheet = [&](double x, double y) {
    const double up_from_origin = plotter.gcode_y_axis == PlotterSettings::YAxis::up ? y : -y;
    const double from_top = plotter.gcode_origin == PlotterSettings::Origin::bottom_left ? sheet_h - up_from_origin : -up_from_origin;
    return Vec2{x, from_top};
  };
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == ';') continue;
    const bool z = plotter.gcode_lift == PlotterSettings::Lift::z;
    if (!z && line == plotter.gcode_pen_down) {
      down = true;
      paths.push_back({{at}});
      continue;
    }
    if (!z && line == plotter.gcode_pen_up) {
      down = false;
      continue;
    }
    std::istringstream words(line);
    std::string g;
    words >> g;
    if (g != "G0" && g != "G1") continue;
    double x = NAN, y = NAN, zv = NAN;
    for (std::string w; words >> w;) {
      if (w[0] == 'X') x = std::stod(w.substr(1));
      if (w[0] == 'Y') y = std::stod(w.substr(1));
      if (w[0] == 'Z') zv = std::stod(w.substr(1));
    }
    if (!std::isnan(zv)) {
      const bool now_down = zv <= plotter.gcode_z_down_mm + 1e-9;
      if (now_down && !down) paths.push_back({{at}});
      down = now_down;
      continue;
    }
    if (std::isnan(x) || std::isnan(y)) continue;
    at = to_sheet(x, y);
    if (down) {
      EXPECT_EQ(g, "G1") << "a travel move with the pen down: " << line;
      paths.back().points.push_back(at);
    } else {
      EXPECT_EQ(g, "G0") << "a drawing move with the pen up: " << line;
    }
  }
  EXPECT_FALSE(down) << "the file ends with the pen down";
  return paths;
}

/// HPGL (PU/PD in 40 units per mm, y up from the sheet's bottom) back to sheet paths.
std::vector<ReadPath> read_hpgl(const std::string& text, double sheet_h) {
  std::vector<ReadPath> paths;
  Vec2 at{0, 0};
  std::string command;
  std::istringstream in(text);
  for (std::string token; std::getline(in, token, ';');) {
    token.erase(std::remove_if(token.begin(), token.end(), [](char c) { return c == '\n' || c == ' '; }), token.end());
    if (token.size() < 2) continue;
    const std::string op = token.substr(0, 2);
    std::vector<double> numbers;
    std::istringstream args(token.substr(2));
    for (std::string n; std::getline(args, n, ',');)
      if (!n.empty()) numbers.push_back(std::stod(n));
    if (op != "PU" && op != "PD") continue;
    for (std::size_t i = 0; i + 1 < numbers.size(); i += 2) {
      const Vec2 p{numbers[i] / 40.0, sheet_h - numbers[i + 1] / 40.0};
      if (op == "PD") {
        if (i == 0) paths.push_back({{at}});
        paths.back().points.push_back(p);
      }
      at = p;
    }
    if (op == "PD" && numbers.empty()) paths.push_back({{at}});
  }
  return paths;
}

/// Ink of `paths` drawn with a round pen of `pen_mm`, on a w x h raster of `px_per_mm`: 255
/// where a pixel's centre lies within half the pen of a pen-down segment (a dot: of its point).
cv::Mat rasterise(const std::vector<ReadPath>& paths, double pen_mm, double px_per_mm, int w, int h) {
  cv::Mat ink(h, w, CV_8U, cv::Scalar(0));
  const double r = 0.5 * pen_mm * px_per_mm;
  const auto stamp = [&](Vec2 a, Vec2 b) {  // in raster pixels
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min(a.x, b.x) - r))), x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max(a.x, b.x) + r)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min(a.y, b.y) - r))), y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max(a.y, b.y) + r)));
    const Vec2 ab = b - a;
    const double len2 = dot(ab, ab);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Vec2 p{x + 0.5, y + 0.5};
        const double t = len2 > 0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
        const Vec2 q = a + ab * t;
        if (dot(p - q, p - q) <= r * r) ink.at<unsigned char>(y, x) = 255;
      }
  };
  for (const ReadPath& path : paths) {
    const auto px = [&](const Vec2& mm) { return Vec2{mm.x * px_per_mm, mm.y * px_per_mm}; };
    if (path.points.size() == 1) stamp(px(path.points[0]), px(path.points[0]));
    for (std::size_t i = 1; i < path.points.size(); ++i) stamp(px(path.points[i - 1]), px(path.points[i]));
  }
  return ink;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double both = cv::countNonZero(a & b), either = cv::countNonZero(a | b);
  return either > 0 ? both / either : 1.0;
}

/// The default scene drawn at a small size, in plotting order, on a small sheet (so that the
/// PNG can be fine enough for the pen's edge to be a small part of its ink).
PipelineDrawing default_drawing(InkStyle::Marks marks, double plotter_step_mm = 0) {
  Scene scene = default_scene();
  scene.camera.width = scene.camera.height = 160;
  InkStyle style = scene_style(scene);
  style.marks = marks;
  style.page.paper = PageSettings::Paper::custom;
  style.page.paper_width_mm = style.page.paper_height_mm = 60;
  style.page.fit = true;
  style.page.margin_mm = 5;
  style.plotter.step_mm = plotter_step_mm;
  PipelineOptions options;
  options.supersample = 1;
  options.styles = {style};
  return run_pipeline(scene, options).drawings.front();
}

class PlotFilesMatchThePng : public ::testing::TestWithParam<InkStyle::Marks> {};

/// The PNG's ink at `dpi`: 255 where a pixel is darker than half.
cv::Mat png_ink(const PipelineDrawing& drawn, double dpi, const TempDir& dir) {
  write_drawing_png(drawn.drawing, drawn.style.page, dir.file("d.png"), dpi);
  const Image png = read_image(dir.file("d.png"));
  cv::Mat inked(png.height(), png.width(), CV_8U);
  for (int y = 0; y < png.height(); ++y)
    for (int x = 0; x < png.width(); ++x) inked.at<unsigned char>(y, x) = png.at(x, y, 0) < 0.5f ? 255 : 0;
  return inked;
}

/// With INKMAT_PLOT_DUMP=DIR: the middle 200 px three times enlarged, red where only the plotter
/// file inks, blue where only the PNG does.
void dump_difference(const cv::Mat& ours, const cv::Mat& inked, const std::string& name) {
  const char* dump = std::getenv("INKMAT_PLOT_DUMP");
  if (!dump) return;
  Image out(600, 600, {"R", "G", "B"});
  for (int y = 0; y < 600; ++y)
    for (int x = 0; x < 600; ++x) {
      const int yy = inked.rows / 2 - 100 + y / 3, xx = inked.cols / 2 - 100 + x / 3;
      const bool a = ours.at<unsigned char>(yy, xx) != 0, b = inked.at<unsigned char>(yy, xx) != 0;
      const Vec3 c = a && b ? Vec3{0, 0, 0} : a ? Vec3{1, 0, 0} : b ? Vec3{0, 0, 1} : Vec3{1, 1, 1};
      out.at(x, y, 0) = static_cast<float>(c.x), out.at(x, y, 1) = static_cast<float>(c.y), out.at(x, y, 2) = static_cast<float>(c.z);
    }
  write_png(out, std::string(dump) + "/" + name + ".png");
}

TEST_P(PlotFilesMatchThePng, GcodeAndHpglReadBackAndRasterisedCoverTheSameInk) {
  const PipelineDrawing drawn = default_drawing(GetParam());
  const InkStyle& style = drawn.style;
  const PlotPlan plan = plan_plot(drawn.drawing, style.page, style.plotter);
  const double sheet_h = plan.layout.sheet_height_mm;
  const double pen = style.page.pen_width_mm;
  const std::string name = to_string(GetParam());
  TempDir dir;
  // G-code at 40 px a millimetre (its 0.001 mm numbers are exact there): the 0.5 mm pen is 20 px
  // wide, and a boundary pixel a small part of a dot. HPGL at 20 px a millimetre: its unit,
  // 0.025 mm, is half a pixel there.
  const cv::Mat fine = png_ink(drawn, 1016, dir);
  ASSERT_GT(cv::countNonZero(fine), 10000);
  const cv::Mat gcode = rasterise(read_gcode(plan_to_gcode(plan, style.plotter), style.plotter, sheet_h), pen, 40, fine.cols, fine.rows);
  dump_difference(gcode, fine, name + "_gcode");
  EXPECT_GE(iou(gcode, fine), 0.98) << "G-code against the PNG";
  // HPGL at 20 px a millimetre, where its unit (0.025 mm, a 7475A's step) is half a pixel. That
  // step is 5% of a 0.5 mm dot: a stipple drawing left off the step (the library's default) has
  // its dots moved by up to half of it, IoU 0.96 on stipples (0.98 on hatching). With the
  // plotter's step (`plotter.step_mm`, what `--hpgl` does by default) the drawing is put on the
  // step before any output, and its PNG shows what the plotter draws.
  const cv::Mat coarse = png_ink(drawn, 508, dir);
  const cv::Mat hpgl_off_step = rasterise(read_hpgl(plan_to_hpgl(plan), sheet_h), pen, 20, coarse.cols, coarse.rows);
  EXPECT_GE(iou(hpgl_off_step, coarse), GetParam() == InkStyle::Marks::stipple ? 0.96 : 0.98) << "HPGL off the step";
  const PipelineDrawing stepped = default_drawing(GetParam(), 1 / kHpglUnitsPerMm);
  const PlotPlan stepped_plan = plan_plot(stepped.drawing, stepped.style.page, stepped.style.plotter);
  const std::string hpgl_text = plan_to_hpgl(stepped_plan);
  const cv::Mat stepped_png = png_ink(stepped, 508, dir);
  const cv::Mat hpgl = rasterise(read_hpgl(hpgl_text, sheet_h), pen, 20, stepped_png.cols, stepped_png.rows);
  dump_difference(hpgl, stepped_png, name + "_hpgl");
  RecordProperty("iou_gcode", std::to_string(iou(gcode, fine)));
  RecordProperty("iou_hpgl", std::to_string(iou(hpgl, stepped_png)));
  RecordProperty("iou_hpgl_off_step", std::to_string(iou(hpgl_off_step, coarse)));
  EXPECT_GE(iou(hpgl, stepped_png), 0.98) << "HPGL against the PNG";
  // On the step every point is a whole number of plotter units (no rounding left to the writer),
  // and the drawing is the same one moved by at most half a step.
  const PageLayout& L = stepped_plan.layout;
  double largest_off_grid = 0;
  for (const PlotLayer& layer : plan_plot(stepped.drawing, stepped.style.page, PlotterSettings{}).layers)
    for (const std::vector<Vec2>& path : layer.paths)
      for (const Vec2& p : path) {
        const double u = p.x * kHpglUnitsPerMm, v = (L.sheet_height_mm - p.y) * kHpglUnitsPerMm;
        largest_off_grid = std::max({largest_off_grid, std::abs(u - std::round(u)), std::abs(v - std::round(v))});
      }
  EXPECT_LT(largest_off_grid, 1e-6) << "plotter units";
  const PlotMotion& off_step = drawn.engine_order.total;
  EXPECT_EQ(stepped.engine_order.total.lifts, off_step.lifts) << "the same marks";
  EXPECT_NEAR(stepped.engine_order.total.pen_down_mm, off_step.pen_down_mm, 0.01 * off_step.pen_down_mm);

  // The other corners and axis directions and the z lift say the same marks.
  for (const auto origin : {PlotterSettings::Origin::bottom_left, PlotterSettings::Origin::top_left})
    for (const auto axis : {PlotterSettings::YAxis::up, PlotterSettings::YAxis::down}) {
      PlotterSettings p = style.plotter;
      p.gcode_origin = origin;
      p.gcode_y_axis = axis;
      p.gcode_lift = PlotterSettings::Lift::z;
      const cv::Mat other = rasterise(read_gcode(plan_to_gcode(plan, p), p, sheet_h), pen, 40, fine.cols, fine.rows);
      EXPECT_GE(iou(other, fine), 0.98) << "origin " << static_cast<int>(origin) << ", y axis " << static_cast<int>(axis);
    }
}

INSTANTIATE_TEST_SUITE_P(Marks, PlotFilesMatchThePng, ::testing::Values(InkStyle::Marks::stipple, InkStyle::Marks::hatch),
                         [](const ::testing::TestParamInfo<InkStyle::Marks>& marks) { return std::string(to_string(marks.param)); });

TEST(PlotOrder, KeepsEveryMarkAndCutsTheEngineOrdersTravel) {
  const PipelineDrawing drawn = default_drawing(InkStyle::Marks::hatch);
  const PlotReport plotted = plot_report(plan_plot(drawn.drawing, drawn.style.page, drawn.style.plotter), drawn.style.plotter);
  const PlotReport& engine = drawn.engine_order;
  // Joined strokes add their joints (each under the tolerance) and save lifts; nothing else changes.
  const long long joints = engine.total.lifts - plotted.total.lifts;
  EXPECT_GE(joints, 0);
  EXPECT_NEAR(plotted.total.pen_down_mm, engine.total.pen_down_mm, joints * drawn.style.plotter.merge_tolerance_mm + 1e-9 * engine.total.pen_down_mm);
  EXPECT_LT(plotted.total.pen_up_mm, 0.5 * engine.total.pen_up_mm);
  EXPECT_LT(plotted.total.seconds, engine.total.seconds);
}

TEST(PlotMotionModel, TrapezoidalMovesAndLifts) {
  // Long: cruise plus one ramp's worth; short: accelerate half way, brake half way.
  EXPECT_NEAR(move_seconds(100, 50, 1000), 100.0 / 50 + 50.0 / 1000, 1e-12);
  EXPECT_NEAR(move_seconds(1, 50, 1000), 2 * std::sqrt(1.0 / 1000), 1e-12);
  EXPECT_NEAR(move_seconds(2.5, 50, 1000), 2.5 / 50 + 0.05, 1e-12);  // exactly v²/a: both forms agree
  EXPECT_NEAR(move_seconds(2.5 - 1e-9, 50, 1000), 2 * std::sqrt(2.5 / 1000), 1e-6);
  EXPECT_EQ(move_seconds(0, 50, 1000), 0);

  PlotPlan plan;
  plan.layout.sheet_height_mm = 100;
  plan.layers.push_back({"tone", Pen{}, {{{10, 0}, {10, 30}}, {{10, 40}}}});  // a 30 mm line, then a dot
  PlotterSettings p;
  const PlotReport r = plot_report(plan, p);
  EXPECT_NEAR(r.total.pen_up_mm, 10 + 10, 1e-12);  // home to (10, 0), then (10, 30) to the dot
  EXPECT_NEAR(r.total.pen_down_mm, 30, 1e-12);
  EXPECT_EQ(r.total.lifts, 2);
  const double expected = move_seconds(10, p.pen_up_speed_mm_s, p.acceleration_mm_s2) * 2 +
                          move_seconds(30, p.pen_down_speed_mm_s, p.acceleration_mm_s2) + 2 * p.pen_lift_s;
  EXPECT_NEAR(r.total.seconds, expected, 1e-12);
  EXPECT_EQ(plot_report_line(r.total).find("pen-down 30 mm, pen-up 20 mm, 2 lifts"), 0u) << plot_report_line(r.total);
}

TEST(PageLayout, EverySheetKeepsTheDrawingInsideItsMargins) {
  using P = PageSettings::Paper;
  using O = PageSettings::Orientation;
  for (const P paper : {P::a5, P::a4, P::a3, P::a2, P::letter, P::legal, P::tabloid})
    for (const O orientation : {O::automatic, O::portrait, O::landscape})
      for (const auto& [w, h] : {std::pair{400, 300}, std::pair{300, 400}, std::pair{500, 500}})
        for (const bool center : {true, false}) {
          PageSettings page;
          page.paper = paper;
          page.orientation = orientation;
          page.fit = true;
          page.center = center;
          page.margin_mm = 12;
          const PageLayout L = page_layout(w, h, page);
          SCOPED_TRACE(std::to_string(static_cast<int>(paper)) + " " + std::to_string(static_cast<int>(orientation)) + " " +
                       std::to_string(w) + "x" + std::to_string(h));
          EXPECT_GE(L.offset_x_mm, 12 - 1e-9);
          EXPECT_GE(L.offset_y_mm, 12 - 1e-9);
          EXPECT_LE(L.offset_x_mm + w * L.mm_per_px, L.sheet_width_mm - 12 + 1e-9);
          EXPECT_LE(L.offset_y_mm + h * L.mm_per_px, L.sheet_height_mm - 12 + 1e-9);
          // Fit: the drawing touches the margins on one axis at least.
          const double slack = std::min(L.sheet_width_mm - 24 - w * L.mm_per_px, L.sheet_height_mm - 24 - h * L.mm_per_px);
          EXPECT_NEAR(slack, 0, 1e-9);
          if (orientation == O::landscape) {
            EXPECT_GT(L.sheet_width_mm, L.sheet_height_mm);
          } else if (orientation == O::portrait) {
            EXPECT_LT(L.sheet_width_mm, L.sheet_height_mm);
          } else {
            EXPECT_EQ(L.sheet_width_mm > L.sheet_height_mm, w > h);
          }
          if (center) {
            EXPECT_NEAR(L.offset_x_mm * 2 + w * L.mm_per_px, L.sheet_width_mm, 1e-9);
          } else {
            EXPECT_NEAR(L.offset_x_mm, 12, 1e-12);
          }
        }
  // Without fit the width stays; too wide is refused naming the key.
  PageSettings page;
  page.paper = P::a4;
  page.width_mm = 150;
  EXPECT_NEAR(page_layout(300, 300, page).mm_per_px, 0.5, 1e-12);
  page.width_mm = 200;
  try {
    (void)page_layout(300, 300, page);
    ADD_FAILURE() << "a 200 mm drawing was put inside A4's 180 mm";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "style.page.width_mm");
  }
  page.margin_mm = 150;
  EXPECT_THROW((void)page_layout(300, 300, page), InputError);
  // No sheet: the page is the drawing, as it always was.
  const PageLayout plain = page_layout(300, 200, PageSettings{150, 0.5});
  EXPECT_NEAR(plain.sheet_width_mm, 150, 1e-12);
  EXPECT_NEAR(plain.sheet_height_mm, 100, 1e-12);
  EXPECT_EQ(plain.offset_x_mm, 0);
}

TEST(PlotFiles, SameSeedSameBytesAndTheCliWritesThem) {
  TempDir dir;
  const std::string settings = dir.file("s.json");
  testing::write_text(settings, R"({"style": {"page": {"paper": "A4", "fit": true},
      "pens": {"tone": {"number": 2, "color": "#236"}}, "plotter": {"gcode": {"lift": "z"}}}})");
  std::string first_g, first_h;
  for (int run = 0; run < 2; ++run) {
    const testing::CommandResult r =
        testing::run_cli("render -q --default --resolution 128 --style hatch --settings " + settings + " -o " + dir.file("d.svg") +
                         " --gcode " + dir.file("d.gcode") + " --hpgl " + dir.file("d.hpgl"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("plot_engine_order"), std::string::npos) << r.output;
    const std::string g = testing::read_text(dir.file("d.gcode")), h = testing::read_text(dir.file("d.hpgl"));
    if (run == 0) {
      first_g = g, first_h = h;
      continue;
    }
    EXPECT_EQ(g, first_g);
    EXPECT_EQ(h, first_h);
  }
  EXPECT_NE(first_g.find("G21\nG90\n"), std::string::npos);
  EXPECT_NE(first_g.find("\nM0\n"), std::string::npos) << "the tone layer's pen 2 needs a pause";
  EXPECT_NE(first_h.find("SP2;"), std::string::npos);
  const std::string svg = testing::read_text(dir.file("d.svg"));
  EXPECT_NE(svg.find("width=\"210mm\" height=\"297mm\""), std::string::npos);
  EXPECT_NE(svg.find("<g id=\"pen2\" inkscape:groupmode=\"layer\" inkscape:label=\"2 tone\">"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#236\""), std::string::npos);
  const std::string record = testing::read_text(dir.file("d.settings.json"));
  EXPECT_NE(record.find("\"engine_order\""), std::string::npos);
  // With --hpgl the drawing is on the plotter's step, which the record keeps: drawn again from it
  // without --hpgl, it is the same SVG. Without --hpgl, no step.
  const nlohmann::json recorded = nlohmann::json::parse(record);
  EXPECT_DOUBLE_EQ(recorded["style"]["plotter"]["step_mm"].get<double>(), 0.025);
  ASSERT_EQ(testing::run_cli("render -q --default --resolution 128 --settings " + dir.file("d.settings.json") + " -o " +
                             dir.file("again.svg")).exit_code, 0);
  EXPECT_EQ(testing::read_text(dir.file("again.svg")), svg);
  ASSERT_EQ(testing::run_cli("render -q --default --resolution 128 --style hatch --settings " + settings + " -o " +
                             dir.file("off.svg")).exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(testing::read_text(dir.file("off.settings.json")))["style"]["plotter"]["step_mm"], 0);
  EXPECT_NE(testing::read_text(dir.file("off.svg")), svg) << "off the step, the marks are where the engine put them";

  // One file per layer on request.
  const testing::CommandResult r = testing::run_cli("render -q --default --resolution 64 -o " + dir.file("e.svg") + " --gcode " +
                                                    dir.file("e.gcode") + " --gcode-per-layer");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("e-tone.gcode")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("e-contour.gcode")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("e.gcode")));
}

TEST(PlotFiles, BadPenPageAndPlotterSettingsNameTheirJsonPath) {
  struct Bad {
    const char* style;
    const char* path;
  };
  const Bad cases[] = {
      {R"({"pens": {"tone": {"color": "red"}}})", "style.pens.tone.color"},
      {R"({"pens": {"contour": {"number": 9}}})", "style.pens.contour.number"},
      {R"({"pens": {"texture": {"width_mm": -1}}})", "style.pens.texture.width_mm"},
      {R"({"pens": {"ink": {}}})", "style.pens"},
      {R"({"page": {"paper": "A9"}})", "style.page.paper"},
      {R"({"page": {"paper": "custom"}})", "style.page.paper"},
      {R"({"page": {"paper": "A5", "width_mm": 300}})", "style.page.width_mm"},
      {R"({"page": {"paper": "A5", "margin_mm": 200}})", "style.page.margin_mm"},
      {R"({"plotter": {"gcode": {"pen_up": "M5 ; up"}}})", "style.plotter.gcode.pen_up"},
      {R"({"plotter": {"gcode": {"lift": "z", "z_up_mm": -1}}})", "style.plotter.gcode.z_up_mm"},
      {R"({"plotter": {"pen_down_speed_mm_s": 0}})", "style.plotter.pen_down_speed_mm_s"},
      {R"({"plotter": {"step_mm": 2}})", "style.plotter.step_mm"},
      {R"({"plotter": {"step_mm": "fine"}})", "style.plotter.step_mm"},
  };
  TempDir dir;
  for (const Bad& c : cases) {
    SCOPED_TRACE(c.style);
    testing::write_text(dir.file("s.json"), std::string(R"({"style": )") + c.style + "}");
    const testing::CommandResult r = testing::run_cli("render -q --default --resolution 32 --settings " + dir.file("s.json") + " -o " +
                                                      dir.file("out.svg") + " --gcode " + dir.file("out.gcode"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(c.path), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.svg")));
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.gcode")));
  }
}

}  // namespace
}  // namespace inkmat
