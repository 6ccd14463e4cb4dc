// The pen-and-ink engine as a whole (ink/engine.h, ink/style.h): the gloss step's counts and
// direction, marks only on the object, §5.4's clearance from texture marks, stipple density
// against tone, the warp's alpha, seeds and the SVG, the style's round trip and errors, and
// `inkmat render` / `inkmat draw` end to end.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/parallel.h>
#include <inkmat/ink/engine.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/ink/highlight.h>
#include <inkmat/ink/style.h>
#include <inkmat/ink/warp.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

namespace fs = std::filesystem;
using testing::run_cli;
using testing::TempDir;
using testing::write_text;

// A glossy, bumpy sphere: highlights, texture and tone in one small view.
std::string scene_text(int size) {
  return R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [)" + std::to_string(size) + ", " +
         std::to_string(size) + R"(]},
    "object": {"sphere": {"radius": 1}},
    "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.35,
                          "lobes": [{"cxy": -1, "cz": 1, "n": 300, "rho_s": 0.25}]},
                 "normal_map": {"procedural": "fbm", "size": 256, "frequency": 6, "amplitude": 20, "seed": 3},
                 "uv_scale": [2, 1]},
    "lights": [{"type": "environment", "builtin": "sky"}]})";
}

int view_size() { return testing::sanitized() ? 160 : 256; }

const Abstraction& bumpy() {
  static const Abstraction a = [] {
    const Scene s = load_scene_json(scene_text(view_size()), "engine_test.json", "");
    return compute_abstraction(s, render_gbuffer(s));
  }();
  return a;
}

InkStyle stipple_style(std::uint64_t seed = 1) {
  InkStyle s;
  s.seed = seed;
  return s;
}
InkStyle hatch_style(std::uint64_t seed = 1) {
  InkStyle s = stipple_style(seed);
  s.marks = InkStyle::Marks::hatch;
  return s;
}
InkStyle aligned_hatch_style(std::uint64_t seed = 1) {
  InkStyle s = hatch_style(seed);
  s.hatch_layout = InkStyle::HatchLayout::aligned;
  return s;
}

