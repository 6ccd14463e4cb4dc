// Iso-lines, the object contour and loose-and-sketchy strokes (ink/sketchy.h).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/ink/sketchy.h>

namespace inkmat {
namespace {

Image radial(int size, Vec2 c, double r, bool binary) {
  Image m = Image::gray(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double d = std::hypot(x + 0.5 - c.x, y + 0.5 - c.y);
      m.at(x, y) = static_cast<float>(binary ? (d < r ? 1.0 : 0.0) : r - d);
    }
  return m;
}

TEST(IsoLines, SmoothRadialFieldGivesACircleAtSubPixelPrecision) {
  const double r = 40;
  const std::vector<Polyline> lines = iso_lines(radial(128, {64, 64}, r, false), 0.0);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].closed);
  EXPECT_NEAR(polyline_length(lines[0]), 2 * kPi * r, 0.01 * 2 * kPi * r);
  for (const Vec2& p : lines[0].points) EXPECT_NEAR(std::hypot(p.x - 64, p.y - 64), r, 0.05);
}

TEST(IsoLines, ObjectContourOfABinaryDisc) {
  const double r = 100;
  const std::vector<Polyline> c = object_contour(radial(256, {128, 128}, r, true));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_TRUE(c[0].closed);
  EXPECT_NEAR(polyline_length(c[0]), 2 * kPi * r, 0.015 * 2 * kPi * r);
  for (const Vec2& p : c[0].points) EXPECT_NEAR(std::hypot(p.x - 128, p.y - 128), r, 0.6);
}

TEST(IsoLines, SeparateBlobsBorderAndConstantMaps) {
  Image two = radial(128, {32, 64}, 12, true);
  const Image other = radial(128, {96, 64}, 12, true);
  for (std::size_t i = 0; i < two.pixel_count(); ++i) two.data()[i] = std::max(two.data()[i], other.data()[i]);
  EXPECT_EQ(object_contour(two).size(), 2u);
  EXPECT_TRUE(iso_lines(Image::gray(16, 16, 0.3f), 0.5).empty());
  // An object cut by the image border still gives a closed outline.
  const std::vector<Polyline> cut = object_contour(radial(64, {0, 32}, 20, true));
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_TRUE(cut[0].closed);
  // Short curves can be dropped.
  EXPECT_TRUE(object_contour(radial(64, {32, 32}, 3, true), 50).empty());
}

Polyline line(Vec2 a, Vec2 b) {
  Polyline l;
  for (int i = 0; i <= 100; ++i) l.points.push_back(a + (b - a) * (i / 100.0));
  return l;
}

/// Two spheres seen from +z, the smaller one in front and overlapping the larger: camera-space
/// normals and the mask of what is visible.
void two_spheres(int size, Image& mask, Image& normals) {
  mask = Image::gray(size, size);
  normals = Image(size, size, {"X", "Y", "Z"});
  const struct { double cx, cy, r, z; } spheres[2] = {{90, 128, 70, 0}, {170, 128, 55, 100}};  // the second is nearer
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double best = -1e9;
      for (const auto& s : spheres) {
        const double dx = (x + 0.5 - s.cx) / s.r, dy = (y + 0.5 - s.cy) / s.r, d2 = dx * dx + dy * dy;
        if (d2 >= 1) continue;
        const double nz = std::sqrt(1 - d2);
        if (s.z + nz * s.r <= best) continue;
        best = s.z + nz * s.r;
        mask.at(x, y) = 1;
        normals.at(x, y, 0) = static_cast<float>(dx);
        normals.at(x, y, 1) = static_cast<float>(-dy);
        normals.at(x, y, 2) = static_cast<float>(nz);
      }
    }
}

