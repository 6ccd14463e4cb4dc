// Hatching (hatch.h) and stroke rasterisation (quality.h): the spacing law, the realised
// spacing on flat tones for straight and wiggly prototypes in both directions, the exact
// minimum-distance property, clipping to the mask, determinism, tone fidelity on the shaded
// sphere, edge cases; rasterize_strokes' area and overlaps.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/reports/evaluate.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/reports/quality.h>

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

Image square_mask(int size, int margin) {  // [margin, size - margin)^2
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

double image_sum(const Image& img) {
  double s = 0;
  for (float v : img.data()) s += static_cast<double>(v);
  return s;
}

// Gently wiggly prototypes like §5.1's (smoothed, nearly straight feature-line segments):
// 60-90 px, a sine wiggle of 0.5-1.5 px over 32-56 px and a bow of up to 4 px, at arbitrary
// angles and positions so that the alignment is exercised too. (Wigglier ones pack less
// well: a band where the chain's slope changes can end up at twice the spacing.)
std::vector<Polyline> wiggly_prototypes() {
  std::vector<Polyline> out;
  const double angles[] = {0.3, 1.2, 2.0, -0.7, 2.8};
  for (int k = 0; k < 5; ++k) {
    Polyline l;
    const double len = 60 + 7.5 * k, amp = 0.5 * (1 + 0.5 * k), wave = 32 + 6 * k, bow = 2.0 * (k % 3);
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

// A flat tone over a square.
struct FlatCase {
  int size = 384, margin = 32;
  double tone = 0.5;
  bool wiggly = false;
  Direction direction = Direction::vertical;
};
std::vector<Polyline> hatch_flat(const FlatCase& c, HatchOptions opt = {}) {
  const Image mask = square_mask(c.size, c.margin);
  Image tone = Image::gray(c.size, c.size, 1.0f);
  for (int y = 0; y < c.size; ++y)
    for (int x = 0; x < c.size; ++x)
      if (mask.at(x, y) > 0.5f) tone.at(x, y) = static_cast<float>(c.tone);
  opt.direction = c.direction;
  return hatch_tone_lines(tone, flat_normals(c.size, c.size), mask, c.wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt);
}

// Spacing between neighbouring lines, measured away from the square's edges (where clipped
// wiggly lines thin out): scanlines across the lines every 7 px inside a window `inset` px in
// from the square; the mean gap between successive crossings. And the square's area over the
// total line length (what the ink follows).
struct Spacing {
  double neighbour = 0, area_per_length = 0;
};
Spacing measure_spacing(const std::vector<Polyline>& lines, const FlatCase& c, int inset = 24) {
  const bool vertical = c.direction == Direction::vertical;
  const double lo = c.margin + inset, hi = c.size - c.margin - inset;
  double gaps = 0;
  int count = 0;
  for (double w = lo + 0.5; w < hi; w += 7) {
    std::vector<double> at;
    for (const Polyline& l : lines)
      for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
        const Vec2 a = l.points[i], b = l.points[i + 1];
        const double sa = (vertical ? a.y : a.x) - w, sb = (vertical ? b.y : b.x) - w;
        if (!((sa < 0 && sb >= 0) || (sa >= 0 && sb < 0))) continue;
        const double f = sa / (sa - sb), across = vertical ? a.x + f * (b.x - a.x) : a.y + f * (b.y - a.y);
        if (across >= lo && across < hi) at.push_back(across);
      }
    std::sort(at.begin(), at.end());
    for (std::size_t i = 1; i < at.size(); ++i, ++count) gaps += at[i] - at[i - 1];
  }
  Spacing s;
  if (count > 0) s.neighbour = gaps / count;
  const double side = c.size - 2.0 * c.margin, len = total_length(lines);
  if (len > 0) s.area_per_length = side * side / len;
  return s;
}

// The shaded-sphere target with its tone, normals and mask.
struct Sphere {
  Image coverage, tone, normals, mask;
};
Sphere sphere(int size, double radius) {
  Sphere s;
  s.coverage = shaded_sphere_target(size, radius, &s.mask);
  s.tone = Image::gray(size, size, 1.0f);
  for (std::size_t i = 0; i < s.tone.pixel_count(); ++i)
    if (s.mask.data()[i] > 0.5f) s.tone.data()[i] = 1 - s.coverage.data()[i];
  s.normals = sphere_normals(size, radius);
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
  EXPECT_TRUE(std::isinf(hatch_spacing_px(std::numeric_limits<double>::quiet_NaN(), opt)));
  // tau = 1 (the paper's 0.04 R) where 1 - t = p / (f R).
  EXPECT_NEAR(hatch_normalized_tone(1 - 2.5 / (0.04 * 800), opt), 1.0, 1e-12);
}

TEST(HatchFlat, SpacingIsOmegaForStraightAndWigglyLines) {
  for (Direction dir : {Direction::vertical, Direction::horizontal})
    for (bool wiggly : {false, true}) {
      double prev = 0;
      for (double t : {0.3, 0.5, 0.7, 0.85}) {
        FlatCase c;
        c.tone = t;
        c.wiggly = wiggly;
        c.direction = dir;
        const std::vector<Polyline> lines = hatch_flat(c);
        const double w = hatch_spacing_px(t, {});
        const Spacing s = measure_spacing(lines, c);
        std::printf("%s %s t %.2f: omega %.3f, neighbour gap %.3f (%+.1f%%), area/length %.3f (%+.1f%%), %zu pieces\n",
                    dir == Direction::vertical ? "vertical" : "horizontal", wiggly ? "wiggly" : "straight", t, w, s.neighbour,
                    100 * (s.neighbour / w - 1), s.area_per_length, 100 * (s.area_per_length / w - 1), lines.size());
        // Never closer than omega; straight lines pack to within a sweep step (and their
        // area/length matches too; wiggly lines' is not measured: their clipped ends thin out
        // the square's edges).
        EXPECT_GE(s.neighbour, w * (1 - 1e-9));
        EXPECT_LE(s.neighbour, (wiggly ? 1.10 : 1.01) * w);
        if (!wiggly) {
          EXPECT_NEAR(s.area_per_length, w, 0.01 * w);
        }
        EXPECT_GT(s.neighbour, prev);
        prev = s.neighbour;
      }
    }
}

TEST(HatchFlat, StraightLinesAreExactlyVerticalOrHorizontalWigglyOnesAligned) {
  for (Direction dir : {Direction::vertical, Direction::horizontal})
    for (bool wiggly : {false, true}) {
      FlatCase c;
      c.direction = dir;
      c.wiggly = wiggly;
      const std::vector<Polyline> lines = hatch_flat(c);
      ASSERT_FALSE(lines.empty());
      for (const Polyline& l : lines) {
        const Vec2 a = l.points.front(), b = l.points.back();
        const double along = std::abs(dir == Direction::vertical ? b.y - a.y : b.x - a.x);
        const double across = std::abs(dir == Direction::vertical ? b.x - a.x : b.y - a.y);
        if (!wiggly) {
          for (const Vec2& p : l.points) ASSERT_EQ(dir == Direction::vertical ? p.x : p.y, dir == Direction::vertical ? a.x : a.y);
          EXPECT_GT(along, 0);
        } else if (along > 60) {
          EXPECT_LT(across, 0.15 * along) << "a piece's chord leans off the hatching direction";
        }
      }
    }
}

// Brute force: for every two pieces of different lines, every point of the later one keeps
// omega_dist(its tone) from every point of the earlier one.
void expect_minimum_distance(const std::vector<Polyline>& pieces, const std::vector<int>& line, const Image& tone,
                             const HatchOptions& opt) {
  ASSERT_EQ(pieces.size(), line.size());
  std::vector<Vec2> lo(pieces.size()), hi(pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    lo[i] = hi[i] = pieces[i].points.front();
    for (const Vec2& p : pieces[i].points) {
      lo[i] = {std::min(lo[i].x, p.x), std::min(lo[i].y, p.y)};
      hi[i] = {std::max(hi[i].x, p.x), std::max(hi[i].y, p.y)};
    }
  }
  std::size_t pairs = 0, close_same_line = 0;
  for (std::size_t j = 0; j < pieces.size(); ++j) {
    double wmax = 0;
    std::vector<double> w;
    for (const Vec2& q : pieces[j].points) {
      w.push_back(hatch_spacing_px(hatch_tone_at(tone, q), opt));
      wmax = std::max(wmax, w.back());
    }
    for (std::size_t i = 0; i < j; ++i) {
      if (lo[i].x > hi[j].x + wmax || hi[i].x < lo[j].x - wmax || lo[i].y > hi[j].y + wmax || hi[i].y < lo[j].y - wmax) continue;
      for (std::size_t k = 0; k < pieces[j].points.size(); ++k)
        for (const Vec2& p : pieces[i].points) {
          const double d = length(pieces[j].points[k] - p);
          if (line[i] == line[j]) {
            close_same_line += d < w[k];
            continue;
          }
          ++pairs;
          ASSERT_GE(d, w[k] * (1 - 1e-12)) << "piece " << j << " point " << k << " vs piece " << i;
        }
    }
  }
  EXPECT_GT(pairs, 10000u);
  std::printf("checked %zu point pairs of different lines (%zu close pairs within lines)\n", pairs, close_same_line);
}

TEST(HatchMinDistance, HoldsExactlyByBruteForce) {
  // The shaded sphere (warped, straight and wiggly lines, both directions), and a tone ramp
  // along the lines (light to dark: many lines end, many are cut into several pieces).
  const int size = 160;
  const Sphere s = sphere(size, 70);
  for (Direction dir : {Direction::vertical, Direction::horizontal})
    for (bool wiggly : {false, true}) {
      HatchOptions opt;
      opt.resolution_px = size;
      opt.warp_px = 0.25 * size;
      opt.direction = dir;
      opt.seed = 3;
      std::vector<int> line;
      const std::vector<Polyline> pieces =
          hatch_tone_lines(s.tone, s.normals, s.mask, wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt, &line);
      ASSERT_GT(pieces.size(), 20u);
      expect_minimum_distance(pieces, line, s.tone, opt);
    }
  Image ramp = Image::gray(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) ramp.at(x, y) = static_cast<float>(0.95 - 0.8 * (y + 0.5) / size + 0.1 * std::sin(x * 0.1));
  HatchOptions opt;
  opt.pen_width_px = 2.5;
  opt.resolution_px = size;
  std::vector<int> line;
  const std::vector<Polyline> pieces = hatch_tone_lines(ramp, Image(), Image(), {}, opt, &line);
  expect_minimum_distance(pieces, line, ramp, opt);
}

TEST(HatchMask, NoPointOutsideTheObject) {
  const int size = 200;
  Image mask = Image::gray(size, size), tone = Image::gray(size, size, 0.4f);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::hypot(x + 0.5 - 100, y + 0.5 - 100) < 80) mask.at(x, y) = 1;
  const Sphere s = sphere(size, 80);  // its normals: the warp pushes points outwards
  for (bool wiggly : {false, true})
    for (Direction dir : {Direction::vertical, Direction::horizontal}) {
      HatchOptions opt;
      opt.resolution_px = size;
      opt.warp_px = 0.25 * size;
      opt.direction = dir;
      const auto lines = hatch_tone_lines(tone, s.normals, mask, wiggly ? wiggly_prototypes() : std::vector<Polyline>{}, opt);
      ASSERT_GT(lines.size(), 20u);
      for (const Polyline& l : lines) {
        EXPECT_GE(polyline_length(l), 3 * opt.pen_width_px);  // min_piece_px default
        for (const Vec2& p : l.points) {
          const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
          ASSERT_TRUE(x >= 0 && y >= 0 && x < size && y < size) << p.x << "," << p.y;
          ASSERT_GE(mask.at(x, y), 0.5f) << p.x << "," << p.y;
        }
      }
    }
}

TEST(HatchDeterminism, SameSeedSameLinesOtherSeedOthers) {
  const Sphere s = sphere(192, 80);
  HatchOptions a;
  a.resolution_px = 192;
  a.warp_px = 48;
  a.seed = 11;
  HatchOptions b = a;
  b.seed = 12;
  const auto protos = wiggly_prototypes();
  const auto l1 = hatch_tone_lines(s.tone, s.normals, s.mask, protos, a);
  const auto l2 = hatch_tone_lines(s.tone, s.normals, s.mask, protos, a);
  const auto l3 = hatch_tone_lines(s.tone, s.normals, s.mask, protos, b);
  ASSERT_FALSE(l1.empty());
  EXPECT_EQ(l1, l2);
  EXPECT_NE(l1, l3);
}

TEST(HatchTone, ShadedSphereFidelity) {
  // The target: 1024² (512² under the sanitizers), radius 0.45 x size, with the
  // sphere's normals and the engine's warp (omega_warp = 0.25 R). Goal MAE <= 0.05; the
  // bounds below are what the method reaches (hatch.h explains the missing ink).
  const int size = testing::sanitized() ? 512 : 1024;
  const Sphere s = sphere(size, 0.45 * size);
  for (double pen : {2.0, 3.4}) {
    HatchOptions opt;
    opt.pen_width_px = pen * size / 1024;
    opt.resolution_px = size;
    opt.warp_px = 0.25 * size;
    const auto lines = hatch_tone_lines(s.tone, s.normals, s.mask, {}, opt);
    const Image drawn = rasterize_strokes(lines, opt.pen_width_px, size, size);
    const double spacing = mask_area(s.mask) / total_length(lines);
    const ToneFidelity tf = tone_fidelity(drawn, s.coverage, 2 * spacing, s.mask);
    std::printf("sphere %d, pen %.2f: %zu pieces, spacing %.2f, MAE %.4f, SSIM %.4f, ink %.4f\n", size, opt.pen_width_px,
                lines.size(), spacing, tf.mae, tf.ssim, tf.ink_ratio);
    EXPECT_LE(tf.mae, 0.10);
    EXPECT_GE(tf.ssim, 0.90);
    EXPECT_GE(tf.ink_ratio, 0.78);
    EXPECT_LE(tf.ink_ratio, 1.0);  // spacing >= omega_dist: never more ink than the target
  }
}

TEST(HatchTone, CorrectedSweepReproducesTheShadedSphere) {
  // The engine's hatching (hatch_reproducing_tone) against the goal, MAE <= 0.05, on
  // the same target; 512² under the sanitizers.
  const int size = testing::sanitized() ? 512 : 1024;
  const Sphere s = sphere(size, 0.45 * size);
  HatchOptions opt;
  opt.pen_width_px = 3.4 * size / 1024;
  opt.resolution_px = size;
  opt.warp_px = 0.25 * size;
  Image fed;
  const auto lines = hatch_reproducing_tone(s.tone, s.normals, s.mask, {}, opt, 1, &fed);
  const Image drawn = rasterize_strokes(lines, opt.pen_width_px, size, size);
  const double spacing = mask_area(s.mask) / total_length(lines);
  const ToneFidelity disc = tone_fidelity(drawn, s.coverage, 2 * spacing, s.mask);
  const ToneFidelity image = tone_fidelity(drawn, s.coverage, 2 * spacing);
  std::printf("corrected sphere %d: MAE %.4f (disc %.4f), SSIM %.4f, ink %.4f\n", size, image.mae, disc.mae, image.ssim,
              image.ink_ratio);
  EXPECT_LE(image.mae, 0.05);
  EXPECT_LE(disc.mae, 0.05);
  EXPECT_NEAR(image.ink_ratio, 1.0, 0.05);
  // The correction only darkens or lightens the tone it feeds, within the clamp.
  for (std::size_t i = 0; i < fed.pixel_count(); ++i) {
    if (s.mask.data()[i] < 0.5f) continue;
    const double c0 = 1 - static_cast<double>(s.tone.data()[i]), c1 = 1 - static_cast<double>(fed.data()[i]);
    ASSERT_LE(c1, std::min(1.0, 1.5 * c0) + 1e-5);
    ASSERT_GE(c1, 0.8 * c0 - 1e-5);
  }
}

TEST(HatchEdgeCases, EmptyTinyNaNAndBadInput) {
  HatchOptions opt;
  EXPECT_TRUE(hatch_tone_lines(Image(), Image(), Image(), {}, opt).empty());
  // No object, all white, no pen.
  EXPECT_TRUE(hatch_tone_lines(Image::gray(64, 64, 0.5f), Image(), Image::gray(64, 64, 0.0f), {}, opt).empty());
  EXPECT_TRUE(hatch_tone_lines(Image::gray(64, 64, 1.0f), Image(), Image(), {}, opt).empty());
  HatchOptions no_pen = opt;
  no_pen.pen_width_px = 0;
  EXPECT_TRUE(hatch_tone_lines(Image::gray(64, 64, 0.5f), Image(), Image(), {}, no_pen).empty());
  // An empty mask means the whole image; tiny images.
  EXPECT_FALSE(hatch_tone_lines(Image::gray(64, 64, 0.5f), Image(), Image(), {}, opt).empty());
  for (int w : {1, 2, 3})
    for (const auto& l : hatch_tone_lines(Image::gray(w, 7, 0.0f), Image(), Image(), {}, opt))
      for (const Vec2& p : l.points) EXPECT_TRUE(p.x >= 0 && p.x < w && p.y >= 0 && p.y < 7);
  // NaN normals and tones, degenerate prototypes.
  const Sphere s = sphere(96, 40);
  Image normals = s.normals, tone = s.tone;
  for (int x = 0; x < 96; ++x) {
    normals.at(x, 48, x % 3) = std::numeric_limits<float>::quiet_NaN();
    tone.at(x, 30) = std::numeric_limits<float>::quiet_NaN();
  }
  std::vector<Polyline> protos(4);
  protos[0].points = {{1, 1}};
  protos[1].points = {{0, 0}, {std::numeric_limits<double>::infinity(), 3}};
  protos[2].points = {{0, 0}, {5, 0}, {5, 5}};
  protos[2].closed = true;
  protos[3].points = {{0, 0}, {0.5, 0.5}};
  HatchOptions warp = opt;
  warp.warp_px = 24;
  warp.resolution_px = 96;
  for (const auto& prototypes : {protos, wiggly_prototypes()}) {
    const auto lines = hatch_tone_lines(tone, normals, s.mask, prototypes, warp);
    EXPECT_FALSE(lines.empty());
    for (const auto& l : lines)
      for (const Vec2& p : l.points) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
  }
  // Mismatched sizes are a broken invariant.
  EXPECT_THROW(hatch_tone_lines(Image::gray(8, 8, 0.5f), Image(), Image::gray(9, 8, 1.0f), {}, opt), std::logic_error);
}

TEST(RasterizeStrokes, AreaPerLengthAndOverlapsCountOnce) {
  Polyline l;  // 180 px long, at a fractional position, resampled like hatching's output
  for (int i = 0; i <= 180; ++i) l.points.push_back({10.3 + i, 50.7});
  for (double w : {1.0, 2.0, 3.4}) {
    const double expected = 180 * w + kPi * 0.25 * w * w;
    const double a = image_sum(rasterize_strokes({l}, w, 200, 100));
    EXPECT_NEAR(a, expected, 0.01 * expected) << "width " << w;
    // The same stroke twice, and a copy shifted by half its width: overlaps count once.
    Polyline shifted = l;
    for (Vec2& p : shifted.points) p.y += 0.5 * w;
    EXPECT_NEAR(image_sum(rasterize_strokes({l, l}, w, 200, 100)), a, 1e-3);
    // Union: the band 1.5 w wide, and at the ends halves of two discs of radius r = w / 2
    // whose centres are r apart (2 pi r^2 minus their lens).
    const double r = 0.5 * w, lens = 2 * r * r * std::acos(0.5) - 0.5 * r * std::sqrt(3.0) * r;
    EXPECT_NEAR(image_sum(rasterize_strokes({l, shifted}, w, 200, 100)), 180 * 1.5 * w + 2 * kPi * r * r - lens, 0.01 * expected);
  }
  // A slanted two-point stroke, a dot, a closed square.
  Polyline slant;
  slant.points = {{20.2, 20.9}, {120.6, 80.1}};
  const double len = length(slant.points[1] - slant.points[0]);
  EXPECT_NEAR(image_sum(rasterize_strokes({slant}, 2.5, 150, 100)), len * 2.5 + kPi * 1.5625, 0.01 * len * 2.5);
  Polyline dot;
  dot.points = {{30.5, 30.5}};
  EXPECT_NEAR(image_sum(rasterize_strokes({dot}, 10, 64, 64)), kPi * 25, 0.01 * kPi * 25);
  Polyline square;
  square.points = {{10, 10}, {50, 10}, {50, 50}, {10, 50}};
  square.closed = true;
  // Within 1 px of the square's outline: 42² with rounded outer corners minus the 38² hole.
  EXPECT_NEAR(image_sum(rasterize_strokes({square}, 2, 64, 64)), 42 * 42 - (4 - kPi) - 38 * 38, 0.01 * 320);
  // Coverage stays in [0, 1]; nothing outside the image; empty input.
  const Image many = rasterize_strokes({l, slant, square}, 6, 100, 60);
  for (float v : many.data()) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
  EXPECT_EQ(image_sum(rasterize_strokes({}, 2, 10, 10)), 0.0);
  EXPECT_TRUE(rasterize_strokes({l}, 2, 0, 10).empty());
}

}  // namespace
}  // namespace inkmat
