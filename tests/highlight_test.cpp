// Highlights (issue 17; ink/highlight.h, ink/highlight_quality.h, gallery/highlight_series.h):
// the local contrast on analytic maps, the small-highlight rule, and the whole pipeline on a
// series of lobes under a sun and a dim probe — every photoreal highlight drawn, nothing
// drawn where there is none, hole area in order with rho_s and n.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/reports/highlight_series.h>
#include <inkmat/ink/engine.h>
#include <inkmat/ink/highlight.h>

#include "test_support.h"

namespace inkmat {
namespace {

// Small highlights' outlines: the edge of the union of their widened clear disks.
SmallHighlight outlined(Vec2 peak, double clear) {
  SmallHighlight h;
  h.peak = peak;
  h.clear_radius_px = clear;
  h.outline = true;
  return h;
}

// Distance from p to the union's boundary, signed: negative inside some disk.
double union_distance(const std::vector<SmallHighlight>& small, double pen, const Vec2& p) {
  double d = 1e300;
  for (const SmallHighlight& h : small)
    if (h.outline) d = std::min(d, length(p - h.peak) - (h.clear_radius_px + 0.5 * pen));
  return d;
}

TEST(SmallHighlightOutlines, OverlappingClearAreasGetOneOutlineRoundTheirUnion) {
  const double pen = 2;
  // Apart: a ring each, every point on its circle.
  const std::vector<SmallHighlight> apart{outlined({20, 20}, 5), outlined({60, 20}, 5)};
  const std::vector<Polyline> two = small_highlight_outlines(apart, pen);
  ASSERT_EQ(two.size(), 2u);
  for (const Polyline& l : two) {
    EXPECT_TRUE(l.closed);
    for (const Vec2& p : l.points) EXPECT_NEAR(union_distance(apart, pen, p), 0, 1e-9);
  }
  // Three in a chain (each overlapping the next), one not outlined, and one inside another:
  // one closed outline, on the union's edge and never inside a disk; no ring for the others.
  SmallHighlight plain = outlined({100, 100}, 6);
  plain.outline = false;
  const std::vector<SmallHighlight> chain{outlined({20, 20}, 5), outlined({28, 22}, 5), outlined({36, 20}, 6),
                                          outlined({29, 21}, 1), plain};
  const std::vector<Polyline> one = small_highlight_outlines(chain, pen);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].closed);
  double min_x = 1e9, max_x = -1e9;
  for (const Vec2& p : one[0].points) {
    EXPECT_NEAR(union_distance(chain, pen, p), 0, 1e-6);
    min_x = std::min(min_x, p.x);
    max_x = std::max(max_x, p.x);
  }
  EXPECT_NEAR(min_x, 20 - 6, 0.5);  // round all three
  EXPECT_NEAR(max_x, 36 + 7, 0.5);
  // Points about a pen apart along the outline, none jumping across the union.
  for (std::size_t k = 0; k < one[0].points.size(); ++k)
    EXPECT_LT(length(one[0].points[(k + 1) % one[0].points.size()] - one[0].points[k]), 1.5 * pen);
  EXPECT_TRUE(small_highlight_outlines({plain}, pen).empty());
  // A patch of sparkles (a 5 x 5 grid, each clear area 1.6 spacings from the next): no rings;
  // two of them: a ring each; three in a row: a patch too; three 2.4 spacings apart: rings.
  for (const auto& [pitch, rings_of_three] : {std::pair{20.0, 0u}, std::pair{24.0, 3u}}) {
    std::vector<SmallHighlight> patch;
    for (int gy = 0; gy < 5; ++gy)
      for (int gx = 0; gx < 5; ++gx) patch.push_back(outlined({100 + pitch * gx, 100 + pitch * gy}, 5));
    EXPECT_EQ(small_highlight_outlines(patch, pen).size(), rings_of_three == 0 ? 0u : 25u) << "pitch " << pitch;
    EXPECT_EQ(small_highlight_outlines({patch[0], patch[1]}, pen).size(), 2u);
    EXPECT_EQ(small_highlight_outlines({patch[0], patch[1], patch[2]}, pen).size(), rings_of_three) << "pitch " << pitch;
  }
  // Six round a gap: the outer outline, and the gap's own outline (the other way round) only
  // when it is wider than a disk of two pens.
  // (Disks of radius 6 at 8 and 11 from the centre leave gaps of 14 and 98 px², against 50.)
  for (const auto& [spread, loops_expected] : {std::pair{8.0, 1u}, std::pair{11.0, 2u}}) {
    std::vector<SmallHighlight> ring;
    for (int k = 0; k < 6; ++k)
      ring.push_back(outlined(Vec2{50, 50} + Vec2{std::cos(k * kPi / 3), std::sin(k * kPi / 3)} * spread, 5));
    const std::vector<Polyline> loops = small_highlight_outlines(ring, pen);
    EXPECT_EQ(loops.size(), loops_expected) << "spread " << spread;
    for (const Polyline& l : loops) {
      EXPECT_TRUE(l.closed);
      for (const Vec2& p : l.points) EXPECT_NEAR(union_distance(ring, pen, p), 0, 1e-6);
    }
  }
}

