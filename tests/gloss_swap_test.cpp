// The gloss-preserving swap of §5.3 (ink/gloss_swap.h) and the warp of §5.2 (ink/warp.h).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/hash.h>
#include <inkmat/ink/gloss_swap.h>
#include <inkmat/ink/warp.h>

namespace inkmat {
namespace {

// An untextured highlight: a smooth blob; the textured one: the same energy broken into
// sparkles spread wider (what a bumpy normal map does to a highlight).
struct Maps {
  Image textured, untextured;
};
Maps highlight_maps(int size) {
  Maps m{Image::gray(size, size), Image::gray(size, size)};
  const double c = size / 2.0, r = size / 8.0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double d2 = ((x + 0.5 - c) * (x + 0.5 - c) + (y + 0.5 - c) * (y + 0.5 - c)) / (r * r);
      m.untextured.at(x, y) = static_cast<float>(std::exp(-d2));
      // Sparkles on a lattice, inside a wider envelope.
      const bool sparkle = ((x / 4) + (y / 4)) % 3 == 0;
      m.textured.at(x, y) = static_cast<float>(sparkle ? 2.5 * std::exp(-d2 / 4) : 0.0);
    }
  return m;
}

std::vector<Vec2> jittered_grid(int size, int step, std::uint64_t seed) {
  std::vector<Vec2> pts;
  std::uint64_t k = 0;
  for (int y = 0; y < size; y += step)
    for (int x = 0; x < size; x += step) {
      pts.push_back({x + step * unit_double(mix64(seed * 1000003 + k)), y + step * unit_double(mix64(seed * 1000003 + k + 1))});
      k += 2;
    }
  return pts;
}

TEST(GlossSwap, RemovesExactlyTheUntexturedHighlightsCount) {
  const Maps m = highlight_maps(256);
  const std::vector<Vec2> marks = jittered_grid(256, 4, 3);
  const GlossSwap s = gloss_preserving_swap(marks, m.textured, m.untextured, 0.2);
  int initial = 0, removed = 0;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    initial += s.initial[i] == MarkLabel::highlight;
    removed += !s.keep[i];
  }
  EXPECT_GT(initial, 50);
  EXPECT_EQ(removed, initial);
  EXPECT_EQ(s.highlight_count, initial);
  EXPECT_GT(s.swaps, 0);
}

TEST(GlossSwap, AfterTheSwapMoreHighlightMarksSitOnPositiveDifference) {
  const Maps m = highlight_maps(256);
  const std::vector<Vec2> marks = jittered_grid(256, 4, 9);
  const GlossSwap s = gloss_preserving_swap(marks, m.textured, m.untextured, 0.2);
  const auto on_positive = [&](const std::vector<MarkLabel>& labels) {
    int n = 0;
    for (std::size_t i = 0; i < marks.size(); ++i) {
      if (labels[i] != MarkLabel::highlight) continue;
      const int x = static_cast<int>(marks[i].x), y = static_cast<int>(marks[i].y);
      n += m.textured.at(x, y) > m.untextured.at(x, y);
    }
    return n;
  };
  EXPECT_GT(on_positive(s.swapped), on_positive(s.initial) + s.swaps / 2);
}

TEST(GlossSwap, IdenticalMapsSwapNothing) {
  const Maps m = highlight_maps(64);
  const std::vector<Vec2> marks = jittered_grid(64, 3, 1);
  const GlossSwap s = gloss_preserving_swap(marks, m.untextured, m.untextured, 0.2);
  EXPECT_EQ(s.swaps, 0);
  EXPECT_EQ(s.swapped, s.initial);
}

TEST(GlossSwap, NoHighlightKeepsEveryMark) {
  const Image zero = Image::gray(32, 32);
  const std::vector<Vec2> marks = jittered_grid(32, 2, 5);
  const GlossSwap s = gloss_preserving_swap(marks, zero, zero, 0.1);
  EXPECT_EQ(s.highlight_count, 0);
  for (bool k : s.keep) EXPECT_TRUE(k);
  // Marks off the map read 0: never highlights.
  const GlossSwap off = gloss_preserving_swap({{-5, 3}, {40, 40}}, zero, zero, -1.0);
  EXPECT_EQ(off.highlight_count, 0);
}

TEST(GlossSwap, MarkThresholdsSpreadEvenlyOverTheSoftBand) {
  const double t = 0.3, soft = 0.5;
  double lo = 1e9, hi = -1e9, sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double ti = mark_highlight_threshold(t, soft, 11, static_cast<std::size_t>(i));
    lo = std::min(lo, ti), hi = std::max(hi, ti), sum += ti;
  }
  EXPECT_GE(lo, t);  // never below the threshold: it bounds the highlight
  EXPECT_LT(hi, t * (1 + soft));
  EXPECT_LT(lo, t + 0.001);  // the whole band is used
  EXPECT_GT(hi, t * (1 + soft) - 0.001);
  EXPECT_NEAR(sum / n, t * (1 + 0.5 * soft), 0.002);
  EXPECT_EQ(mark_highlight_threshold(t, 0, 11, 5), t);
  EXPECT_NE(mark_highlight_threshold(t, soft, 11, 5), mark_highlight_threshold(t, soft, 12, 5));
}