bool on_mask(const Image& mask, const Vec2& p) {
  const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
  return x >= 0 && y >= 0 && x < mask.width() && y < mask.height() && mask.at(x, y) >= 0.5f;
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

double distance_to_lines(const Vec2& p, const std::vector<Polyline>& lines) {
  double best = std::numeric_limits<double>::infinity();
  for (const Polyline& l : lines)
    for (std::size_t i = 0; i + 1 < l.points.size(); ++i) best = std::min(best, segment_distance(p, l.points[i], l.points[i + 1]));
  return best;
}

const DrawingLayer& layer(const Drawing& d, const std::string& id) {
  for (const DrawingLayer& l : d.layers)
    if (l.id == id) return l;
  throw std::runtime_error("no layer " + id);
}

TEST(Engine, DrawsTheFourLayersWithEveryKindOfMark) {
  InkStats stats;
  const Drawing d = draw_ink(bumpy(), stipple_style(), &stats);
  ASSERT_EQ(d.layers.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(d.layers[i].id, drawing_layer_ids()[i]);
  EXPECT_FALSE(layer(d, "contour").strokes.empty());
  EXPECT_FALSE(layer(d, "tone").dots.empty());
  EXPECT_GT(stats.prototype_lines, 0);
  EXPECT_GT(stats.texture_marks, 0);
  EXPECT_GT(stats.highlight_marks, 0);
  EXPECT_GT(stats.texture_scale, 0);
}

TEST(Engine, FreeingTheMapsAsTheDrawingGoesChangesNothingButTheMaps) {
  // draw_ink_releasing_maps frees the view maps once read (what `inkmat render` does at every
  // size): the same drawing, every layout, every gloss method; the measures, mask and normals
  // are left, and the stippled drawing also frees uv.
  for (InkStyle style : {stipple_style(3), hatch_style(3)})
    for (const auto gloss : {InkStyle::GlossMethod::swap, InkStyle::GlossMethod::plain, InkStyle::GlossMethod::none})
      for (const auto layout : {InkStyle::HatchLayout::flow, InkStyle::HatchLayout::aligned}) {
        if (style.marks == InkStyle::Marks::stipple && layout == InkStyle::HatchLayout::aligned) continue;
        style.gloss = gloss;
        style.hatch_layout = layout;
        InkStats kept_stats, freed_stats;
        const Drawing kept = draw_ink(bumpy(), style, &kept_stats);
        Abstraction given_up = bumpy();
        const Drawing freed = draw_ink_releasing_maps(given_up, style, &freed_stats);
        EXPECT_EQ(freed, kept) << to_string(style.marks) << " gloss " << static_cast<int>(gloss);
        EXPECT_EQ(freed_stats.tone_marks, kept_stats.tone_marks);
        EXPECT_TRUE(given_up.tone.empty() && given_up.specular_textured.empty() && given_up.specular_untextured.empty());
        EXPECT_EQ(given_up.uv.empty(), style.marks == InkStyle::Marks::stipple);
        EXPECT_EQ(given_up.mask, bumpy().mask);
        EXPECT_EQ(given_up.normal, bumpy().normal);
        EXPECT_EQ(given_up.sharpness, bumpy().sharpness);
      }
}

// A low highlight threshold: the bumpy sphere's sun is a small spot, and its sky's reflection
// stands out from the sphere round it by a few hundredths; at 0.02 both are highlight.
InkStyle low_threshold(InkStyle s) {
  s.highlight_threshold = 0.02;
  return s;
}

TEST(Engine, RemovesExactlyTheLabelledCountOfMarksAndLabelsTheUntexturedHighlight) {
  for (const InkStyle& style : {low_threshold(stipple_style()), low_threshold(hatch_style()), low_threshold(aligned_hatch_style())}) {
    InkStages st;
    InkStats stats;
    draw_ink(bumpy(), style, &stats, &st);
    // The untextured highlight's contrast (ink/highlight.h), as the engine computed it.
    const HighlightContrast& c = st.highlight;
    ASSERT_EQ(c.untextured.width(), bumpy().mask.width());
    int over_highlight = 0, labelled = 0;
    for (std::size_t i = 0; i < st.marks.size(); ++i) {
      const Vec2& m = st.marks[i];
      const double x = m.x - 0.5, y = m.y - 0.5;
      const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
      const double fx = x - x0, fy = y - y0;
      const Image& k = c.untextured;
      auto at = [&](int xx, int yy) {
        return static_cast<double>(k.at(std::clamp(xx, 0, k.width() - 1), std::clamp(yy, 0, k.height() - 1)));
      };
      const double v = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
      // Each mark's own threshold (soft highlight edges, gloss_swap.h), as the engine seeds it.
      const bool over = v > mark_highlight_threshold(style.highlight_threshold, style.highlight_softness, st.highlight_seed, i);
      over_highlight += over ? 1 : 0;
      const bool label = st.gloss.initial[i] == MarkLabel::highlight;
      labelled += label ? 1 : 0;
      EXPECT_TRUE(!over || label) << "mark " << i << " over the untextured highlight is not labelled";
    }
    const int removed = static_cast<int>(std::count(st.gloss.keep.begin(), st.gloss.keep.end(), false));
    EXPECT_GT(over_highlight, 20) << to_string(style.marks);
    EXPECT_EQ(removed, labelled) << to_string(style.marks);
    EXPECT_EQ(stats.highlight_marks, labelled);
    EXPECT_GT(stats.swaps, 0);
  }
}

TEST(Engine, SwapSendsHighlightMarksWhereTheTexturedHighlightIsBrighter) {
  InkStages st;
  draw_ink(bumpy(), low_threshold(stipple_style()), nullptr, &st);
  const Abstraction& a = bumpy();
  auto positive = [&](const std::vector<MarkLabel>& labels) {
    int n = 0;
    for (std::size_t i = 0; i < st.marks.size(); ++i) {
      if (labels[i] != MarkLabel::highlight) continue;
      const int x = static_cast<int>(st.marks[i].x), y = static_cast<int>(st.marks[i].y);
      n += a.specular_textured.at(x, y) > a.specular_untextured.at(x, y) ? 1 : 0;
    }
    return n;
  };
  const int before = positive(st.gloss.initial), after = positive(st.gloss.swapped);
  EXPECT_GT(after, before + st.gloss.swaps / 2) << "before " << before << ", after " << after;
  EXPECT_EQ(std::count(st.gloss.initial.begin(), st.gloss.initial.end(), MarkLabel::highlight),
            std::count(st.gloss.swapped.begin(), st.gloss.swapped.end(), MarkLabel::highlight));
}

TEST(Engine, NoToneTextureOrHighlightMarkOffTheObject) {
  for (const InkStyle& style : {stipple_style(), hatch_style(), aligned_hatch_style()}) {
    const Drawing d = draw_ink(bumpy(), style);
    const Image& mask = bumpy().mask;
    for (const std::string id : {"texture", "tone", "highlight"}) {
      const DrawingLayer& l = layer(d, id);
      for (const Vec2& p : l.dots) EXPECT_TRUE(on_mask(mask, p)) << id << " dot " << p.x << "," << p.y;
      for (const Polyline& s : l.strokes)
        for (const Vec2& p : s.points) ASSERT_TRUE(on_mask(mask, p)) << id << " point " << p.x << "," << p.y;
    }
  }
}

TEST(Engine, ToneMarksKeepTheToneDependentClearanceFromTextureMarks) {
  for (const InkStyle& style : {stipple_style(), hatch_style(), aligned_hatch_style()}) {
    InkStages st;
    InkStats stats;
    const Drawing d = draw_ink(bumpy(), style, &stats, &st);
    ASSERT_FALSE(st.texture_lines.empty());
    EXPECT_GT(stats.clipped_by_texture, 0) << "the test needs marks near texture";
    auto tone_at = [&](const Vec2& p) {
      const int x = std::clamp(static_cast<int>(p.x), 0, st.coverage_target.width() - 1);
      const int y = std::clamp(static_cast<int>(p.y), 0, st.coverage_target.height() - 1);
      return 1.0 - static_cast<double>(st.coverage_target.at(x, y));
    };
    const DrawingLayer& tone = layer(d, "tone");
    std::vector<Vec2> points = tone.dots;
    for (const Polyline& s : tone.strokes) points.insert(points.end(), s.points.begin(), s.points.end());
    ASSERT_FALSE(points.empty());
    for (const Vec2& p : points) {
      const double need = texture_clearance_px(tone_at(p), style, stats.pen_width_px, stats.resolution_px);
      ASSERT_GE(distance_to_lines(p, st.texture_lines), need - 1e-6) << to_string(style.marks) << " at " << p.x << "," << p.y;
    }
  }
}

TEST(Engine, ClearanceRisesWithToneAndPen) {
  const InkStyle s = stipple_style();
  EXPECT_LT(texture_clearance_px(0.2, s, 2, 512), texture_clearance_px(0.6, s, 2, 512));
  EXPECT_LT(texture_clearance_px(0.5, s, 2, 512), texture_clearance_px(0.5, s, 3, 512));
  InkStyle none = s;
  none.texture_gap = 0;
  EXPECT_DOUBLE_EQ(texture_clearance_px(0.5, none, 2, 512), 2.0);
}

// A synthetic abstraction: a flat, untextured square whose tone rises from left to right.
Abstraction ramp(int w, int h) {
  Abstraction a;
  a.tone = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) a.tone.at(x, y) = static_cast<float>(0.1 + 0.85 * (x + 0.5) / w);
  a.specular_textured = Image::gray(w, h);
  a.specular_untextured = Image::gray(w, h);
  a.mask = Image::gray(w, h, 1.0f);
  a.normal = Image(w, h, {"X", "Y", "Z"});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) a.normal.at(x, y, 2) = 1;
  a.uv = Image(w, h, {"U", "V"});
  return a;
}

