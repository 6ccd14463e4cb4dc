// Texture parameters of §4.3: roughness (spectrum of the normal map's gradient), the intensity
// images, dominant orientations (histogram + circular top-hat) and feature lines. Expected
// values come from the construction of each input (a sinusoid's frequency, a stripe's angle, a
// disc's perimeter), never from the implementation's output.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/fft.h>
#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>
#include <inkmat/material/procedural.h>

#include "test_support.h"

namespace inkmat {
namespace {

constexpr double kDeg = kPi / 180;

bool sanitized() { return testing::sanitized(); }

/// Height sin(2 pi f t / L) along x (t = x, L = width) or along y (t = y, L = height).
Image sinusoid_height(int w, int h, double f, bool along_x) {
  Image img = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      img.at(x, y) = static_cast<float>(along_x ? std::sin(2 * kPi * f * x / w) : std::sin(2 * kPi * f * y / h));
  return img;
}

/// Normals with a maximum slope of about 0.5 for a unit-amplitude sinusoid of `cycles_per_px`.
Image sinusoid_normals(const Image& height, double cycles_per_px) {
  return normals_from_height(height, 0.5 / (2 * kPi * cycles_per_px));
}

/// Pearson correlation of the first channels of two images of the same size.
double correlation(const Image& a, const Image& b) {
  const std::size_t n = a.pixel_count();
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ma += static_cast<double>(a.data()[i]);
    mb += static_cast<double>(b.data()[i]);
  }
  ma /= static_cast<double>(n);
  mb /= static_cast<double>(n);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double da = static_cast<double>(a.data()[i]) - ma, db = static_cast<double>(b.data()[i]) - mb;
    sab += da * db;
    saa += da * da;
    sbb += db * db;
  }
  return sab / std::sqrt(saa * sbb);
}

using testing::angle_diff_mod;

// ---------------------------------------------------------------------------------------------
// Roughness

TEST(Roughness, SinusoidAlongXGivesHalfPeriod) {
  for (int s : {64, 256, 512}) {
    for (double f : {3.0, 8.0, 19.0, 40.0, 100.0}) {
      if (f >= s / 2.0) continue;
      const Image n = sinusoid_normals(sinusoid_height(s, s, f, true), f / s);
      const Roughness r = measure_roughness(n);
      ASSERT_TRUE(r.roughness_px.has_value()) << "S=" << s << " f=" << f;
      EXPECT_EQ(r.side, s);
      EXPECT_NEAR(*r.roughness_px, s / (2 * f), 0.02 * s / (2 * f)) << "S=" << s << " f=" << f;
      EXPECT_NEAR(r.omega_max, f, 0.02 * f);
    }
  }
}

TEST(Roughness, SinusoidAlongYGivesHalfPeriod) {
  for (double f : {3.0, 19.0, 40.0}) {
    const Image n = sinusoid_normals(sinusoid_height(256, 256, f, false), f / 256);
    const Roughness r = measure_roughness(n);
    ASSERT_TRUE(r.roughness_px.has_value());
    EXPECT_NEAR(*r.roughness_px, 128 / f, 0.02 * 128 / f) << "f=" << f;
  }
}

TEST(Roughness, NonSquareMapsCountInPixels) {
  // W != H: r = L / (2 f) for f cycles across the side L the sinusoid runs along, whichever
  // side S is (r = 1 / (2 f_peak), f_peak in cycles per pixel).
  struct Case {
    int w, h;
    double f;
    bool along_x;
  };
  for (const Case c : {Case{256, 128, 8, true}, Case{256, 128, 8, false}, Case{128, 256, 8, true},
                       Case{128, 256, 19, false}, Case{300, 200, 10, true}, Case{300, 200, 10, false}}) {
    const int l = c.along_x ? c.w : c.h;
    const Image n = sinusoid_normals(sinusoid_height(c.w, c.h, c.f, c.along_x), c.f / l);
    const Roughness r = measure_roughness(n);
    ASSERT_TRUE(r.roughness_px.has_value());
    EXPECT_EQ(r.side, std::max(c.w, c.h));
    EXPECT_NEAR(*r.roughness_px, l / (2 * c.f), 0.02 * l / (2 * c.f))
        << c.w << "x" << c.h << " f=" << c.f << (c.along_x ? " along x" : " along y");
  }
}