TEST(IsoLines, OccludingContourInsideTheSilhouetteIsTraced) {
  Image mask, normals;
  two_spheres(256, mask, normals);
  const std::vector<Polyline> outline = object_contour(mask);
  const std::vector<Polyline> both = object_and_occluding_contours(mask, normals);
  // The front sphere's rim over the back sphere: the arc of the front circle (centre 170, r 55)
  // that lies inside the back disc (centre 90, r 70). Count contour points within 2.5 px of it.
  const auto on_inner_arc = [](const Vec2& p) {
    return std::fabs(std::hypot(p.x - 170, p.y - 128) - 55) < 2.5 && std::hypot(p.x - 90, p.y - 128) < 68;
  };
  int plain = 0, occluding = 0;
  for (const Polyline& l : outline)
    for (const Vec2& p : l.points) plain += on_inner_arc(p);
  for (const Polyline& l : both)
    for (const Vec2& p : l.points) occluding += on_inner_arc(p);
  EXPECT_EQ(plain, 0);
  // The arc is about 2 * 55 * asin(...) ~ 80 px long and is outlined on both sides of the cut.
  EXPECT_GT(occluding, 80);
}

TEST(IsoLines, OccludingContoursOfASingleSmoothSphereAreItsOutline) {
  const int size = 200;
  Image mask = radial(size, {100, 100}, 80, true), normals(size, size, {"X", "Y", "Z"});
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double dx = (x + 0.5 - 100) / 80, dy = (y + 0.5 - 100) / 80, d2 = dx * dx + dy * dy;
      if (d2 >= 1) continue;
      normals.at(x, y, 0) = static_cast<float>(dx);
      normals.at(x, y, 1) = static_cast<float>(-dy);
      normals.at(x, y, 2) = static_cast<float>(std::sqrt(1 - d2));
    }
  const std::vector<Polyline> outline = object_contour(mask), both = object_and_occluding_contours(mask, normals);
  ASSERT_EQ(outline.size(), 1u);
  ASSERT_EQ(both.size(), 1u);
  EXPECT_NEAR(polyline_length(both[0]), polyline_length(outline[0]), 0.01 * polyline_length(outline[0]));
}

TEST(Sketchy, StrokesFollowTheCurveWithinTheJitterAndOvershootTheEnds) {
  SketchyOptions o;
  const std::vector<Polyline> s = sketchy_strokes({line({50, 50}, {200, 50})}, o, 7);
  ASSERT_EQ(static_cast<int>(s.size()), o.strokes);
  bool some_over = false, some_under = false;
  for (const Polyline& st : s) {
    for (const Vec2& p : st.points) EXPECT_LE(std::abs(p.y - 50), o.jitter_px + 1e-9);
    const double start = st.points.front().x, end = st.points.back().x;
    EXPECT_NEAR(start, 50, o.overshoot_px + 1e-9);
    EXPECT_NEAR(end, 200, o.overshoot_px + 1e-9);
    some_over |= start < 50 || end > 200;
    some_under |= start > 50 || end < 200;
  }
  EXPECT_TRUE(some_over);
  EXPECT_TRUE(some_under);
  // The strokes differ from each other: they are not one line drawn three times.
  EXPECT_NE(s[0].points[10], s[1].points[10]);
}

TEST(Sketchy, ClosedCurvesAreCoveredAndLongOnesSplit) {
  const std::vector<Polyline> contour = object_contour(radial(256, {128, 128}, 100, true));
  SketchyOptions o;
  o.max_stroke_px = 200;
  const std::vector<Polyline> s = sketchy_strokes(contour, o, 3);
  const int pieces = static_cast<int>(std::ceil(polyline_length(contour[0]) / o.max_stroke_px));
  EXPECT_EQ(static_cast<int>(s.size()), pieces * o.strokes);
  double drawn = 0;
  for (const Polyline& st : s) {
    drawn += polyline_length(st);
    for (const Vec2& p : st.points) EXPECT_NEAR(std::hypot(p.x - 128, p.y - 128), 100, o.jitter_px + 1.5);
  }
  EXPECT_GT(drawn, o.strokes * polyline_length(contour[0]));  // pieces overlap
}

TEST(Sketchy, SameSeedSameStrokesOtherSeedOthers) {
  const std::vector<Polyline> c = {line({0, 0}, {80, 30})};
  EXPECT_EQ(sketchy_strokes(c, {}, 5), sketchy_strokes(c, {}, 5));
  EXPECT_NE(sketchy_strokes(c, {}, 5), sketchy_strokes(c, {}, 6));
  EXPECT_TRUE(sketchy_strokes({}, {}, 1).empty());
}

}  // namespace
}  // namespace inkmat
