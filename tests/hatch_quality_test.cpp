// Measures of hatched drawings (hatch_quality.h) on analytic cases: parallel lines on a flat
// tone, crossing families, line ends on one tone level or spread over a ramp, a stepped
// spacing against a smoothly varying one, solid fills, neighbouring lines' angles, and empty or
// non-finite input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/reports/hatch_quality.h>

namespace inkmat {
namespace {

constexpr double kDeg = kPi / 180;

// Straight lines at `angle` (radians, x right / y down), `spacing` apart, across a w x h image
// and a few pixels beyond it, with a point every 2 px.
std::vector<Polyline> parallel_lines(int w, int h, double angle, double spacing) {
  std::vector<Polyline> out;
  const Vec2 d(std::cos(angle), std::sin(angle)), across(-std::sin(angle), std::cos(angle)), centre(0.5 * w, 0.5 * h);
  const double reach = 0.5 * std::hypot(w, h) + 4;
  for (double o = -reach; o <= reach; o += spacing) {
    Polyline l;
    for (double t = -reach; t <= reach; t += 2) {
      const Vec2 p = centre + across * o + d * t;
      if (p.x >= -4 && p.x <= w + 4 && p.y >= -4 && p.y <= h + 4) l.points.push_back(p);
    }
    if (l.points.size() >= 2) out.push_back(l);
  }
  return out;
}

Image square_mask(int size, int margin) {  // [margin, size - margin)^2
  Image m = Image::gray(size, size);
  for (int y = margin; y < size - margin; ++y)
    for (int x = margin; x < size - margin; ++x) m.at(x, y) = 1;
  return m;
}

// Coverage falling linearly along x: tone(x) = 0.1 + 0.8 (x + 0.5) / w at pixel column x.
Image tone_ramp(int w, int h) {
  Image t = Image::gray(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) t.at(x, y) = static_cast<float>(0.9 - 0.8 * (x + 0.5) / w);
  return t;
}

Polyline segment(Vec2 a, Vec2 b) { return Polyline{{a, b}, false}; }

double axial_difference(double a, double b) {  // radians, modulo pi
  const double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

TEST(HatchQuality, ParallelLinesOnTheirFlatTone) {
  const int size = 256;
  const double pen = 1.5, spacing = 5, angle = 30 * kDeg;
  const std::vector<Polyline> lines = parallel_lines(size, size, angle, spacing);
  const Image target = Image::gray(size, size, static_cast<float>(pen / spacing));
  const Image mask = square_mask(size, 24);
  const HatchToneQuality q = measure_hatch_tone(lines, target, mask, pen);
  EXPECT_LT(q.mae, 0.02);
  EXPECT_LT(q.p95, 0.03);
  EXPECT_GE(q.p95, q.mae);
  EXPECT_NEAR(q.ink_ratio, 1.0, 0.03);
  EXPECT_EQ(q.blob_fraction, 0.0);
  EXPECT_EQ(q.interior_ends, 0);  // every line runs off the image
  EXPECT_EQ(q.worst_end_band_ratio, 0.0);

  const std::vector<double> peaks = line_orientation_peaks(lines, mask);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0], angle, 1.5 * kDeg);

  Image along(size, size, {"X", "Y"}), reversed(size, size, {"X", "Y"}), perpendicular(size, size, {"X", "Y"});
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      along.at(x, y, 0) = static_cast<float>(std::cos(angle)), along.at(x, y, 1) = static_cast<float>(std::sin(angle));
      reversed.at(x, y, 0) = -along.at(x, y, 0), reversed.at(x, y, 1) = -along.at(x, y, 1);
      perpendicular.at(x, y, 0) = -along.at(x, y, 1), perpendicular.at(x, y, 1) = along.at(x, y, 0);
    }
  EXPECT_NEAR(median_angle_to_field(lines, along), 0.0, 1e-3);
  EXPECT_NEAR(median_angle_to_field(lines, reversed), 0.0, 1e-3);  // axial: sign free
  EXPECT_NEAR(median_angle_to_field(lines, perpendicular), kPi / 2, 1e-3);
}

TEST(HatchQuality, ParallelLinesAtTwiceTheirToneAreOffByTheDifference) {
  const int size = 128;
  const double pen = 1.5, spacing = 5;
  const std::vector<Polyline> lines = parallel_lines(size, size, 0.0, spacing);
  const Image target = Image::gray(size, size, static_cast<float>(0.5 * pen / spacing));
  const HatchToneQuality q = measure_hatch_tone(lines, target, Image{}, pen);
  EXPECT_NEAR(q.mae, 0.5 * pen / spacing, 0.01);
  EXPECT_NEAR(q.ink_ratio, 2.0, 0.06);
}

