// Stipple placement (stipple.h) and the quality measures (quality.h): tone follows the target,
// masks are respected, determinism, exact counts, blue-noise statistics, tone fidelity on a
// shaded sphere, and the measures themselves on known cases.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/hash.h>
#include <inkmat/reports/quality.h>
#include <inkmat/ink/hilbert.h>
#include <inkmat/ink/stipple.h>

#include "test_support.h"

namespace inkmat {
namespace {

std::vector<Vec2> white_noise(int n, int w, int h, std::uint64_t seed) {
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t k = mix64(seed + static_cast<std::uint64_t>(i) * 2);
    p.push_back({unit_double(k) * w, unit_double(mix64(k + 1)) * h});
  }
  return p;
}

double image_sum(const Image& img) {
  double s = 0;
  for (float v : img.data()) s += static_cast<double>(v);
  return s;
}

double low_frequency_energy(const std::vector<Vec2>& pts, int size) {
  const NeighbourStats nn = nearest_neighbour_stats(pts);
  const std::vector<double> ps = radial_power_spectrum(pts, size, size);
  const int ring = static_cast<int>(std::lround(size / nn.mean));
  double low = 0;
  int n = 0;
  for (int b = 1; b < ring / 2 && b < static_cast<int>(ps.size()); ++b, ++n) low += ps[static_cast<std::size_t>(b)];
  return n ? low / n : std::numeric_limits<double>::quiet_NaN();
}

TEST(StippleTone, DensityFallsAsToneRises) {
  const int w = 256, h = 96;
  Image ramp = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ramp.at(x, y) = static_cast<float>(0.85 - 0.8 * (x + 0.5) / w);  // tone rises to the right
  StippleOptions opt;
  opt.dot_diameter_px = 2.5;
  const std::vector<Vec2> pts = place_stipples(ramp, opt);
  ASSERT_FALSE(pts.empty());
  std::vector<int> band(8, 0);
  for (const Vec2& p : pts) ++band[static_cast<std::size_t>(std::clamp(static_cast<int>(p.x / (w / 8)), 0, 7))];
  for (std::size_t b = 1; b < band.size(); ++b) EXPECT_LT(band[b], band[b - 1]) << "band " << b;
}

TEST(StippleMask, NoDotWhereCoverageIsZero) {
  Image mask;
  const Image target = shaded_sphere_target(160, 60, &mask);
  StippleOptions opt;
  opt.dot_diameter_px = 2;
  const std::vector<Vec2> pts = place_stipples(target, opt);
  ASSERT_GT(pts.size(), 100u);
  for (const Vec2& p : pts) {
    const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
    ASSERT_TRUE(x >= 0 && y >= 0 && x < 160 && y < 160);
    EXPECT_GT(target.at(x, y), 0.0f) << p.x << "," << p.y;
  }
}

TEST(StippleDeterminism, SameSeedSamePointsOtherSeedOthers) {
  const Image target = shaded_sphere_target(128, 50, nullptr);
  StippleOptions a;
  a.dot_diameter_px = 2;
  a.seed = 11;
  StippleOptions b = a;
  b.seed = 12;
  const auto p1 = place_stipples(target, a), p2 = place_stipples(target, a), p3 = place_stipples(target, b);
  EXPECT_EQ(p1, p2);
  EXPECT_NE(p1, p3);
}

TEST(StippleCount, GivesExactlyThatMany) {
  const Image target = shaded_sphere_target(128, 50, nullptr);
  for (int n : {1, 7, 1234}) {
    StippleOptions opt;
    opt.count = n;
    EXPECT_EQ(place_stipples(target, opt).size(), static_cast<std::size_t>(n));
  }
}

TEST(StippleEdgeCases, EmptyZeroTinyAndNaN) {
  EXPECT_TRUE(place_stipples(Image::gray(64, 64, 0.0f), {}).empty());
  StippleOptions counted;
  counted.count = 10;
  EXPECT_TRUE(place_stipples(Image::gray(64, 64, 0.0f), counted).empty());
  EXPECT_TRUE(place_stipples(Image(), {}).empty());
  const auto one = place_stipples(Image::gray(1, 1, 1.0f), counted);
  ASSERT_EQ(one.size(), 10u);
  for (const Vec2& p : one) EXPECT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
  Image nan = Image::gray(20, 10, 0.5f);
  nan.at(3, 3) = std::numeric_limits<float>::quiet_NaN();
  nan.at(4, 3) = std::numeric_limits<float>::infinity();
  for (const Vec2& p : place_stipples(nan, {})) EXPECT_TRUE(std::isfinite(p.x) && std::isfinite(p.y));
}

TEST(StippleBlueNoise, FlatToneEvenSpacingAndLowFrequencyEnergy) {
  const int size = testing::sanitized() ? 256 : 512;
  const Image target = Image::gray(size, size, 0.2f);
  StippleOptions opt;
  opt.dot_diameter_px = 2;
  const std::vector<Vec2> pts = place_stipples(target, opt);
  const NeighbourStats nn = nearest_neighbour_stats(pts);
  EXPECT_LE(nn.cv, 0.08);
  EXPECT_LT(low_frequency_energy(pts, size), 0.1);  // white noise: 1
  // The ink of a flat tone.
  const ToneFidelity tf = tone_fidelity(rasterize_dots(pts, opt.dot_diameter_px, size, size), target, 2 * nn.mean);
  EXPECT_NEAR(tf.ink_ratio, 1.0, 0.03);
}

TEST(StippleTone, ShadedSphereMatchesTarget) {
  const int size = testing::sanitized() ? 256 : 512;
  Image mask;
  const Image target = shaded_sphere_target(size, 0.47 * size, &mask);
  StippleOptions opt;
  opt.dot_diameter_px = size / 170.0;
  const std::vector<Vec2> pts = place_stipples(target, opt);
  const Image drawn = rasterize_dots(pts, opt.dot_diameter_px, size, size);
  const NeighbourStats nn = nearest_neighbour_stats(pts);
  for (const Image& m : {Image(), mask}) {
    const ToneFidelity tf = tone_fidelity(drawn, target, 2 * nn.mean, m);
    EXPECT_LE(tf.mae, 0.02);
    EXPECT_GE(tf.ssim, 0.97);
    EXPECT_NEAR(tf.ink_ratio, 1.0, 0.03);
  }
}

TEST(InkQuality, DiscAreaAndOverlapsCountOnce) {
  const double r = 5;
  const Image one = rasterize_dots({{20.3, 17.6}}, 2 * r, 48, 40);
  EXPECT_NEAR(image_sum(one), kPi * r * r, 0.01 * kPi * r * r);
  for (float v : one.data()) EXPECT_TRUE(v >= 0.0f && v <= 1.0f);
  const Image twice = rasterize_dots({{20.3, 17.6}, {20.3, 17.6}}, 2 * r, 48, 40);
  EXPECT_NEAR(image_sum(twice), image_sum(one), 1e-9);
  const Image two = rasterize_dots({{12, 12}, {32, 25}}, 2 * r, 48, 40);
  EXPECT_NEAR(image_sum(two), 2 * kPi * r * r, 0.02 * kPi * r * r);
  // Partly overlapping: less than two discs, more than one.
  const double s = image_sum(rasterize_dots({{20, 20}, {25, 20}}, 2 * r, 48, 40));
  EXPECT_LT(s, 1.8 * kPi * r * r);
  EXPECT_GT(s, 1.2 * kPi * r * r);
}

TEST(InkQuality, SsimOfItselfIsOneAndBlurKeepsTheMean) {
  Image img = Image::gray(80, 60);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) img.at(x, y) = static_cast<float>(unit_double(mix64(static_cast<std::uint64_t>(y * 80 + x))));
  const ToneFidelity tf = tone_fidelity(img, img, 2.0);
  EXPECT_NEAR(tf.ssim, 1.0, 1e-9);
  EXPECT_NEAR(tf.mae, 0.0, 1e-12);
  EXPECT_NEAR(tf.ink_ratio, 1.0, 1e-12);
  const Image blurred = gaussian_blur(img, 3.0);
  EXPECT_NEAR(image_sum(blurred) / 4800.0, image_sum(img) / 4800.0, 1e-4);
  const ToneFidelity other = tone_fidelity(Image::gray(80, 60, 0.2f), img, 2.0);
  EXPECT_LT(other.ssim, 0.9);
}