TEST(Roughness, DiagonalSinusoidFallsBetweenBins) {
  // sin(2 pi f (x + y) / S): |k| = f sqrt(2) / S, between two integer bins.
  const int s = 256;
  for (double f : {5.0, 13.0}) {
    Image hgt = Image::gray(s, s);
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) hgt.at(x, y) = static_cast<float>(std::sin(2 * kPi * f * (x + y) / s));
    const Roughness r = measure_roughness(sinusoid_normals(hgt, f * std::sqrt(2.0) / s));
    ASSERT_TRUE(r.roughness_px.has_value());
    const double expected = s / (2 * f * std::sqrt(2.0));
    EXPECT_NEAR(*r.roughness_px, expected, 0.02 * expected) << "f=" << f;
  }
}

TEST(Roughness, FlatMapHasNone) {
  const Roughness r = measure_roughness(flat_normals(128, 96));
  EXPECT_FALSE(r.roughness_px.has_value());
  EXPECT_EQ(r.side, 128);
}

TEST(Roughness, SpectrumIsTheRadialAverageOfTheDerivativeEnergy) {
  // White noise in n_x has a flat power spectrum, so its exact derivative has energy
  // (2 pi |k|)^2 per frequency: the radially *averaged* spectrum grows as omega^2 (a ring's sum
  // would grow as omega^3, 6x more over this range).
  const int s = 256;
  Image n(s, s, {"X", "Y", "Z"});
  std::uint64_t state = 12345;
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      n.at(x, y, 0) = static_cast<float>(static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
    }
  const Roughness r = measure_roughness(n);
  double lo = 1e300, hi = 0;
  for (int w = 20; w <= 120; ++w) {
    const double ratio = r.spectrum[static_cast<std::size_t>(w)] / (w * w);
    lo = std::min(lo, ratio);
    hi = std::max(hi, ratio);
  }
  EXPECT_LT(hi / lo, 1.6);
  EXPECT_GE(static_cast<int>(r.spectrum.size()), static_cast<int>(s * std::sqrt(0.5)) + 1);
  // The peak is searched inside the Nyquist circle only: the sparse corner bins are left out.
  ASSERT_TRUE(r.roughness_px.has_value());
  EXPECT_LE(r.omega_max, s / 2 + 1e-9);
}

TEST(Roughness, LargerBumpsAreRougher) {
  const int s = sanitized() ? 256 : 512;
  std::vector<double> values;
  for (double radius : {4.0, 8.0, 16.0, 32.0}) {
    const int count = static_cast<int>(0.6 * s * s / (kPi * radius * radius));
    const Image n = normals_from_height(dome_bumps(s, count, radius, 7), radius);
    const Roughness r = measure_roughness(n);
    ASSERT_TRUE(r.roughness_px.has_value());
    values.push_back(*r.roughness_px);
    std::printf("dome radius %5.1f px: roughness %.2f px\n", radius, *r.roughness_px);
  }
  for (std::size_t i = 1; i < values.size(); ++i) EXPECT_GT(values[i], 1.3 * values[i - 1]);
}

// ---------------------------------------------------------------------------------------------
// Intensity images

TEST(TextureIntensity, DiffuseIsRec709Luminance) {
  Image rgb = Image::rgb(2, 1);
  rgb.set_rgb(0, 0, {1, 0, 0});
  rgb.set_rgb(1, 0, {0.2, 0.4, 0.8});
  const Image y = intensity_from_diffuse(rgb);
  ASSERT_EQ(y.channels(), 1);
  EXPECT_NEAR(y.at(0, 0), 0.2126, 1e-6);
  EXPECT_NEAR(y.at(1, 0), 0.2126 * 0.2 + 0.7152 * 0.4 + 0.0722 * 0.8, 1e-6);
  Image gray = Image::gray(3, 2, 0.25f);
  gray.at(2, 1) = 0.75f;
  EXPECT_EQ(intensity_from_diffuse(gray).data(), gray.data());
}