TEST(Engine, StippleDensityFallsMonotonicallyAsToneRises) {
  const int w = 400, h = 160, bands = 8;
  InkStyle s = stipple_style();
  s.contour = false;
  const Drawing d = draw_ink(ramp(w, h), s);
  std::vector<int> count(bands, 0);
  for (const Vec2& p : layer(d, "tone").dots) ++count[std::clamp(static_cast<int>(p.x * bands / w), 0, bands - 1)];
  for (int b = 1; b < bands; ++b) EXPECT_LT(count[b], count[b - 1]) << "band " << b;
  EXPECT_GT(count[0], 4 * count[bands - 1]);
}

TEST(Engine, HatchSpacingFollowsOmegaDist) {
  const int w = 240, h = 200;
  for (double tone : {0.4, 0.7}) {
    Abstraction a = ramp(w, h);
    for (float& v : a.tone.data()) v = static_cast<float>(tone);
    InkStyle s = hatch_style();
    s.hatch_layout = InkStyle::HatchLayout::aligned;  // the paper's law; the flow layout's is in flow_hatch_test
    s.contour = false;
    InkStats stats;
    const Drawing d = draw_ink(a, s, &stats);
    HatchOptions o;
    o.pen_width_px = stats.pen_width_px;
    o.resolution_px = stats.resolution_px;
    o.spacing_fraction = s.hatch_spacing_fraction;
    const double expected = hatch_spacing_px(tone, o);
    // Mean spacing of vertical lines: the area over the total length of line.
    double length = 0;
    for (const Polyline& st : layer(d, "tone").strokes) length += polyline_length({st.points, false});
    ASSERT_GT(length, 0);
    const double spacing = w * h / length;
    EXPECT_NEAR(spacing, expected, 0.12 * expected) << "tone " << tone;
    EXPECT_NEAR(expected, s.hatch_spacing_fraction * stats.resolution_px * hatch_normalized_tone(tone, o), 1e-9);
  }
}