/// Radius (from the highlight's centre) inside which a fraction of the marks is removed: the
/// highlight's edge. `width` is the falloff's scale: a broad lobe falls slowly.
struct Edge {
  double inner = 0, outer = 0;  // radii where 90% and 10% of the marks are removed
};
Edge highlight_edge(double width, double softness) {
  const int size = 256;
  Image spec = Image::gray(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double r = std::hypot(x + 0.5 - 128, y + 0.5 - 128);
      spec.at(x, y) = static_cast<float>(std::exp(-(r * r) / (2 * width * width)));
    }
  const std::vector<Vec2> marks = jittered_grid(size, 2, 5);
  const GlossSwap s = gloss_preserving_swap(marks, spec, spec, 0.3, softness, 9);
  // Removed fraction in rings of 2 px.
  std::vector<int> total(100), removed(100);
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const int ring = static_cast<int>(std::hypot(marks[i].x - 128, marks[i].y - 128) / 2);
    if (ring >= 100) continue;
    ++total[static_cast<std::size_t>(ring)];
    removed[static_cast<std::size_t>(ring)] += !s.keep[i];
  }
  Edge e;
  for (std::size_t k = 0; k < 100; ++k) {
    const double f = total[k] ? static_cast<double>(removed[k]) / total[k] : 0;
    if (f >= 0.9) e.inner = 2.0 * (k + 1);
    if (f >= 0.1) e.outer = 2.0 * (k + 1);
  }
  return e;
}

TEST(GlossSwap, SoftEdgesAreWideForBroadLobesAndNarrowForSharpOnes) {
  // Hard thresholds: the edge is one ring whatever the falloff.
  const Edge hard_broad = highlight_edge(40, 0), hard_sharp = highlight_edge(8, 0);
  EXPECT_LE(hard_broad.outer - hard_broad.inner, 4.0);
  EXPECT_LE(hard_sharp.outer - hard_sharp.inner, 4.0);
  // Soft: 90% of the marks go where the value is 0.435 (thresholds uniform in [0.3, 0.45]),
  // 10% where it is 0.315: radii 1.29 and 1.52 sigma of the Gaussian falloff, a band of 0.23
  // sigma — 9 px at sigma 40, 2 px at sigma 8.
  const Edge soft_broad = highlight_edge(40, 0.5), soft_sharp = highlight_edge(8, 0.5);
  EXPECT_GE(soft_broad.outer - soft_broad.inner, 7.0);
  EXPECT_LE(soft_sharp.outer - soft_sharp.inner, 4.0);
  EXPECT_GT(soft_broad.outer - soft_broad.inner, 3 * (soft_sharp.outer - soft_sharp.inner));
}

TEST(Warp, AlphaVanishesFacingAndOnTheSilhouetteAndPeaksHalfway) {
  EXPECT_EQ(warp_alpha(0.0, 100), 0.0);
  EXPECT_EQ(warp_alpha(1.0, 100), 0.0);
  EXPECT_EQ(warp_alpha(-1.0, 100), 0.0);
  EXPECT_DOUBLE_EQ(warp_alpha(0.5, 100), 100.0 / 16);
  for (int i = 1; i < 10; ++i) EXPECT_LT(warp_alpha(0.05 * i, 1), warp_alpha(0.05 * (i + 1), 1));
  EXPECT_DOUBLE_EQ(warp_alpha(0.3, 1), warp_alpha(0.7, 1));
}

TEST(Warp, MovesAlongTheNormalsImageDirectionAndNotOffTheObject) {
  Image normals(4, 4, {"X", "Y", "Z"});
  Image mask = Image::gray(4, 4, 1.0f);
  const double nz = 0.5, nxy = std::sqrt(1 - nz * nz);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      normals.at(x, y, 0) = 0;
      normals.at(x, y, 1) = static_cast<float>(nxy);  // normal tilted up (camera y)
      normals.at(x, y, 2) = static_cast<float>(nz);
    }
  mask.at(3, 3) = 0;
  const Vec2 moved = warp_point({1.5, 1.5}, normals, mask, 16);
  EXPECT_NEAR(moved.x, 1.5, 1e-6);
  EXPECT_NEAR(moved.y, 1.5 - 1.0, 1e-6);  // up in the image = fewer rows; alpha = 16/16
  EXPECT_EQ(warp_point({3.5, 3.5}, normals, mask, 16), (Vec2{3.5, 3.5}));
  EXPECT_EQ(warp_point({-1, 2}, normals, mask, 16), (Vec2{-1, 2}));
}

}  // namespace
}  // namespace inkmat