TEST(TextureIntensity, FrankotChellappaRecoversHeight) {
  // height -> normals_from_height -> intensity_from_normals must give the height back (up to
  // offset and scale). A wrong sign of either slope (Y is up in normal maps, rows go down)
  // breaks the correlation.
  const int s = 256;
  const Image hgt = fbm_noise(s, 4, 4, 0.5, 11);
  const Image n = normals_from_height(hgt, 40);
  const Image rec = intensity_from_normals(n);
  ASSERT_EQ(rec.width(), s);
  const double c = correlation(rec, hgt);
  std::printf("Frankot-Chellappa correlation with the height: %.5f\n", c);
  EXPECT_GT(c, 0.99);
  const auto [lo, hi] = std::minmax_element(rec.data().begin(), rec.data().end());
  EXPECT_FLOAT_EQ(*lo, 0.0f);
  EXPECT_FLOAT_EQ(*hi, 1.0f);
  // Mirrored heights are not reconstructed by accident: h(x, H-1-y) correlates far less.
  Image mirrored = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) mirrored.at(x, y) = hgt.at(x, s - 1 - y);
  EXPECT_LT(correlation(rec, mirrored), 0.5);
}

TEST(TextureIntensity, FrankotChellappaDomeIsRaised) {
  // One dome on a non-square map: the maximum of the reconstruction lies on the dome.
  Image hgt = Image::gray(160, 96);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 160; ++x) {
      const double q = (std::pow(x + 0.5 - 50, 2) + std::pow(y + 0.5 - 30, 2)) / (20.0 * 20.0);
      hgt.at(x, y) = q < 1 ? static_cast<float>((1 - q) * (1 - q)) : 0.0f;
    }
  const Image rec = intensity_from_normals(normals_from_height(hgt, 10));
  const auto it = std::max_element(rec.data().begin(), rec.data().end());
  const auto i = static_cast<int>(it - rec.data().begin());
  EXPECT_NEAR(i % 160, 50, 2);
  EXPECT_NEAR(i / 160, 30, 2);
  EXPECT_GT(correlation(rec, hgt), 0.99);
}

TEST(TextureIntensity, FlatNormalsGiveConstant) {
  const Image rec = intensity_from_normals(flat_normals(64, 48));
  const auto [lo, hi] = std::minmax_element(rec.data().begin(), rec.data().end());
  EXPECT_EQ(*lo, *hi);
}

// ---------------------------------------------------------------------------------------------
// Orientations

/// Tileable stripes with (a, b) cycles per image along (x, y_up): they vary along
/// atan2(b, a) and run along that angle minus pi/2.
Image stripes(int s, int a, int b) {
  Image img = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x)
      img.at(x, y) = static_cast<float>(0.5 + 0.5 * std::sin(2 * kPi * (a * x - b * y) / s + 0.3));
  return img;
}

TEST(Orientation, ImageAngleIsCounterClockwiseWithYUp) {
  // I = sin(2 pi (x - 2 y_rows) / 32) = sin(2 pi (x + 2 y_up) / 32): at phase 0 the gradient is
  // (2 pi / 32) (1, 2) in (x, y_up), i.e. up and to the right.
  Image wave = Image::gray(32, 32);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) wave.at(x, y) = static_cast<float>(std::sin(2 * kPi * (x - 2 * y) / 32));
  const Image o = orientation_image(wave);
  ASSERT_EQ(o.channel_names(), (std::vector<std::string>{"A", "M"}));
  EXPECT_NEAR(o.at(0, 0, 0), std::atan2(2.0, 1.0), 0.01);
  EXPECT_NEAR(o.at(0, 0, 1), 2 * kPi / 32 * std::hypot(1.0, 2.0), 0.05 * 2 * kPi / 32 * std::hypot(1.0, 2.0));
  // Half a period on (x = 16), the gradient points the other way: angle + pi, still in [0, 2 pi).
  EXPECT_NEAR(o.at(16, 0, 0), std::atan2(2.0, 1.0) + kPi, 0.01);
  for (float a : std::vector<float>(o.plane(0), o.plane(0) + o.pixel_count())) {
    EXPECT_GE(a, 0.0f);
    EXPECT_LT(a, static_cast<float>(2 * kPi));
  }
}