TEST(Engine, WarpAlphaVanishesFacingTheViewerAndOnTheSilhouette) {
  EXPECT_DOUBLE_EQ(warp_alpha(0, 100), 0);
  EXPECT_DOUBLE_EQ(warp_alpha(1, 100), 0);
  EXPECT_DOUBLE_EQ(warp_alpha(-1, 100), 0);
  EXPECT_NEAR(warp_alpha(0.5, 100), 100.0 / 16, 1e-12);
  EXPECT_GT(warp_alpha(0.5, 100), warp_alpha(0.2, 100));
  EXPECT_GT(warp_alpha(0.5, 100), warp_alpha(0.8, 100));
}

TEST(Engine, SameSeedGivesIdenticalSvgAnotherSeedADifferentOne) {
  for (const InkStyle& style : {stipple_style(5), hatch_style(5), aligned_hatch_style(5)}) {
    const std::string a = drawing_to_svg(draw_ink(bumpy(), style), style.page);
    const std::string b = drawing_to_svg(draw_ink(bumpy(), style), style.page);
    InkStyle other = style;
    other.seed = 6;
    const std::string c = drawing_to_svg(draw_ink(bumpy(), other), style.page);
    EXPECT_EQ(a, b) << to_string(style.marks);
    EXPECT_NE(a, c) << to_string(style.marks);
  }
}

TEST(Engine, OneThreadAndTwoThreadsGiveByteIdenticalOutput) {
  // The whole pipeline (render, abstraction, stipple and hatch), run from scratch under a cap
  // of one thread and of two: every parallel loop's result must not depend on the count.
  struct Output {
    std::string tone, intensity;  // the images' bytes (NaN-safe, bit for bit)
    std::string abstraction, stipple, hatch;
  };
  auto run_at = [](std::size_t threads) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    const Scene s = load_scene_json(scene_text(160), "engine_test.json", "");
    const Abstraction a = compute_abstraction(s, render_gbuffer(s));
    auto bytes = [](const Image& image) {
      return std::string(reinterpret_cast<const char*>(image.data().data()), image.data().size() * sizeof(float));
    };
    Output out;
    out.tone = bytes(a.tone);
    out.intensity = bytes(a.intensity);
    out.abstraction = abstraction_to_json(a).dump();
    out.stipple = drawing_to_svg(draw_ink(a, stipple_style(3)), stipple_style(3).page);
    out.hatch = drawing_to_svg(draw_ink(a, hatch_style(3)), hatch_style(3).page);
    return out;
  };
  if (thread_count() < 2) GTEST_SKIP() << "one core: two threads would run as one";
  const Output one = run_at(1), two = run_at(2);
  ASSERT_FALSE(one.tone.empty());
  ASSERT_FALSE(one.intensity.empty());
  // Where two outputs first differ (their texts are too long to print whole).
  auto first_difference = [](const std::string& a, const std::string& b) {
    return std::mismatch(a.begin(), a.begin() + static_cast<std::ptrdiff_t>(std::min(a.size(), b.size())), b.begin()).first - a.begin();
  };
  EXPECT_TRUE(one.tone == two.tone) << "tone differs from byte " << first_difference(one.tone, two.tone);
  EXPECT_TRUE(one.intensity == two.intensity) << "intensity differs from byte " << first_difference(one.intensity, two.intensity);
  EXPECT_TRUE(one.abstraction == two.abstraction) << "abstraction.json differs from byte " << first_difference(one.abstraction, two.abstraction);
  EXPECT_TRUE(one.stipple == two.stipple) << "stipple SVG differs from byte " << first_difference(one.stipple, two.stipple);
  EXPECT_TRUE(one.hatch == two.hatch) << "hatch SVG differs from byte " << first_difference(one.hatch, two.hatch);
  EXPECT_NE(one.stipple.find("<circle"), std::string::npos);
}

TEST(Engine, SvgOfADrawingIsWellFormedWithTheFourLayers) {
  const InkStyle style = hatch_style();
  const std::string svg = drawing_to_svg(draw_ink(bumpy(), style), style.page);
  std::string why;
  EXPECT_TRUE(testing::well_formed_xml(svg, why)) << why;
  for (const std::string& id : drawing_layer_ids())
    EXPECT_NE(svg.find("<g id=\"" + id + "\" inkscape:groupmode=\"layer\""), std::string::npos) << id;
}