constexpr int kMap = 200;

Image constant(float v) { return Image::gray(kMap, kMap, v); }

// A Gaussian spot of `amplitude` and `sigma` px at (cx, cy), on zero.
Image spot(double amplitude, double sigma, double cx = 100, double cy = 100) {
  Image s = constant(0);
  for (int y = 0; y < kMap; ++y)
    for (int x = 0; x < kMap; ++x) {
      const double r2 = (x + 0.5 - cx) * (x + 0.5 - cx) + (y + 0.5 - cy) * (y + 0.5 - cy);
      s.at(x, y) = static_cast<float>(amplitude * std::exp(-r2 / (2 * sigma * sigma)));
    }
  return s;
}

double area_above(const Image& k, double t) {
  double n = 0;
  for (std::size_t i = 0; i < k.pixel_count(); ++i) n += static_cast<double>(k.data()[i]) >= t ? 1 : 0;
  return n;
}

// farther_from_edge answers as the whole view's distance transform does, pixel by pixel, on
// masks with holes, a frame-touching part and an empty mask, at limits round the distances.
TEST(HighlightContrast, FartherFromEdgeAgreesWithTheDistanceTransform) {
  const int w = 61, h = 47;
  Image blobs = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double a = std::hypot(x - 25.0, y - 22.0), b = std::hypot(x - 55.0, y - 5.0);
      blobs.at(x, y) = (a < 20 && std::hypot(x - 30.0, y - 20.0) > 4) || b < 9 ? 1.0f : 0.0f;
    }
  for (const bool whole : {false, true}) {
    const Image m = whole ? Image() : blobs;
    const Image d = distance_to_edge(m, w, h);
    int checked = 0;
    for (double limit : {-1.0, 0.0, 0.99, 1.0, 1.5, 2.2360679, 3.0, 4.5, 7.07, 12.0, 30.0, 80.0})
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool expected = static_cast<double>(d.at(x, y)) > limit;
          ASSERT_EQ(farther_from_edge(m, w, h, x, y, limit), expected) << x << "," << y << " limit " << limit << " distance " << d.at(x, y);
          ++checked;
        }
    EXPECT_EQ(checked, 12 * w * h);
  }
}

TEST(HighlightContrast, DiffuseSurfaceHasNone) {
  // A diffuse gradient (the lit side of a sphere, say) and no specular: no contrast anywhere.
  Image d = constant(0);
  for (int y = 0; y < kMap; ++y)
    for (int x = 0; x < kMap; ++x) d.at(x, y) = static_cast<float>(0.2 + 0.7 * std::sin(kPi * x / kMap));
  const HighlightContrast c = highlight_contrast(d, constant(0), constant(0), constant(1), kMap);
  for (std::size_t i = 0; i < c.untextured.pixel_count(); ++i) ASSERT_LE(c.untextured.data()[i], 0.0f);
  EXPECT_TRUE(contrast_regions(c.untextured, constant(1), 0.01).empty());
}