TEST(Orientation, StripesGiveOneDominantOrientation) {
  const int s = 256;
  const double k = 20;  // cycles across the image, about 13 px per period
  for (double phi_deg : {0.0, 17.0, 45.0, 90.0, 123.0, 160.0}) {
    const double theta = phi_deg * kDeg + kPi / 2;  // the direction the stripes vary along
    const int a = static_cast<int>(std::lround(k * std::cos(theta)));
    const int b = static_cast<int>(std::lround(k * std::sin(theta)));
    const double exact = std::fmod(std::atan2(b, a) - kPi / 2 + 2 * kPi, kPi);
    const Orientations o = measure_orientations(stripes(s, a, b));
    ASSERT_EQ(o.dominant_orientations_rad.size(), 1u) << "phi " << phi_deg;
    EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], exact, kPi), 1 * kDeg)
        << "phi " << phi_deg << " (exact " << exact / kDeg << " deg): got " << o.dominant_orientations_rad[0] / kDeg;
    EXPECT_LT(angle_diff_mod(exact, phi_deg * kDeg, kPi), 3 * kDeg);  // the lattice vector is close to phi
    ASSERT_EQ(o.gradient_peaks_rad.size(), 2u);
    EXPECT_NEAR(o.gradient_peaks_rad[1] - o.gradient_peaks_rad[0], kPi, 1 * kDeg);
    double sum = 0;
    for (double v : o.histogram) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    const double peak = *std::max_element(o.tophat.begin(), o.tophat.end());
    std::printf("stripes %5.1f deg (exact %7.3f): dominant %7.3f, top-hat peak %.2f / bins = %.1f x threshold\n",
                phi_deg, exact / kDeg, o.dominant_orientations_rad[0] / kDeg, peak * 360,
                peak * 360 / OrientationOptions{}.peak_threshold);
  }
}

double largest_tophat(const Orientations& o) { return *std::max_element(o.tophat.begin(), o.tophat.end()); }

TEST(Orientation, IsotropicTexturesGiveNone) {
  const int s = sanitized() ? 256 : 512;
  const OrientationOptions options;
  const double threshold = options.peak_threshold / options.bins;
  auto check = [&](const std::string& name, const Image& img) {
    const Orientations o = measure_orientations(img, options);
    std::printf("%-28s largest top-hat %.5f = %.2f x threshold, %zu gradient peaks\n", name.c_str(), largest_tophat(o),
                largest_tophat(o) / threshold, o.gradient_peaks_rad.size());
    EXPECT_TRUE(o.dominant_orientations_rad.empty()) << name;
  };
  // Value noise: the lattice gives axis-aligned spikes (see texture.h); all base frequencies
  // from 2 (a few cells: random large-scale anisotropy) to 32 (8..16 px cells).
  for (int base : {2, 4, 8, 16, 32})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const int octaves = base >= 16 ? 3 : 5;
      check("fbm_noise(" + std::to_string(base) + ", " + std::to_string(octaves) + ") seed " + std::to_string(seed),
            fbm_noise(s, base, octaves, 0.5, seed));
    }
  check("dome_bumps r=10", dome_bumps(s, s * s / 300, 10, 5));
  check("dome_bumps r=24", dome_bumps(s, s * s / 1800, 24, 6));
  Image rings = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      const double r = std::hypot(x + 0.5 - s / 2.0, y + 0.5 - s / 2.0);
      rings.at(x, y) = static_cast<float>(std::cos(2 * kPi * r / 16) * std::exp(-r * r / (2 * std::pow(s / 6.0, 2))));
    }
  check("radial rings", rings);
}

TEST(Orientation, FlatImageGivesNone) {
  const Orientations o = measure_orientations(Image::gray(64, 64, 0.5f));
  EXPECT_TRUE(o.gradient_peaks_rad.empty());
  EXPECT_TRUE(o.dominant_orientations_rad.empty());
  ASSERT_EQ(o.histogram.size(), 360u);
  EXPECT_EQ(*std::max_element(o.histogram.begin(), o.histogram.end()), 0.0);
}

TEST(Orientation, CrossHatchGivesTwo) {
  // The maximum of stripes running along 0 and stripes running along pi/2: every pixel's
  // gradient is one of the two stripes' gradients (a sum would sweep all directions).
  const int s = 256;
  Image img = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x)
      img.at(x, y) = static_cast<float>(std::max(std::sin(2 * kPi * 16 * x / s), std::sin(2 * kPi * 12 * y / s)));
  const Orientations o = measure_orientations(img);
  EXPECT_EQ(o.gradient_peaks_rad.size(), 4u);
  ASSERT_EQ(o.dominant_orientations_rad.size(), 2u);
  EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], 0, kPi), 1 * kDeg);
  EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[1], kPi / 2, kPi), 1 * kDeg);
}