TEST(InkQuality, WhiteNoiseStatistics) {
  const int size = 512;
  const std::vector<Vec2> pts = white_noise(20000, size, size, 5);
  const NeighbourStats nn = nearest_neighbour_stats(pts);
  EXPECT_NEAR(nn.cv, 0.52, 0.03);
  EXPECT_NEAR(nn.mean, 0.5 * std::sqrt(size * size / 20000.0), 0.05 * nn.mean);  // Poisson: 1/(2 sqrt(rho))
  const std::vector<double> ps = radial_power_spectrum(pts, size, size);
  double mean = 0;
  for (std::size_t b = 1; b < ps.size(); ++b) mean += ps[b];
  mean /= static_cast<double>(ps.size() - 1);
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(ps[ps.size() - 1], 1.0, 0.1);
  EXPECT_NEAR(low_frequency_energy(pts, size), 1.0, 0.25);
}


// The block walk (hilbert.h) visits exactly the cells the index-by-index walk visits, in the
// same order, for grids of every shape, and skips exactly the blocks it is told to.
TEST(HilbertWalk, BlocksGiveTheCellByCellOrderAndSkipWhatTheyAreTold) {
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{1, 1}, {5, 3}, {15, 17}, {16, 16}, {17, 16}, {100, 37}, {64, 300}, {513, 255}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    std::uint32_t n = 1;
    while (n < static_cast<std::uint32_t>(std::max(w, h))) n *= 2;
    // Every third block (by its column and row) is left out.
    auto wanted = [](int bx, int by) { return (bx + 2 * by) % 3 != 0; };
    std::vector<std::pair<std::uint32_t, std::uint32_t>> expected, all, got, got_all;
    for (std::uint64_t d = 0; d < static_cast<std::uint64_t>(n) * n; ++d) {
      std::uint32_t x, y;
      hilbert_d2xy(n, d, x, y);
      if (x >= static_cast<std::uint32_t>(w) || y >= static_cast<std::uint32_t>(h)) continue;
      all.emplace_back(x, y);
      if (n < kHilbertBlock || wanted(static_cast<int>(x / kHilbertBlock), static_cast<int>(y / kHilbertBlock))) expected.emplace_back(x, y);
    }
    ASSERT_EQ(all.size(), static_cast<std::size_t>(w) * h) << "the reference visits every cell once";
    hilbert_walk(w, h, wanted, [&](std::uint32_t x, std::uint32_t y) {
      got.emplace_back(x, y);
      return true;
    });
    hilbert_walk(w, h, [](int, int) { return true; }, [&](std::uint32_t x, std::uint32_t y) {
      got_all.emplace_back(x, y);
      return true;
    });
    EXPECT_EQ(got, expected);
    EXPECT_EQ(got_all, all);
    // It stops when told to.
    std::size_t visits = 0;
    hilbert_walk(w, h, [](int, int) { return true; }, [&](std::uint32_t, std::uint32_t) { return ++visits < 7; });
    EXPECT_EQ(visits, std::min<std::size_t>(7, all.size()));
  }
}

}  // namespace
}  // namespace inkmat