TEST(HighlightContrast, SharpSpotStandsOutByItsOwnAmplitude) {
  // A sharp spot on a flat surface: its contrast at the peak is its specular, far off it none.
  const Image s = spot(0.12, 3);
  const HighlightContrast c = highlight_contrast(constant(0.8), s, s, constant(1), kMap);
  EXPECT_NEAR(c.untextured.at(100, 100), 0.12 * std::exp(-0.5 / 9), 0.01);
  EXPECT_NEAR(c.untextured.at(20, 20), 0.0, 0.005);
  // A faint highlight on a light surface is a highlight (the old absolute 0.3 never saw it).
  EXPECT_EQ(contrast_regions(c.untextured, constant(1), 0.1).size(), 1u);
}

TEST(HighlightContrast, AWideFlatPlateauIsNotHollow) {
  // A window's reflection: a flat disc of specular, its edge softened by the lobe, wider than
  // half the background window (0.12 R = 24 px here). The median inside it is the plateau
  // itself; the background from the surface round it (specular under 0.05) keeps it whole,
  // less what the plateau's soft rim adds to that surface.
  Image s = constant(0);
  for (int y = 0; y < kMap; ++y)
    for (int x = 0; x < kMap; ++x)
      s.at(x, y) = static_cast<float>(0.3 / (1 + std::exp((std::hypot(x + 0.5 - 100, y + 0.5 - 100) - 22) / 1.5)));
  const HighlightContrast c = highlight_contrast(constant(0.5), s, s, constant(1), kMap);
  EXPECT_NEAR(c.untextured.at(100, 100), 0.3, 0.05);
  EXPECT_NEAR(c.untextured.at(100, 85), 0.3, 0.05);
  const double disc = kPi * 22 * 22;
  EXPECT_GT(area_above(c.untextured, 0.15), 0.85 * disc);
  EXPECT_LT(area_above(c.untextured, 0.15), 1.1 * disc);
}

TEST(HighlightContrast, AreaRisesWithAmplitudeAndNeverExceedsTheSpecular) {
  double last = -1;
  for (double a : {0.12, 0.2, 0.4, 0.8}) {
    const Image s = spot(a, 6);
    const double area = area_above(highlight_contrast(constant(0.5), s, s, constant(1), kMap).untextured, 0.1);
    EXPECT_GT(area, last) << "amplitude " << a;
    last = area;
  }
  // A sheen much wider than the window rises little above the object round it: its
  // highlight is at most a small core, not the whole sheen the absolute rule would take.
  const Image sheen = spot(0.3, 60);
  const HighlightContrast c = highlight_contrast(constant(0.4), sheen, sheen, constant(1), kMap);
  for (std::size_t i = 0; i < sheen.pixel_count(); ++i) ASSERT_LE(c.untextured.data()[i], sheen.data()[i] + 1e-6f);
  EXPECT_LT(area_above(c.untextured, 0.1), 0.25 * area_above(sheen, 0.1));
}

TEST(HighlightContrast, TexturedContrastSharesTheUntexturedBackground) {
  const Image su = spot(0.3, 5), st = spot(0.3, 5, 130, 100);
  const HighlightContrast c = highlight_contrast(constant(0.5), su, st, constant(1), kMap);
  for (int x : {100, 115, 130})
    EXPECT_NEAR(c.textured.at(x, 100) - c.untextured.at(x, 100), st.at(x, 100) - su.at(x, 100), 0.01);
}