TEST(Orientation, UnpairedPeakIsKept) {
  // Discs filled with a ramp rising along x, on a zero background: inside, every gradient has
  // angle 0; the rim's steps point inwards with heights varying around the disc, spread over
  // [pi/2, 3 pi/2]. One narrow gradient peak at 0, nothing narrow at pi: still a stroke
  // direction (pi/2).
  const int s = 256, cell = 64;
  const double radius = 26;
  Image img = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) {
      const double dx = x % cell + 0.5 - cell / 2.0, dy = y % cell + 0.5 - cell / 2.0;
      if (std::hypot(dx, dy) <= radius) img.at(x, y) = static_cast<float>(0.2 + 0.8 * (dx + radius) / (2 * radius));
    }
  const Orientations o = measure_orientations(img);
  std::printf("ramp discs: gradient peaks");
  for (double p : o.gradient_peaks_rad) std::printf(" %.2f deg", p / kDeg);
  std::printf(", top-hat at 0: %.2f, at pi: %.2f (x 1/bins)\n", o.tophat.front() * 360, o.tophat[180] * 360);
  ASSERT_EQ(o.gradient_peaks_rad.size(), 1u);
  EXPECT_LT(angle_diff_mod(o.gradient_peaks_rad[0], 0, 2 * kPi), 1 * kDeg);
  ASSERT_EQ(o.dominant_orientations_rad.size(), 1u);
  EXPECT_LT(angle_diff_mod(o.dominant_orientations_rad[0], kPi / 2, kPi), 1 * kDeg);
}

// ---------------------------------------------------------------------------------------------
// Feature lines