TEST(Engine, DrawingFromASavedAbstractionIsTheSame) {
  TempDir dir;
  save_abstraction(bumpy(), dir.path().string());
  const Abstraction loaded = load_abstraction(dir.file("abstraction.json"));
  EXPECT_EQ(draw_ink(loaded, stipple_style()), draw_ink(bumpy(), stipple_style()));
}

TEST(Engine, UntexturedFlatMaterialStillDrawsToneAndContour) {
  Abstraction a = ramp(128, 96);
  InkStats stats;
  const Drawing d = draw_ink(a, hatch_style(), &stats);
  EXPECT_EQ(stats.prototype_lines, 0);
  EXPECT_TRUE(layer(d, "texture").strokes.empty());
  EXPECT_FALSE(layer(d, "tone").strokes.empty());
  // Empty mask: nothing at all, and no crash.
  a.mask = Image::gray(128, 96);
  const Drawing empty = draw_ink(a, stipple_style());
  for (const DrawingLayer& l : empty.layers) EXPECT_TRUE(l.dots.empty() && l.strokes.empty()) << l.id;
}

TEST(Style, RoundTripsEveryField) {
  InkStyle s;
  s.marks = InkStyle::Marks::hatch;
  s.page = {123.5, 0.3};
  s.hatch_layout = InkStyle::HatchLayout::aligned;
  s.hatch_direction = InkStyle::Direction::horizontal;
  s.hatch_spacing_fraction = 0.03;
  s.hatch_families = 2;
  s.hatch_cross_angle_deg = 85;
  s.hatch_taper_mm = 0;
  s.hatch_stagger = 0.25;
  s.texture = false;
  s.texture_marks = InkStyle::TextureMarks::dots;
  s.texture_scale = 0.75;
  s.warp_fraction = 0.1;
  s.prototype.length_fraction = 0.07;
  s.prototype.angle_tolerance_rad = 0.05;
  s.prototype.fallback_count = 3;
  s.gloss = InkStyle::GlossMethod::threshold;
  s.highlight_threshold = 0.42;
  s.highlight_softness = 0.2;
  s.p_sharp = 12.5;
  s.demarcation = InkStyle::Demarcation::never;
  s.texture_gap = 0.9;
  s.contour = false;
  s.sketchy_strokes = 5;
  s.sketchy_jitter_mm = 0.1;
  s.sketchy_wobble_mm = 3;
  s.sketchy_overshoot_mm = 0.5;
  s.sketchy_max_stroke_mm = 20;
  s.seed = 987654321987ULL;
  EXPECT_EQ(parse_style(style_to_json(s), "x.json", "style", 1), s);
  EXPECT_EQ(parse_style(style_to_json(InkStyle{}), "x.json", "style", 1), InkStyle{});
  EXPECT_EQ(parse_style(nlohmann::json::object(), "x.json", "style", 77).seed, 77u);
}

TEST(Style, BadValuesNameTheFileAndTheJsonPath) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"marks": "crosshatch"})", "style.marks"},
      {R"({"page": {"pen_width_mm": -1}})", "style.page.pen_width_mm"},
      {R"({"hatch": {"direction": "diagonal"}})", "style.hatch.direction"},
      {R"({"hatch": {"layout": "spiral"}})", "style.hatch.layout"},
      {R"({"hatch": {"families": 4}})", "style.hatch.families"},
      {R"({"hatch": {"families": 1.5}})", "style.hatch.families"},
      {R"({"hatch": {"cross_angle_deg": 10}})", "style.hatch.cross_angle_deg"},
      {R"({"hatch": {"taper_mm": -1}})", "style.hatch.taper_mm"},
      {R"({"hatch": {"stagger": 2}})", "style.hatch.stagger"},
      {R"({"texture": {"scale": "big"}})", "style.texture.scale"},
      {R"({"gloss": {"highlight_threshold": "high"}})", "style.gloss.highlight_threshold"},
      {R"({"gloss": {"highlight_softness": 1.5}})", "style.gloss.highlight_softness"},
      {R"({"sketchy": {"strokes": 0}})", "style.sketchy.strokes"},
      {R"({"contour": {"enabeld": true}})", "style.contour: unknown key 'enabeld'"},
      {R"({"stipples": {}})", "style: unknown key 'stipples'"},
  };
  for (const auto& [text, path] : cases) {
    try {
      parse_style(nlohmann::json::parse(text), "scene.json", "style", 1);
      ADD_FAILURE() << text << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), "scene.json") << text;
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