TEST(HatchQuality, CrossingFamiliesGiveTwoPeaks) {
  const int size = 256;
  std::vector<Polyline> lines = parallel_lines(size, size, 0.0, 6);
  const std::vector<Polyline> second = parallel_lines(size, size, 70 * kDeg, 6);
  lines.insert(lines.end(), second.begin(), second.end());
  const std::vector<double> peaks = line_orientation_peaks(lines, Image{});
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(axial_difference(peaks[0], peaks[1]), 70 * kDeg, 1.5 * kDeg);
  const double p0 = std::min(axial_difference(peaks[0], 0.0), axial_difference(peaks[1], 0.0));
  const double p70 = std::min(axial_difference(peaks[0], 70 * kDeg), axial_difference(peaks[1], 70 * kDeg));
  EXPECT_LT(p0, 1.5 * kDeg);
  EXPECT_LT(p70, 1.5 * kDeg);
  for (double p : peaks) {
    EXPECT_GE(p, 0.0);
    EXPECT_LT(p, kPi);
  }
  // A family holding less than min_share of the length is not a peak.
  std::vector<Polyline> few = parallel_lines(size, size, 0.0, 6);
  few.push_back(segment({10, 10}, {10 + 20 * std::cos(70 * kDeg), 10 + 20 * std::sin(70 * kDeg)}));
  EXPECT_EQ(line_orientation_peaks(few, Image{}).size(), 1u);
}

TEST(HatchQuality, EndsOnOneToneLevelAreFlagged) {
  const int size = 256;
  const double pen = 1.5;
  const Image target = tone_ramp(size, size);
  // Lines from off the image to x = 131.2 (tone 0.51: the band [0.50, 0.52), 2.5% of the area).
  std::vector<Polyline> lines;
  for (double y = 10; y < size - 10; y += 4) lines.push_back(segment({-10, y}, {131.2, y}));
  const HatchToneQuality q = measure_hatch_tone(lines, target, Image{}, pen);
  EXPECT_EQ(q.interior_ends, static_cast<int>(lines.size()));
  EXPECT_GT(q.worst_end_band_ratio, 10.0);
  EXPECT_LT(q.worst_end_band_ratio, 50.0);  // 1 / 0.025 = 40, up to the band's whole columns
}

// Ends are counted more than 2 pens inside the object, so a band's area share is taken over
// that same interior: a tone found only along the edge holds no end and dilutes no band.
TEST(HatchQuality, EndBandsShareTheInteriorWhereEndsAreCounted) {
  const int size = 256;
  const double pen = 1.5;
  Image target = Image::gray(size, size, 0.5f);  // tone 0.5 inside
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      if (std::min({x, y, size - 1 - x, size - 1 - y}) < 3) target.at(x, y) = 0.1f;  // tone 0.9 within 2 pens of the edge
  std::vector<Polyline> lines;
  for (double y = 20; y < size - 20; y += 8) lines.push_back(segment({20, y}, {size - 20.0, y}));
  const HatchToneQuality q = measure_hatch_tone(lines, target, Image{}, pen);
  EXPECT_EQ(q.interior_ends, 2 * static_cast<int>(lines.size()));
  EXPECT_NEAR(q.worst_end_band_ratio, 1.0, 1e-9);  // the whole object's area would give 1.05
}

TEST(HatchQuality, EndsSpreadOverTheRampAreNot) {
  const int size = 256;
  const double pen = 1.5;
  const Image target = tone_ramp(size, size);
  // Short vertical lines, both ends at one x, the x's spread evenly over [10, 246].
  std::vector<Polyline> lines;
  const int n = 300;
  for (int k = 0; k < n; ++k) {
    const double x = 10 + 236.0 * (k + 0.5) / n, y = 10 + 20.0 * (k % 11);
    lines.push_back(segment({x, y}, {x, y + 10}));
  }
  const HatchToneQuality q = measure_hatch_tone(lines, target, Image{}, pen);
  EXPECT_EQ(q.interior_ends, 2 * n);
  EXPECT_LT(q.worst_end_band_ratio, 2.5);
  EXPECT_GT(q.worst_end_band_ratio, 0.8);
}