Image discs(int w, int h, const std::vector<std::array<double, 3>>& list) {
  Image img = Image::gray(w, h, 0.1f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (const auto& d : list)
        if (std::hypot(x + 0.5 - d[0], y + 0.5 - d[1]) <= d[2]) img.at(x, y) = 0.9f;
  return img;
}

TEST(FeatureLine, DiscGivesOneClosedCircle) {
  struct Case {
    int w, h;
    double cx, cy, r;
  };
  for (const Case c : {Case{256, 256, 128, 128, 40}, Case{300, 300, 140.3, 151.7, 100}, Case{256, 200, 70, 90, 25}}) {
    const auto lines = extract_feature_lines(discs(c.w, c.h, {{c.cx, c.cy, c.r}}));
    ASSERT_EQ(lines.size(), 1u) << "R=" << c.r;
    const Polyline& line = lines[0];
    EXPECT_TRUE(line.closed);
    EXPECT_NEAR(polyline_length(line), 2 * kPi * c.r, 0.03 * 2 * kPi * c.r) << "R=" << c.r;
    double mx = 0, my = 0;
    for (const Vec2& p : line.points) {
      mx += p.x;
      my += p.y;
      EXPECT_NEAR(std::hypot(p.x - c.cx, p.y - c.cy), c.r, 1.0);
    }
    EXPECT_NEAR(mx / line.points.size(), c.cx, 1.0);
    EXPECT_NEAR(my / line.points.size(), c.cy, 1.0);
    std::printf("disc R=%.0f: %zu vertices, length %.2f (2 pi R = %.2f)\n", c.r, line.points.size(),
                polyline_length(line), 2 * kPi * c.r);
  }
}

TEST(FeatureLine, TwoDiscsGiveTwoLines) {
  const auto lines = extract_feature_lines(discs(256, 256, {{70, 80, 30}, {180, 170, 45}}));
  ASSERT_EQ(lines.size(), 2u);
  std::vector<double> lengths = {polyline_length(lines[0]), polyline_length(lines[1])};
  std::sort(lengths.begin(), lengths.end());
  EXPECT_NEAR(lengths[0], 2 * kPi * 30, 0.03 * 2 * kPi * 30);
  EXPECT_NEAR(lengths[1], 2 * kPi * 45, 0.03 * 2 * kPi * 45);
}

TEST(FeatureLine, ConstantImageGivesNone) {
  EXPECT_TRUE(extract_feature_lines(Image::gray(64, 64, 0.3f)).empty());
}

TEST(FeatureLine, StepGivesOpenStraightLine) {
  // A vertical step edge: one open line along it, straight, spanning the image.
  Image img = Image::gray(100, 80, 0.0f);
  for (int y = 0; y < 80; ++y)
    for (int x = 60; x < 100; ++x) img.at(x, y) = 1.0f;
  const auto lines = extract_feature_lines(img);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_FALSE(lines[0].closed);
  EXPECT_NEAR(polyline_length(lines[0]), 79, 2.0);
  for (const Vec2& p : lines[0].points) EXPECT_NEAR(p.x, 60, 1.0);
  EXPECT_LE(lines[0].points.size(), 3u);  // simplified to (almost) its two ends
}

TEST(FeatureLine, ShortChainsAreDropped) {
  // A disc of radius 10 has a perimeter of about 63 px.
  const Image img = discs(64, 64, {{32, 32, 10}});
  FeatureLineOptions options;
  options.min_length_px = 80;
  EXPECT_TRUE(extract_feature_lines(img, options).empty());
  options.min_length_px = 40;
  EXPECT_EQ(extract_feature_lines(img, options).size(), 1u);
}

TEST(FeatureLine, CrossingGivesOpenArms) {
  // A 2x2 checkerboard: a vertical and a horizontal boundary crossing at the centre, where the
  // gradient vanishes (a saddle) and Canny leaves a gap of a pixel or two. Open arms, no
  // closed line, spanning both boundaries.
  const int s = 120;
  Image img = Image::gray(s, s);
  for (int y = 0; y < s; ++y)
    for (int x = 0; x < s; ++x) img.at(x, y) = ((x < s / 2) == (y < s / 2)) ? 1.0f : 0.0f;
  FeatureLineOptions options;
  options.smoothing_px = 0;  // keep the arms straight up to their ends
  const auto lines = extract_feature_lines(img, options);
  ASSERT_GE(lines.size(), 2u);
  ASSERT_LE(lines.size(), 4u);
  double total = 0;
  for (const Polyline& l : lines) {
    EXPECT_FALSE(l.closed);
    total += polyline_length(l);
  }
  EXPECT_NEAR(total, 2.0 * s, 8.0);
}

TEST(FeatureLine, RealTextureLinesAreValid) {
  INKMAT_REQUIRE_SHARED(dir, "textures/ambientcg_Rock058/Rock058_albedo.jpg");
  Image a = read_image(dir);
  decode_srgb(a);
  const Image intensity = intensity_from_diffuse(a);
  const FeatureLineOptions options;
  const auto lines = extract_feature_lines(intensity, options);
  double total = 0;
  std::size_t closed = 0;
  for (const Polyline& l : lines) {
    ASSERT_GE(l.points.size(), 2u);
    EXPECT_GT(polyline_length(l), 0.0);  // (min_length_px applies before smoothing shrinks small loops)
    for (const Vec2& p : l.points) {
      EXPECT_GE(p.x, 0.0);
      EXPECT_GE(p.y, 0.0);
      EXPECT_LE(p.x, intensity.width());
      EXPECT_LE(p.y, intensity.height());
    }
    total += polyline_length(l);
    closed += l.closed ? 1 : 0;
  }
  std::printf("Rock058 diffuse: %zu feature lines (%zu closed), %.0f px in all\n", lines.size(), closed, total);
  EXPECT_GT(lines.size(), 0u);
}

TEST(FeatureLine, PolylineLength) {
  Polyline p{{{0, 0}, {3, 0}, {3, 4}}, false};
  EXPECT_DOUBLE_EQ(polyline_length(p), 7);
  p.closed = true;
  EXPECT_DOUBLE_EQ(polyline_length(p), 12);
}


// ---------------------------------------------------------------------------------------------
// Real textures (../shared/data/textures, ambientCG, 1024^2 JPGs; Bricks102 1024x512)

struct RealTexture {
  const char* name;
  const char* folder;
  const char* albedo;
  const char* normal;  // OpenGL convention (+Y up), see TextureReal.NormalMapsAreOpenGL
  const char* displacement;
};
constexpr RealTexture kReal[] = {
    {"Bark014", "ambientcg_Bark014", "Bark014_albedo.jpg", "Bark014_normal.jpg", "Bark014_displacement.jpg"},
    {"Rock058", "ambientcg_Rock058", "Rock058_albedo.jpg", "Rock058_normal.jpg", "Rock058_displacement.jpg"},
    {"Bricks102", "ambientcg_Bricks102", "Bricks102_1K-JPG_Color.jpg", "Bricks102_1K-JPG_NormalGL.jpg",
     "Bricks102_1K-JPG_Displacement.jpg"},
    {"Metal049A", "ambientcg_Metal049A", "Metal049A_1K-JPG_Color.jpg", "Metal049A_1K-JPG_NormalGL.jpg",
     "Metal049A_1K-JPG_Displacement.jpg"},
    {"Metal055A", "ambientcg_Metal055A", "Metal055A_albedo.jpg", "Metal055A_normal.jpg", "Metal055A_displacement.jpg"},
};
const RealTexture& real_texture(const std::string& name) {
  for (const RealTexture& t : kReal)
    if (name == t.name) return t;
  throw std::runtime_error("no texture " + name);
}

/// A normal-map file (8-bit RGB, n = 2 rgb - 1) in our convention; DirectX files flip Y.
Image decode_normal_map(const Image& rgb, bool directx) {
  Image n(rgb.width(), rgb.height(), {"X", "Y", "Z"});
  for (int y = 0; y < rgb.height(); ++y)
    for (int x = 0; x < rgb.width(); ++x) {
      Vec3 v = rgb.rgb_at(x, y) * 2.0 - Vec3{1, 1, 1};
      if (directx) v.y = -v.y;
      n.set_rgb(x, y, normalize(v));
    }
  return n;
}

Image diffuse_intensity(const std::string& path) {
  Image a = read_image(path);
  decode_srgb(a);
  return intensity_from_diffuse(a);
}

/// Correlations of (nx, ny) with the slopes (-dh/dx, -dh/dy_up) of a height map: both near +1
/// when the normal map is in our (OpenGL) convention and the height map is a height.
std::pair<double, double> slope_correlations(const Image& n, const Image& height) {
  const int w = n.width(), h = n.height();
  Image sx = Image::gray(w, h), sy = Image::gray(w, h), nx = Image::gray(w, h), ny = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      sx.at(x, y) = -0.5f * (height.at((x + 1) % w, y) - height.at((x + w - 1) % w, y));
      sy.at(x, y) = -0.5f * (height.at(x, (y + h - 1) % h) - height.at(x, (y + 1) % h));  // -dh/dy_up
      nx.at(x, y) = n.at(x, y, 0);
      ny.at(x, y) = n.at(x, y, 1);
    }
  return {correlation(nx, sx), correlation(ny, sy)};
}