// --- the command line -------------------------------------------------------------------

class RenderCli : public ::testing::Test {
 protected:
  TempDir dir;
  std::string scene;
  void SetUp() override {
    scene = dir.file("scene.json");
    write_text(scene, scene_text(96));
  }
};

TEST_F(RenderCli, WritesSvgPngPdfAndTheSettingsThatMakeItAgain) {
  const std::string out = dir.file("d.svg");
  const auto r = run_cli("render -q " + scene + " -o " + out + " --png " + dir.file("d.png") + " --pdf " +
                         dir.file("d.pdf") + " --style hatch --seed 4 --debug-dir " + dir.file("debug"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(testing::read_text(dir.file("d.pdf")).starts_with("%PDF-"));
  std::string why;
  EXPECT_TRUE(testing::well_formed_xml(testing::read_text(dir.file("d.svg")), why)) << why;
  // Each stage's picture shows something: not one flat value (the texture layer's lightest
  // ink is grey, so the bound is below its 0.46 range).
  for (const char* f : {"1_coverage_target.png", "2_prototype_lines.png", "3_texture_layer.png", "4_marks_initial.png",
                        "5_marks_swapped.png", "6_final.png"}) {
    const Image stage = read_image(dir.file(std::string("debug/") + f));
    EXPECT_GT(stage.width(), 0) << f;
    const auto [lo, hi] = std::minmax_element(stage.data().begin(), stage.data().end());
    EXPECT_GT(*hi - *lo, 0.25f) << f;
  }
  const Image png = read_image(dir.file("d.png"));
  EXPECT_EQ(png.width(), 96);
  const nlohmann::json settings = nlohmann::json::parse(testing::read_text(dir.file("d.settings.json")));
  EXPECT_EQ(settings["style"]["marks"], "hatch");
  EXPECT_EQ(settings["style"]["seed"], 4);
  // The settings file alone (no --style, no --seed) gives the same drawing again.
  const auto again = run_cli("render -q " + scene + " -o " + dir.file("e.svg") + " --settings " + dir.file("d.settings.json"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(testing::read_text(out), testing::read_text(dir.file("e.svg")));
}

TEST_F(RenderCli, ResolutionFlagSetsTheViewAndDrawReadsASavedAbstraction) {
  const auto r = run_cli("render -q " + scene + " -o " + dir.file("r.svg") + " --png " + dir.file("r.png") + " --resolution 80x64");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Image png = read_image(dir.file("r.png"));
  EXPECT_EQ(png.width(), 80);
  EXPECT_EQ(png.height(), 64);
  ASSERT_EQ(run_cli("analyze -q " + scene + " --no-figures --out " + dir.file("an")).exit_code, 0);
  const auto d = run_cli("draw -q " + dir.file("an/abstraction.json") + " -o " + dir.file("s.svg") + " --png " + dir.file("s.png"));
  ASSERT_EQ(d.exit_code, 0) << d.output;
  EXPECT_EQ(read_image(dir.file("s.png")).width(), 96);
}

TEST_F(RenderCli, BadInputExitsWithCode2AndWritesNothing) {
  write_text(dir.file("bad_style.json"), R"({"camera": {"resolution": [32, 32]}, "object": {"sphere": {}},
      "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.5, "lobes": []}},
      "lights": [{"type": "directional", "to_light": [0, 0, 1]}], "style": {"hatch": {"spacing_fraction": 2}}})");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render " + dir.file("bad_style.json") + " -o " + dir.file("o.svg"), "style.hatch.spacing_fraction"},
      {"render " + scene + " -o " + dir.file("o.png"), "-o"},
      {"render " + scene + " -o " + dir.file("o.svg") + " --resolution 10x", "--resolution"},
      {"render " + scene + " -o " + dir.file("nofolder/o.svg"), "does not exist"},
      {"draw " + dir.file("missing.json") + " -o " + dir.file("o.svg"), "missing.json"},
      {"render " + scene + " -o " + dir.file("o.svg") + " --settings " + scene + ".nothere", "nothere"},
  };
  for (const auto& [args, needle] : cases) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir.file("o.svg"))) << args;
    EXPECT_FALSE(fs::exists(dir.file("o.settings.json"))) << args;
  }
  const auto style_flag = run_cli("render " + scene + " -o " + dir.file("o.svg") + " --style crosshatch");
  EXPECT_EQ(style_flag.exit_code, 2) << style_flag.output;
}

