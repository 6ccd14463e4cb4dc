// Drawing output (output/drawing_writer.h): SVG with the four named Inkscape layers, page size
// and pen in millimetres, byte-identical for the same drawing; PDF; PNG of black ink on white.
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/output/drawing_writer.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::well_formed_xml;

Drawing sample_drawing() {
  Drawing d;
  d.width = 200;
  d.height = 100;
  for (const std::string& id : drawing_layer_ids()) d.layers.push_back({id, {}, {}});
  d.layers[0].strokes.push_back({{{20, 20}, {180, 20}, {180, 80}, {20, 80}}, true});  // contour box
  d.layers[1].strokes.push_back({{{40, 50}, {160, 50}}, false});                       // texture line
  d.layers[2].dots = {{60.25, 30.5}, {70, 30}, {80, 30}};                              // tone stipples
  d.layers[3].strokes.push_back({{{150, 35}, {155, 40}, {150, 45}}, false});            // highlight mark
  return d;
}

TEST(DrawingSvg, IsWellFormedWithTheFourInkscapeLayersInOrder) {
  const std::string svg = drawing_to_svg(sample_drawing(), {});
  std::string why;
  EXPECT_TRUE(well_formed_xml(svg, why)) << why;
  std::size_t last = 0;
  for (const std::string& id : drawing_layer_ids()) {
    const std::string g = "<g id=\"" + id + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + id + "\"";
    const std::size_t at = svg.find(g);
    ASSERT_NE(at, std::string::npos) << id;
    EXPECT_GT(at, last) << id << " out of order";
    last = at;
  }
  EXPECT_NE(svg.find("xmlns:inkscape="), std::string::npos);
}

TEST(DrawingSvg, PageAndPenAreInMillimetres) {
  const Drawing d = sample_drawing();
  PageSettings page;
  page.width_mm = 100;
  page.pen_width_mm = 0.5;
  const std::string svg = drawing_to_svg(d, page);
  EXPECT_NE(svg.find("width=\"100mm\" height=\"50mm\" viewBox=\"0 0 200 100\""), std::string::npos) << svg.substr(0, 400);
  // 0.5 mm pen at 0.5 mm per pixel = 1 px; dots have the pen's diameter.
  EXPECT_NE(svg.find("stroke-width=\"1\""), std::string::npos);
  EXPECT_NE(svg.find("<circle cx=\"60.25\" cy=\"30.5\" r=\"0.5\"/>"), std::string::npos);
  // The default page puts the larger side at 200 mm.
  EXPECT_DOUBLE_EQ(mm_per_pixel(d, {}), 1.0);
  EXPECT_DOUBLE_EQ(pen_width_px(d, page), 1.0);
}

TEST(DrawingSvg, CountsEveryMark) {
  const std::string svg = drawing_to_svg(sample_drawing(), {});
  const auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t i = 0; (i = svg.find(what, i)) != std::string::npos; ++i) ++n;
    return n;
  };
  EXPECT_EQ(count("<path "), 3u);
  EXPECT_EQ(count("<circle "), 3u);
  EXPECT_NE(svg.find("M20 20 L180 20 L180 80 L20 80 Z"), std::string::npos);
}

TEST(DrawingSvg, SameDrawingGivesIdenticalBytesAndNonFinitePointsAreSkipped) {
  TempDir dir;
  Drawing d = sample_drawing();
  write_svg(d, {}, dir.file("a.svg"));
  write_svg(d, {}, dir.file("b.svg"));
  EXPECT_EQ(testing::read_text(dir.file("a.svg")), testing::read_text(dir.file("b.svg")));
  d.layers[2].dots.push_back({std::nan(""), 3});
  const std::string svg = drawing_to_svg(d, {});
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(DrawingPng, DefaultsToOnePixelPerDrawingPixelWithBlackInkOnWhite) {
  TempDir dir;
  const Drawing d = sample_drawing();
  PageSettings page;
  page.pen_width_mm = 2;  // 2 px at the default 1 mm per pixel
  write_drawing_png(d, page, dir.file("d.png"));
  const Image img = read_image(dir.file("d.png"));
  ASSERT_EQ(img.width(), 200);
  ASSERT_EQ(img.height(), 100);
  EXPECT_LT(img.at(100, 50, 0), 0.1f);   // on the texture line
  EXPECT_LT(img.at(100, 20, 0), 0.1f);   // on the contour
  EXPECT_LT(img.at(70, 30, 0), 0.5f);    // a stipple
  EXPECT_GT(img.at(100, 65, 0), 0.99f);  // paper
  EXPECT_GT(img.at(5, 5, 0), 0.99f);     // outside everything
}

TEST(DrawingPng, DpiScalesThePage) {
  TempDir dir;
  PageSettings page;
  page.width_mm = 25.4 * 2;  // 2 inches wide
  write_drawing_png(sample_drawing(), page, dir.file("d.png"), 150);
  const Image img = read_image(dir.file("d.png"));
  EXPECT_EQ(img.width(), 300);
  EXPECT_EQ(img.height(), 150);
}

TEST(DrawingPdf, WritesAPdfOfThePageSize) {
  TempDir dir;
  PageSettings page;
  page.width_mm = 100;
  write_pdf(sample_drawing(), page, dir.file("d.pdf"));
  const std::string pdf = testing::read_text(dir.file("d.pdf"));
  ASSERT_TRUE(pdf.starts_with("%PDF-")) << pdf.substr(0, 20);
  // 100 x 50 mm = 283.46 x 141.73 pt.
  // (Parsed by hand: std::regex trips a false -Wmaybe-uninitialized in g++ 12 under the sanitizers.)
  const std::size_t at = pdf.find("MediaBox [");
  ASSERT_NE(at, std::string::npos) << "no MediaBox";
  std::istringstream box(pdf.substr(at + 10, 64));
  double x0 = -1, y0 = -1, x1 = 0, y1 = 0;
  box >> x0 >> y0 >> x1 >> y1;
  EXPECT_EQ(x0, 0);
  EXPECT_EQ(y0, 0);
  EXPECT_NEAR(x1, 100 / 25.4 * 72, 0.01);
  EXPECT_NEAR(y1, 50 / 25.4 * 72, 0.01);
}

TEST(DrawingOutput, UnwritablePathThrowsInputErrorAndLeavesNothing) {
  TempDir dir;
  const std::string bad = dir.file("missing-folder/x");
  EXPECT_THROW(write_svg(sample_drawing(), {}, bad + ".svg"), std::exception);
  EXPECT_THROW(write_pdf(sample_drawing(), {}, bad + ".pdf"), InputError);
  EXPECT_THROW(write_drawing_png(sample_drawing(), {}, bad + ".png"), InputError);
  EXPECT_FALSE(fs::exists(dir.file("missing-folder")));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace inkmat