/// Independent bump size of a height map: the lag (px) at which its radially averaged
/// autocorrelation first drops below 1/2; empty for a constant map.
std::optional<double> autocorrelation_half_width(const Image& height) {
  const int w = height.width(), h = height.height();
  const std::size_t n = height.pixel_count();
  const RealFft2d fft(w, h);
  const FftBuffer<Complex> spec = fft.buffer();
  double mean = 0;
  for (float v : height.data()) mean += static_cast<double>(v);
  mean /= static_cast<double>(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) fft.real_row(spec.data(), y)[x] = static_cast<double>(height.at(x, y)) - mean;
  fft.forward(spec.data());
  for (std::size_t i = 0; i < fft.spectrum_size(); ++i) spec[i] = std::norm(spec[i]);  // Wiener-Khinchin
  fft.inverse(spec.data());
  const int max_lag = std::min(w, h) / 2;
  std::vector<double> sum(static_cast<std::size_t>(max_lag) + 1, 0.0), count(sum.size(), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int dx = x <= w / 2 ? x : x - w, dy = y <= h / 2 ? y : y - h;
      const auto r = static_cast<std::size_t>(std::lround(std::hypot(dx, dy)));
      if (r > static_cast<std::size_t>(max_lag)) continue;
      sum[r] += fft.real_row(spec.data(), y)[x];
      count[r] += 1;
    }
  if (!(sum[0] > 1e-9 * static_cast<double>(n) * static_cast<double>(n))) return std::nullopt;
  const double a0 = sum[0] / count[0];
  for (std::size_t r = 1; r < sum.size(); ++r) {
    const double a = sum[r] / count[r] / a0, prev = sum[r - 1] / count[r - 1] / a0;
    if (a < 0.5) return static_cast<double>(r - 1) + (prev - 0.5) / (prev - a);
  }
  return std::nullopt;
}

std::string degrees(const std::vector<double>& angles) {
  std::string s = "{";
  for (double a : angles) s += (s.size() > 1 ? ", " : "") + std::to_string(static_cast<int>(std::lround(a / kDeg)));
  return s + "} deg";
}