TEST_F(RenderCli, EvalReportsTheQualityMeasuresAsJson) {
  const auto r = run_cli("eval --size 192 --stipples 1500 --json " + dir.file("q.json"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json q = nlohmann::json::parse(testing::read_text(dir.file("q.json")));
  EXPECT_EQ(q["stipples"]["dots"], 1500);
  EXPECT_LT(q["stipples"]["image"]["mae"].get<double>(), 0.03);
  EXPECT_LT(q["flat"]["nn_cv"].get<double>(), 0.1);
  EXPECT_LT(q["hatching"]["image"]["mae"].get<double>(), 0.08);
  EXPECT_LT(q["flow_hatching"]["mae"].get<double>(), q["hatching"]["image"]["mae"].get<double>() + 0.02);
  EXPECT_GT(q["flow_hatching"]["lines"].get<int>(), 10);
  ASSERT_EQ(q["stipples"]["by_blur"].size(), 3u);
  // A wider blur forgives more: the error falls with the blur.
  EXPECT_GT(q["stipples"]["by_blur"][0]["mae"].get<double>(), q["stipples"]["by_blur"][2]["mae"].get<double>());
}

}  // namespace
}  // namespace inkmat

namespace inkmat {
namespace {

// The default scene with a built-in material, at size x size.
Abstraction preset_abstraction(const std::string& preset, int size) {
  // Appended piece by piece: GCC 12 at -O3 flags "\"" + string + "\"" with -Wrestrict.
  const auto swap = [](const std::string& t, const std::string& from, const std::string& to) {
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at == std::string::npos) return t;
    std::string out = t.substr(0, at);
    out.append(to).append(t, at + from.size(), std::string::npos);
    return out;
  };
  std::string name = "\"", res = "[";
  name.append(preset).push_back('"');
  res.append(std::to_string(size)).append(", ").append(std::to_string(size)).push_back(']');
  const std::string text = swap(swap(default_scene_json(), "\"glossy-bumps\"", name), "[512, 512]", res);
  const Scene s = load_scene_json(text, preset + ".json", "");
  return compute_abstraction(s, render_gbuffer(s));
}

// §5.4: a finely speckled map (granite: ~185 prototypes, claim 0.61 at 256², 0.51 at 512²,
// texture ink 0.185 of the object before the cap) keeps its texture, thinned so that the tone
// has room: the claim stays at the cap (measured 0.349 at both sizes), the ink under 0.15
// (measured 0.103 / 0.127), and at least 40 texture marks remain (measured 123 / 170).
TEST(EngineTextureDensity, GraniteTextureIsThinnedButPresent) {
  for (const int size : testing::sanitized() ? std::vector<int>{256} : std::vector<int>{256, 512}) {
    SCOPED_TRACE("size " + std::to_string(size));
    const Abstraction a = preset_abstraction("granite", size);
    ASSERT_TRUE(a.orientations.dominant_orientations_rad.empty());
    InkStats st;
    draw_ink(a, InkStyle{}, &st);
    std::printf("granite %d: %d prototypes, %d dropped, %d marks, claim %.3f, ink %.3f\n", size, st.prototype_lines,
                st.texture_dropped_prototypes, st.texture_marks, st.texture_claim, st.texture_coverage);
    EXPECT_GT(st.texture_dropped_prototypes, 0);
    EXPECT_LE(st.texture_claim, 0.35);
    EXPECT_GT(st.texture_claim, 0.2) << "the cap should bind, not empty the texture";
    EXPECT_LT(st.texture_coverage, 0.15);
    EXPECT_GE(st.texture_marks, 40);
  }
}

// Oriented textures are not thinned at their usual density (brushed metal's claim is 0.42 at
// 256², under the oriented cap 0.5).
TEST(EngineTextureDensity, BrushedMetalKeepsAllItsScratches) {
  const Abstraction a = preset_abstraction("brushed-metal", 256);
  ASSERT_FALSE(a.orientations.dominant_orientations_rad.empty());
  InkStats st;
  draw_ink(a, InkStyle{}, &st);
  EXPECT_EQ(st.texture_dropped_prototypes, 0);
  EXPECT_GT(st.texture_marks, 100);
}

// Burlap's texture marks follow its threads: short strokes along the warp and the weft. Each
// mark's chord direction (mod pi): measured, 256² and 512², about 90% within 10 degrees of 0 or
// 90 degrees, both directions at 35..65% of those; marks of median chord >= 0.25 thread pitch
// (pitch = 512 / 12 texture px x the on-screen scale; measured about 0.6).
TEST(EngineTextureDensity, BurlapMarksRunAlongWarpAndWeft) {
  for (const int size : testing::sanitized() ? std::vector<int>{256} : std::vector<int>{256, 512}) {
    SCOPED_TRACE("size " + std::to_string(size));
    const Abstraction a = preset_abstraction("burlap", size);
    InkStats st;
    InkStages stages;
    draw_ink(a, InkStyle{}, &st, &stages);
    ASSERT_GE(stages.texture_lines.size(), 20u);
    int horizontal = 0, vertical = 0;
    std::vector<double> chords;
    for (const Polyline& l : stages.texture_lines) {
      const Vec2 d = l.points.back() - l.points.front();
      chords.push_back(length(d));
      const double deg = std::atan2(std::fabs(d.y), std::fabs(d.x)) * 180 / kPi;  // 0..90
      if (deg < 10) ++horizontal;
      if (deg > 80) ++vertical;
    }
    std::sort(chords.begin(), chords.end());
    const double pitch = 512.0 / 12 * st.texture_scale;
    const double n = static_cast<double>(stages.texture_lines.size());
    std::printf("burlap %d: %zu marks, %d along u, %d along v, median chord %.1f px = %.2f pitch\n", size,
                stages.texture_lines.size(), horizontal, vertical, chords[chords.size() / 2], chords[chords.size() / 2] / pitch);
    EXPECT_GT((horizontal + vertical) / n, 0.75);
    EXPECT_GT(horizontal, 0.25 * (horizontal + vertical));
    EXPECT_GT(vertical, 0.25 * (horizontal + vertical));
    EXPECT_GE(chords[chords.size() / 2], 0.25 * pitch);
  }
}

}  // namespace

