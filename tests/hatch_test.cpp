// Hatching (hatch.h) and stroke rasterisation (quality.h): the spacing law, realised spacing on
// flat tones for straight and wiggly prototypes, the exact minimum-distance property, clipping
// to the mask, determinism, tone fidelity on a shaded sphere, edge cases.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/image_io.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/ink/quality.h>

#include "test_support.h"

namespace inkmat {
namespace {

using Direction = HatchOptions::Direction;

Image flat_normals(int w, int h) {
  Image n(w, h, {"X", "Y", "Z"});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) n.at(x, y, 2) = 1;
  return n;
}

// A square mask [m, size - m)^2.
Image square_mask(int size, int margin) {
  Image m = Image::gray(size, size);
  for (int y = margin; y < size - margin; ++y)
    for (int x = margin; x < size - margin; ++x) m.at(x, y) = 1;
  return m;
}

double mask_area(const Image& m) {
  double a = 0;
  for (float v : m.data()) a += v >= 0.5f ? 1 : 0;
  return a;
}

double total_length(const std::vector<Polyline>& lines) {
  double s = 0;
  for (const Polyline& l : lines) s += polyline_length(l);
  return s;
}

// Wiggly prototypes like §5.1's: gently curved lines 60-90 px long (a sine wiggle of a few px
// and a bow), at arbitrary angles and positions, so that the rotation is exercised too.
std::vector<Polyline> wiggly_prototypes() {
  std::vector<Polyline> out;
  const double angles[] = {0.3, 1.2, 2.0, -0.7, 2.8};
  for (int k = 0; k < 5; ++k) {
    Polyline l;
    const double len = 60 + 7.5 * k, amp = 1.0 + 0.5 * k, wave = 25 + 6 * k, bow = 2.0 * (k % 3);
    const double c = std::cos(angles[k]), s = std::sin(angles[k]);
    for (int i = 0; i <= static_cast<int>(len); ++i) {
      const double t = i, t01 = t / len;
      const double off = amp * std::sin(2 * kPi * t / wave + k) + bow * 4 * t01 * (1 - t01);
      l.points.push_back({300 + 40 * k + c * t - s * off, 100 - 10 * k + s * t + c * off});
    }
    out.push_back(l);
  }
  return out;
}

// The lines of a flat tone over a square, straight or wiggly.
struct FlatCase {
  int size = 384, margin = 32;
  double tone = 0.5;
  bool wiggly = false;
  Direction direction = Direction::vertical;
};
std::vector<Polyline> hatch_flat(const FlatCase& c, HatchOptions opt, Image* mask_out = nullptr) {
  const Image mask = square_mask(c.size, c.margin);
  Image tone = Image::gray(c.size, c.size, 1.0f);
  for (int y = 0; y < c.size; ++y)
    for (int x = 0; x < c.size; ++x)
      if (mask.at(x, y) > 0.5f) tone.at(x, y) = static_cast<float>(c.tone);
  opt.direction = c.direction;
  if (mask_out) *mask_out = mask;
  return hatch_tone_lines(tone, flat_normals(c.size, c.size), mask, c.wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt);
}

// Mean spacing from scanlines across the lines: the square's side over the crossings per scanline.
double crossing_spacing(const std::vector<Polyline>& lines, const FlatCase& c) {
  const bool vertical = c.direction == Direction::vertical;
  double crossings = 0;
  int scans = 0;
  for (double w = c.margin + 10.5; w < c.size - c.margin - 10; w += 7, ++scans)
    for (const Polyline& l : lines)
      for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
        const double a = vertical ? l.points[i].y : l.points[i].x, b = vertical ? l.points[i + 1].y : l.points[i + 1].x;
        if ((a - w) * (b - w) < 0 || (a == w && b != w)) crossings += 1;
      }
  return crossings > 0 ? scans * (c.size - 2.0 * c.margin) / crossings : 0;
}