TEST(SmallHighlights, ASpotSmallerThanItsMarksKeepsAClearAreaAndIsOutlinedOnLightTones) {
  const Image s = spot(0.3, 1.5);
  const auto spacing = [](double coverage) { return 4 / std::sqrt(std::max(coverage, 1e-3)); };
  for (float tone : {0.85f, 0.4f}) {
    const Image d = constant(tone);
    const HighlightContrast c = highlight_contrast(d, s, s, constant(1), kMap);
    const std::vector<SmallHighlight> small = small_highlights(c.untextured, d, constant(1), 0.1, spacing);
    ASSERT_EQ(small.size(), 1u) << "tone " << tone;
    EXPECT_NEAR(small[0].peak.x, 100, 1);
    EXPECT_NEAR(small[0].peak.y, 100, 1);
    EXPECT_NEAR(small[0].clear_radius_px, spacing(1 - static_cast<double>(tone)), 1e-6);
    EXPECT_EQ(small[0].outline, 1 - static_cast<double>(tone) < kOutlineBelowCoverage) << "tone " << tone;
  }
  // A large highlight is drawn by its own holes; a spot fainter than kSmallPeakAbove x the
  // threshold is not one, nor a spot on the object's edge (a rim's sheen).
  const Image big = spot(0.3, 15), faint = spot(0.06, 1.5), rim = spot(0.3, 1.5, 2, 100);
  for (const Image* m : {&big, &faint, &rim}) {
    const HighlightContrast cm = highlight_contrast(constant(0.5), *m, *m, constant(1), kMap);
    EXPECT_TRUE(small_highlights(cm.untextured, constant(0.5), constant(1), 0.1, spacing).empty());
  }
  // A faint sharp spot, below the threshold but clear of its surroundings, is one.
  const Image plastic = spot(0.08, 1.5);
  const HighlightContrast cp = highlight_contrast(constant(0.8), plastic, plastic, constant(1), kMap);
  EXPECT_EQ(small_highlights(cp.untextured, constant(0.8), constant(1), 0.1, spacing).size(), 1u);
}

// The whole pipeline on the series. Sanitized builds run a smaller view and fewer cases.
int series_size() { return testing::sanitized() ? 160 : 512; }

InkStyle style_for(InkStyle::Marks marks, InkStyle::HatchLayout layout = InkStyle::HatchLayout::flow) {
  InkStyle s;
  s.seed = 1;
  s.marks = marks;
  s.hatch_layout = layout;
  return s;
}

class HighlightSeries : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new testing::TempDir;
    probe_ = dir_->file("windows.exr");
    write_window_probe(probe_);
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static HighlightCaseResult run(const HighlightCase& c, const InkStyle& style) {
    const HighlightCaseResult r = run_highlight_case(c, series_size(), probe_, style);
    std::printf("  n %-5g rho_s %-5g: %d photoreal highlights, %d drawn; precision %.2f; holes %.4f, demarcated %.4f\n",
                c.n, c.rho_s, r.match.photoreal_regions, r.match.found_regions, r.match.precision,
                r.match.hole_fraction, r.match.enclosed_fraction);
    return r;
  }
  static testing::TempDir* dir_;
  static std::string probe_;
};
testing::TempDir* HighlightSeries::dir_ = nullptr;
std::string HighlightSeries::probe_;

std::vector<HighlightCase> cases() {
  if (!testing::sanitized()) return highlight_series();
  return {{300, 0.1, 0.5, false}, {3000, 0.1, 0.5, false}, {300, 0.03, 0.5, false}};
}

TEST_F(HighlightSeries, EveryPhotorealHighlightIsDrawnAndOnlyThere) {
  std::vector<InkStyle> styles = {style_for(InkStyle::Marks::stipple), style_for(InkStyle::Marks::hatch)};
  if (!testing::sanitized()) styles.push_back(style_for(InkStyle::Marks::hatch, InkStyle::HatchLayout::aligned));
  for (const InkStyle& style : styles) {
    int regions = 0, found = 0;
    double drawn = 0, near = 0;
    for (const HighlightCase& c : cases()) {
      const HighlightCaseResult r = run(c, style);
      regions += r.match.photoreal_regions;
      found += r.match.found_regions;
      drawn += r.match.drawn_px;
      near += r.match.drawn_near_px;
      EXPECT_GE(r.match.photoreal_regions, 1) << "the sun's highlight at n " << c.n << " rho_s " << c.rho_s;
    }
    const double recall = static_cast<double>(found) / regions, precision = near / drawn;
    std::printf("%s: %d of %d photoreal highlights drawn (%.0f%%), %.0f%% of the drawn highlight near one\n",
                style.marks == InkStyle::Marks::stipple ? "stipples" : "hatching", found, regions, 100 * recall,
                100 * precision);
    EXPECT_GE(recall, 0.9);
    EXPECT_GE(precision, 0.8);
  }
}