TEST(TextureReal, NormalMapsAreOpenGL) {
  // ../shared/data/README.md leaves open whether the renamed normal.jpg files are OpenGL or
  // DirectX. Against their own displacement maps, both slopes correlate positively when read
  // as OpenGL; the Bricks102 DirectX file does so only with Y flipped.
  INKMAT_REQUIRE_SHARED(dir, "textures");
  for (const char* name : {"Bark014", "Rock058", "Bricks102", "Metal055A"}) {
    const RealTexture& t = real_texture(name);
    const Image n = decode_normal_map(read_image(dir + "/" + t.folder + "/" + t.normal), false);
    const auto [cx, cy] = slope_correlations(n, read_image(dir + "/" + t.folder + "/" + t.displacement));
    std::printf("%-10s corr(nx, -dh/dx) %.3f, corr(ny, -dh/dy_up) %.3f\n", name, cx, cy);
    EXPECT_GT(cx, 0.5) << name;
    EXPECT_GT(cy, 0.5) << name;
  }
  const RealTexture& b = real_texture("Bricks102");
  const Image gl = decode_normal_map(read_image(dir + "/" + b.folder + "/" + b.normal), false);
  const Image dx = decode_normal_map(read_image(dir + "/" + b.folder + "/Bricks102_1K-JPG_NormalDX.jpg"), true);
  const auto [cx, cy] = slope_correlations(dx, read_image(dir + "/" + b.folder + "/" + b.displacement));
  EXPECT_GT(cx, 0.5);
  EXPECT_GT(cy, 0.5);
  Image gl_y = Image::gray(gl.width(), gl.height()), dx_y = gl_y;
  std::copy(gl.plane(1), gl.plane(1) + gl.pixel_count(), gl_y.plane(0));
  std::copy(dx.plane(1), dx.plane(1) + dx.pixel_count(), dx_y.plane(0));
  EXPECT_GT(correlation(gl_y, dx_y), 0.99);  // the same map once DX's green is flipped
}

TEST(TextureReal, BarkHasAnOrientationRockHasNone) {
  INKMAT_REQUIRE_SHARED(dir, "textures");
  const double threshold = OrientationOptions{}.peak_threshold;
  struct Row {
    std::string name;
    Orientations diffuse, normals;
  };
  std::vector<Row> rows;
  for (const RealTexture& t : kReal) {
    const std::string folder = dir + "/" + t.folder + "/";
    const Image normals = decode_normal_map(read_image(folder + t.normal), false);
    rows.push_back({t.name, measure_orientations(diffuse_intensity(folder + t.albedo)),
                    measure_orientations(intensity_from_normals(normals))});
    const Row& r = rows.back();
    std::printf("%-10s diffuse: top-hat max %.2f x threshold, orientations %s | from normals: %.2f x, %s\n", t.name,
                largest_tophat(r.diffuse) * 360 / threshold, degrees(r.diffuse.dominant_orientations_rad).c_str(),
                largest_tophat(r.normals) * 360 / threshold, degrees(r.normals.dominant_orientations_rad).c_str());
  }
  // Bark014's grooves run down the image: gradients across them (near 0 and pi), one stroke
  // direction near pi/2, from either intensity source.
  for (const Orientations* o : {&rows[0].diffuse, &rows[0].normals}) {
    ASSERT_EQ(o->dominant_orientations_rad.size(), 1u);
    EXPECT_LT(angle_diff_mod(o->dominant_orientations_rad[0], kPi / 2, kPi), 10 * kDeg);
  }
  // Rock058 is isotropic stone.
  EXPECT_TRUE(rows[1].diffuse.dominant_orientations_rad.empty());
  EXPECT_TRUE(rows[1].normals.dominant_orientations_rad.empty());
}

TEST(TextureReal, RoughnessOrdersLikeDisplacementBumps) {
  INKMAT_REQUIRE_SHARED(dir, "textures");
  std::vector<std::optional<double>> rough, bump;
  for (const RealTexture& t : kReal) {
    const std::string folder = dir + "/" + t.folder + "/";
    const Roughness r = measure_roughness(decode_normal_map(read_image(folder + t.normal), false));
    rough.push_back(r.roughness_px);
    bump.push_back(autocorrelation_half_width(read_image(folder + t.displacement)));
    std::printf("%-10s roughness %6.2f px (omega_max %6.1f of S=%d) | displacement autocorrelation 1/2 at %s px\n", t.name,
                r.roughness_px.value_or(-1), r.omega_max, r.side,
                bump.back() ? std::to_string(*bump.back()).c_str() : "- (constant map)");
  }
  // Bark (narrow grooves) against rock (big stones): both estimators agree, bark < rock.
  ASSERT_TRUE(rough[0] && rough[1] && bump[0] && bump[1]);
  EXPECT_LT(*bump[0], 0.5 * *bump[1]);
  EXPECT_LT(*rough[0], 0.5 * *rough[1]);
}

}  // namespace
}  // namespace inkmat