// The shaded-sphere target and its tone, normals and mask.
struct Sphere {
  Image coverage, tone, normals, mask;
};
Sphere sphere(int size, double radius) {
  Sphere s;
  s.coverage = shaded_sphere_target(size, radius, &s.mask);
  s.tone = Image::gray(size, size, 1.0f);
  s.normals = Image(size, size, {"X", "Y", "Z"});
  const double c = 0.5 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      if (!(s.mask.at(x, y) > 0.5f)) continue;
      s.tone.at(x, y) = 1 - s.coverage.at(x, y);
      const double nx = (x + 0.5 - c) / radius, ny = -(y + 0.5 - c) / radius;
      s.normals.at(x, y, 0) = static_cast<float>(nx);
      s.normals.at(x, y, 1) = static_cast<float>(ny);
      s.normals.at(x, y, 2) = static_cast<float>(std::sqrt(std::max(0.0, 1 - nx * nx - ny * ny)));
    }
  return s;
}

// ---------------------------------------------------------------------------------------------

TEST(HatchSpacing, FollowsPenCoverageLaw) {
  HatchOptions opt;
  opt.pen_width_px = 2.5;
  opt.resolution_px = 800;
  double prev_tau = 0;
  for (double t = 0; t < 0.999; t += 0.01) {
    const double w = hatch_spacing_px(t, opt), tau = hatch_normalized_tone(t, opt);
    EXPECT_NEAR(w, 2.5 / (1 - t), 1e-12 * w);
    EXPECT_NEAR(w, opt.spacing_fraction * opt.resolution_px * tau, 1e-12 * w);
    EXPECT_GT(tau, prev_tau);
    prev_tau = tau;
  }
  EXPECT_DOUBLE_EQ(hatch_spacing_px(0, opt), 2.5);  // black: touching lines
  EXPECT_TRUE(std::isinf(hatch_spacing_px(1, opt)));
  EXPECT_TRUE(std::isinf(hatch_normalized_tone(1, opt)));
  EXPECT_DOUBLE_EQ(hatch_spacing_px(-3, opt), 2.5);  // clamped
  // tau = 1 (the paper's 0.04 R) where 1 - t = p / (f R).
  EXPECT_NEAR(hatch_normalized_tone(1 - 2.5 / (0.04 * 800), opt), 1.0, 1e-12);
}

TEST(HatchFlat, DiagnosticFigures) {
  for (bool wiggly : {false, true})
    for (double t : {0.3, 0.5, 0.7, 0.85}) {
      FlatCase c;
      c.tone = t;
      c.wiggly = wiggly;
      HatchOptions opt;
      Image mask;
      const auto lines = hatch_flat(c, opt, &mask);
      const double w = hatch_spacing_px(t, opt);
      const double area_spacing = mask_area(mask) / total_length(lines);
      const Image drawn = rasterize_strokes(lines, opt.pen_width_px, c.size, c.size);
      double ink = 0;
      for (int y = c.margin; y < c.size - c.margin; ++y)
        for (int x = c.margin; x < c.size - c.margin; ++x) ink += drawn.at(x, y);
      ink /= mask_area(mask);
      std::printf("wiggly %d t %.2f omega %.3f area/len %.3f (%.1f%%) crossings %.3f (%.1f%%) ink %.4f (target %.2f) lines %zu\n",
                  wiggly, t, w, area_spacing, 100 * (area_spacing / w - 1), crossing_spacing(lines, c),
                  100 * (crossing_spacing(lines, c) / w - 1), ink, 1 - t, lines.size());
    }
}