TEST_F(HighlightSeries, HolesGrowWithRhoSAndShrinkWithNForBroadLobes) {
  for (const InkStyle& style : {style_for(InkStyle::Marks::stipple), style_for(InkStyle::Marks::hatch)}) {
    double last = -1;
    const std::vector<double> strengths =
        testing::sanitized() ? std::vector<double>{0.03, 0.25} : std::vector<double>{0.03, 0.06, 0.12, 0.25};
    for (double rs : strengths) {
      const double holes = run({300, rs, 0.5, false}, style).match.hole_fraction;
      EXPECT_GT(holes, last) << "rho_s " << rs;
      last = holes;
    }
    last = 2;
    const std::vector<double> sharpness =
        testing::sanitized() ? std::vector<double>{30, 300} : std::vector<double>{30, 100, 300};
    for (double n : sharpness) {
      const double holes = run({n, 0.1, 0.5, false}, style).match.hole_fraction;
      EXPECT_LT(holes, last) << "n " << n;
      last = holes;
    }
  }
}

TEST_F(HighlightSeries, ALambertianSphereHasNoHighlight) {
  for (const InkStyle& style : {style_for(InkStyle::Marks::stipple), style_for(InkStyle::Marks::hatch)}) {
    const HighlightCaseResult r = run({0, 0, 0.5, true}, style);
    EXPECT_EQ(r.match.photoreal_regions, 0);
    EXPECT_EQ(r.highlight_marks, 0);
    EXPECT_EQ(r.match.drawn_px, 0);
  }
}

// The built-in materials the issue names, under the default sky.
std::string preset_scene(const std::string& preset, int size) {
  return R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [)" + std::to_string(size) + ", " +
         std::to_string(size) + R"(]}, "object": {"sphere": {"radius": 1}}, "material": {"preset": ")" + preset +
         R"("}, "lights": [{"type": "environment", "builtin": "sky"}], "render": {"supersample": 2}})";
}

TEST(HighlightPresets, SmoothPlasticPolishedMetalAndGraniteShowTheirHighlights) {
  if (testing::sanitized()) GTEST_SKIP() << "six 512² renders: the Release run covers them";
  for (const InkStyle& style : {style_for(InkStyle::Marks::stipple), style_for(InkStyle::Marks::hatch)})
    for (const char* preset : {"smooth-plastic", "polished-metal", "granite"}) {
      const HighlightCaseResult r = run_highlight_scene(preset_scene(preset, 512), style);
      std::printf("%s %s: %d of %d photoreal highlights drawn; the brightest spot (%.3f over its median) %s\n", preset,
                  style.marks == InkStyle::Marks::stipple ? "stipples" : "hatching", r.match.found_regions,
                  r.match.photoreal_regions, r.photoreal_brightest_excess, r.match.brightest_drawn ? "drawn" : "not drawn");
      // smooth-plastic's reflection of the sun stands out by less than the series' 0.1 (about
      // 0.075): no region by that measure, and it must still be drawn, as a small highlight.
      EXPECT_GT(r.photoreal_brightest_excess, 0.05) << preset;
      EXPECT_TRUE(r.match.brightest_drawn) << preset;
      // Granite's sparkle: dozens of tiny regions, a few of them under the texture marks'
      // clearance (docs/BENCHMARKS.md).
      if (r.match.photoreal_regions > 0) {
        EXPECT_GE(r.match.recall, std::string(preset) == "granite" ? 0.9 : 1.0) << preset;
      }
    }
}

TEST(HighlightEvalCli, BadOutputsAreRefusedBeforeAnyRender) {
  testing::TempDir dir;
  const std::string file = dir.file("not-a-folder");
  testing::write_text(file, "x");
  const testing::CommandResult figures = testing::run_cli("eval --highlights --figures " + file);
  EXPECT_EQ(figures.exit_code, 2) << figures.output;
  EXPECT_NE(figures.output.find("--figures"), std::string::npos) << figures.output;
  const testing::CommandResult json = testing::run_cli("eval --highlights --json " + dir.file("missing/x.json"));
  EXPECT_EQ(json.exit_code, 2) << json.output;
  EXPECT_NE(json.output.find("--json"), std::string::npos) << json.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing")));
}

}  // namespace
}  // namespace inkmat