// Every stage of the pipeline reports its progress, rising to 1, in the pipeline's order; and
// the timings name the three stages in the same order.
TEST(Pipeline, ProgressRisesThroughEveryStageToOneInOrder) {
  struct Recorder final : Progress {
    std::mutex mutex;
    std::vector<std::string> order;                  // stage names, as first heard
    std::map<std::string, std::vector<double>> seen;  // fractions per stage
    void report(const std::string& stage, double fraction) override {
      std::lock_guard<std::mutex> lock(mutex);
      if (!seen.count(stage)) order.push_back(stage);
      seen[stage].push_back(fraction);
    }
  } recorder;
  const Scene s = load_scene_json(scene_text(96), "pipeline_test.json", "");
  PipelineOptions options;
  options.styles = {scene_style(s), scene_style(s)};
  options.styles[1].marks = InkStyle::Marks::hatch;
  options.progress = &recorder;
  const PipelineResult r = run_pipeline(s, options);
  ASSERT_EQ(r.drawings.size(), 2u);
  EXPECT_EQ(recorder.order,
            (std::vector<std::string>{"preparing lighting", "rendering", "analysing", "drawing 1 of 2", "drawing 2 of 2"}));
  for (const auto& [stage, fractions] : recorder.seen) {
    ASSERT_GE(fractions.size(), 2u) << stage << " reported only once";
    EXPECT_EQ(fractions.front(), 0.0) << stage;
    EXPECT_EQ(fractions.back(), 1.0) << stage;
    // Workers may report out of order, but never past 1 and never below 0.
    for (double f : fractions) EXPECT_TRUE(f >= 0 && f <= 1) << stage << ": " << f;
  }
  // The engine's six laps are heard as six steps of one sixth.
  EXPECT_GE(recorder.seen["drawing 1 of 2"].size(), 7u);

  std::vector<std::string> prefixes;
  for (const auto& [name, seconds] : r.timings) {
    const std::string prefix = name.substr(0, name.find(':'));
    if (prefixes.empty() || prefixes.back() != prefix) prefixes.push_back(prefix);
    EXPECT_GE(seconds, 0) << name;
  }
  EXPECT_EQ(prefixes, (std::vector<std::string>{"render", "analysis", "ink", "output", "ink", "output"}));

  // The pipeline's drawing is the one its stages make when called one by one: the engine's,
  // put in plotting order.
  const Drawing alone = plot_order(draw_ink(compute_abstraction(s, render_gbuffer(s)), options.styles[1]),
                                   options.styles[1].page, options.styles[1].plotter);
  EXPECT_EQ(drawing_to_svg(alone, options.styles[1].page), drawing_to_svg(r.drawings[1].drawing, options.styles[1].page));
}

}  // namespace inkmat