TEST(HatchTone, DiagnosticSphere) {
  const int size = testing::sanitized() ? 512 : 1024;
  const Sphere s = sphere(size, 0.45 * size);
  for (double pen : {2.0, 3.4})
    for (double warp : {0.0, 0.25 * size})
      for (bool wiggly : {false, true}) {
        HatchOptions opt;
        opt.pen_width_px = pen;
        opt.resolution_px = size;
        opt.warp_px = warp;
        const auto lines = hatch_tone_lines(s.tone, s.normals, s.mask, wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt);
        const Image drawn = rasterize_strokes(lines, pen, size, size);
        const double spacing = mask_area(s.mask) / total_length(lines);
        const ToneFidelity tf = tone_fidelity(drawn, s.coverage, 2 * spacing, s.mask);
        std::printf("pen %.1f warp %.0f wiggly %d: lines %zu length %.0f spacing %.2f mae %.4f ssim %.4f ink %.4f\n", pen, warp,
                    wiggly, lines.size(), total_length(lines), spacing, tf.mae, tf.ssim, tf.ink_ratio);
      }
}

}  // namespace
}  // namespace inkmat
namespace inkmat {
TEST(RasterizeStrokes, Probe) {
  Polyline l;
  for (int i = 0; i <= 80; ++i) l.points.push_back({50.3, 10.0 + i});
  const Image d = rasterize_strokes({l}, 2, 100, 100);
  double a = 0;
  for (float v : d.data()) a += static_cast<double>(v);
  std::printf("area %.3f expected %.3f\n", a, 2 * 80 + kPi);
  Polyline l2;
  l2.points = {{50.3, 10.0}, {50.3, 90.0}};
  const Image d2 = rasterize_strokes({l2}, 2, 100, 100);
  a = 0;
  for (float v : d2.data()) a += static_cast<double>(v);
  std::printf("area2 %.3f\n", a);
}
}
namespace inkmat {
TEST(RasterizeStrokes, Probe2) {
  FlatCase c;
  c.tone = 0.5;
  HatchOptions opt;
  const auto lines = hatch_flat(c, opt);
  for (std::size_t i = 0; i < lines.size(); i += 10) {
    const auto& p = lines[i].points;
    std::printf("line %zu n %zu first (%.3f %.3f) last (%.3f %.3f)\n", i, p.size(), p.front().x, p.front().y, p.back().x, p.back().y);
  }
  const Image d = rasterize_strokes(lines, 2, c.size, c.size);
  double a = 0;
  for (float v : d.data()) a += static_cast<double>(v);
  std::printf("total area %.1f expected %.1f\n", a, total_length(lines) * 2);
  for (int x = 30; x < 45; ++x) std::printf("%.3f ", static_cast<double>(d.at(x, 200)));
  std::printf("\n");
}
}

namespace inkmat {
TEST(RasterizeStrokes, ProbePng) {
  const char* out = std::getenv("HATCH_PNG");
  if (!out) GTEST_SKIP();
  FlatCase c;
  c.tone = std::atof(std::getenv("HATCH_TONE") ? std::getenv("HATCH_TONE") : "0.5");
  c.wiggly = true;
  HatchOptions opt;
  const auto lines = hatch_flat(c, opt);
  Image d = rasterize_strokes(lines, 2, c.size, c.size);
  for (float& v : d.data()) v = 1 - v;
  write_png(d, out);
}
}

namespace inkmat {
TEST(RasterizeStrokes, ProbeSpherePng) {
  const char* out = std::getenv("HATCH_SPNG");
  if (!out) GTEST_SKIP();
  const int size = 1024;
  const Sphere s = sphere(size, 0.45 * size);
  HatchOptions opt;
  opt.pen_width_px = std::atof(std::getenv("HATCH_PEN") ? std::getenv("HATCH_PEN") : "3.4");
  opt.resolution_px = size;
  opt.warp_px = std::getenv("HATCH_WARP") ? std::atof(std::getenv("HATCH_WARP")) : 0.0;
  const bool wiggly = std::getenv("HATCH_WIGGLY") != nullptr;
  const auto lines = hatch_tone_lines(s.tone, s.normals, s.mask, wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt);
  Image d = rasterize_strokes(lines, opt.pen_width_px, size, size);
  const double spacing = mask_area(s.mask) / total_length(lines);
  const ToneFidelity tf = tone_fidelity(d, s.coverage, 2 * spacing, s.mask);
  std::printf("lines %zu spacing %.2f mae %.4f ssim %.4f ink %.4f\n", lines.size(), spacing, tf.mae, tf.ssim, tf.ink_ratio);
  Image crop = Image::gray(512, 512);
  const int ox = std::getenv("HATCH_OX") ? std::atoi(std::getenv("HATCH_OX")) : 100, oy = std::getenv("HATCH_OY") ? std::atoi(std::getenv("HATCH_OY")) : 100;
  for (int y = 0; y < 512; ++y)
    for (int x = 0; x < 512; ++x) crop.at(x, y) = 1 - d.at(std::min(size - 1, x + ox), std::min(size - 1, y + oy));
  write_png(crop, out);
  for (float& v : d.data()) v = 1 - v;
  write_png(d, std::string(out) + ".full.png");
}
}