TEST(HatchQuality, EndsNearTheMaskEdgeAreNotInterior) {
  const int size = 128;
  const double pen = 1.5;
  const Image mask = square_mask(size, 40);  // the object is [40, 88)^2
  const Image target = Image::gray(size, size, 0.3f);
  std::vector<Polyline> lines;
  for (double y = 50; y < 80; y += 5) lines.push_back(segment({41, y}, {87, y}));  // 1 px inside the edge
  EXPECT_EQ(measure_hatch_tone(lines, target, mask, pen).interior_ends, 0);
  lines.push_back(segment({50, 60}, {78, 60}));
  lines.push_back(Polyline{{{50, 70}, {78, 70}, {60, 75}}, true});  // closed: no ends
  EXPECT_EQ(measure_hatch_tone(lines, target, mask, pen).interior_ends, 2);
}

TEST(HatchQuality, SteppedSpacingShowsAsStaircase) {
  const int size = 256;
  const double pen = 1.5;
  Image target = Image::gray(size, size);
  auto coverage = [&](double x) { return 0.15 + 0.5 * x / size; };
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) target.at(x, y) = static_cast<float>(coverage(x + 0.5));
  auto vertical = [&](double x) { return segment({x, -4}, {x, size + 4.0}); };
  // The ramp itself: each gap the spacing pen / coverage at its middle.
  std::vector<Polyline> smooth;
  for (double x = 0; x < size + 10;) {
    smooth.push_back(vertical(x));
    const double s = pen / coverage(x);
    x += pen / coverage(x + 0.5 * s);
  }
  // The ramp in steps of 64 px: each band at the coverage of its middle.
  std::vector<Polyline> stepped;
  for (int band = 0; band < size / 64; ++band) {
    const double x0 = 64.0 * band, s = pen / coverage(x0 + 32);
    for (double x = x0 + 0.5 * s; x < x0 + 64; x += s) stepped.push_back(vertical(x));
  }
  const HatchToneQuality qs = measure_hatch_tone(smooth, target, Image{}, pen);
  const HatchToneQuality qt = measure_hatch_tone(stepped, target, Image{}, pen);
  EXPECT_NEAR(qs.ink_ratio, 1.0, 0.03);
  EXPECT_NEAR(qt.ink_ratio, 1.0, 0.03);
  EXPECT_LT(qs.staircase_energy_ratio, 0.2);
  EXPECT_GT(qt.staircase_energy_ratio, 1.0);
  EXPECT_GT(qt.staircase_energy_ratio, 5 * qs.staircase_energy_ratio);

  // On an object (the target 0 off it) the lines running on past the silhouette make a step of
  // drawn - target there; only the interior, 4 sigma in, counts.
  const Image mask = square_mask(size, 40);
  Image on_object = target;
  for (std::size_t i = 0; i < on_object.pixel_count(); ++i)
    if (mask.data()[i] < 0.5f) on_object.data()[i] = 0;
  const HatchToneQuality qm = measure_hatch_tone(smooth, on_object, mask, pen);
  EXPECT_LT(qm.staircase_energy_ratio, 0.2);
  EXPECT_GT(measure_hatch_tone(stepped, on_object, mask, pen).staircase_energy_ratio, 1.0);
}

TEST(HatchQuality, SolidFillIsABlobOnGreyNotOnBlack) {
  const int size = 128;
  const double pen = 1.5;
  const std::vector<Polyline> solid = parallel_lines(size, size, 0.0, 1.0);  // spacing < pen
  const HatchToneQuality grey = measure_hatch_tone(solid, Image::gray(size, size, 0.5f), Image{}, pen);
  EXPECT_GT(grey.blob_fraction, 0.99);
  EXPECT_NEAR(grey.mae, 0.5, 0.01);
  EXPECT_NEAR(grey.ink_ratio, 2.0, 0.02);
  const HatchToneQuality black = measure_hatch_tone(solid, Image::gray(size, size, 1.0f), Image{}, pen);
  EXPECT_EQ(black.blob_fraction, 0.0);
  EXPECT_LT(black.mae, 0.01);
  // Dense but not solid (coverage 0.6) over a light target: dark, but no blob.
  const std::vector<Polyline> dense = parallel_lines(size, size, 0.0, 2.5);
  const HatchToneQuality light = measure_hatch_tone(dense, Image::gray(size, size, 0.2f), Image{}, pen);
  EXPECT_NEAR(light.ink_ratio, 3.0, 0.1);
  EXPECT_EQ(light.blob_fraction, 0.0);
}

TEST(HatchQuality, NeighbourAngleOfParallelLinesIsZero) {
  const std::vector<Polyline> lines = parallel_lines(200, 200, 30 * kDeg, 5);
  EXPECT_LT(neighbour_line_angle(lines, 8, 3, 0.5), 1e-6);
  EXPECT_LT(neighbour_line_angle(lines, 8, 3, 0.9), 1e-6);
  EXPECT_EQ(neighbour_line_angle(lines, 2, 3, 0.5), 0.0);  // no neighbour within 2 px
}

TEST(HatchQuality, NeighbourAngleOfAFanIsItsStep) {
  // Nine rays 5 degrees apart from radius 30 to 220 around (20, 128), a point every pixel.
  const double step = 5 * kDeg;
  std::vector<Polyline> fan;
  for (int k = -4; k <= 4; ++k) {
    Polyline l;
    const Vec2 d(std::cos(k * step), std::sin(k * step));
    for (double r = 30; r <= 220; r += 1) l.points.push_back(Vec2(20, 128) + d * r);
    fan.push_back(l);
  }
  EXPECT_NEAR(neighbour_line_angle(fan, 25, 2, 0.5), step, 1e-6);
  EXPECT_NEAR(neighbour_line_angle(fan, 25, 2, 0.9), step, 1e-6);
  EXPECT_NEAR(neighbour_line_angle(fan, 25, 2, 0.0), step, 1e-6);
  // Reversing every other ray changes nothing (axial).
  for (std::size_t i = 0; i < fan.size(); i += 2) std::reverse(fan[i].points.begin(), fan[i].points.end());
  EXPECT_NEAR(neighbour_line_angle(fan, 25, 2, 0.5), step, 1e-6);
}

TEST(HatchQuality, EmptyAndNonFiniteInputGiveZeros) {
  const HatchToneQuality none = measure_hatch_tone({}, Image{}, Image{}, 1.5);
  EXPECT_EQ(none.mae, 0.0);
  EXPECT_EQ(none.p95, 0.0);
  EXPECT_EQ(none.staircase_energy_ratio, 0.0);
  EXPECT_EQ(none.worst_end_band_ratio, 0.0);
  EXPECT_EQ(none.interior_ends, 0);
  EXPECT_EQ(none.blob_fraction, 0.0);
  EXPECT_EQ(none.ink_ratio, 0.0);
  const Image target = Image::gray(64, 64, 0.3f);
  EXPECT_EQ(measure_hatch_tone({}, target, Image::gray(32, 32, 1.0f), 1.5).mae, 0.0);  // mask of another size
  EXPECT_EQ(measure_hatch_tone({}, target, Image::gray(64, 64), 1.5).mae, 0.0);        // nothing on the object
  EXPECT_EQ(measure_hatch_tone({}, target, Image{}, 0.0).mae, 0.0);                    // no pen

  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Polyline> odd = {Polyline{{{nan, nan}, {inf, 3}}, false}, Polyline{}, Polyline{{{20, 20}}, false},
                                     Polyline{{{nan, 1}, {10, 30}, {50, 30}, {nan, 0}}, false},
                                     Polyline{{{5, 40}, {60, 40}, {nan, 2}}, true}};
  const HatchToneQuality q = measure_hatch_tone(odd, target, Image{}, 1.5);
  EXPECT_TRUE(std::isfinite(q.mae) && std::isfinite(q.p95) && std::isfinite(q.ink_ratio));
  EXPECT_EQ(q.interior_ends, 4);  // the dot's two ends and the open line's finite first and last points
  const std::vector<double> peaks = line_orientation_peaks(odd, Image{});
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0], 0.0, 1e-9);
  EXPECT_TRUE(line_orientation_peaks({}, Image{}).empty());
  EXPECT_EQ(median_angle_to_field(odd, Image{}), 0.0);
  EXPECT_EQ(median_angle_to_field(odd, Image::gray(64, 64, 1.0f)), 0.0);  // not a 2-channel field
  EXPECT_EQ(median_angle_to_field(odd, Image(64, 64, {"X", "Y"})), 0.0);  // no support
  EXPECT_EQ(neighbour_line_angle({}, 5, 1, 0.5), 0.0);
  EXPECT_EQ(neighbour_line_angle(odd, 0, 1, 0.5), 0.0);
  EXPECT_NEAR(neighbour_line_angle(odd, 20, 1, 0.5), 0.0, 1e-9);  // the two horizontal lines 10 px apart
}

}  // namespace
}  // namespace inkmat
