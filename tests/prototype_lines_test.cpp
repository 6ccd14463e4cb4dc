// Prototype lines of §5.1 (ink/prototype_lines.h).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/ink/prototype_lines.h>

namespace inkmat {
namespace {

Polyline segment(Vec2 a, Vec2 b, int steps = 50) {
  Polyline l;
  for (int i = 0; i <= steps; ++i) l.points.push_back(a + (b - a) * (static_cast<double>(i) / steps));
  return l;
}

Polyline circle(Vec2 c, double r) {
  Polyline l;
  l.closed = true;
  for (int i = 0; i < 200; ++i) {
    const double t = 2 * kPi * i / 200;
    l.points.push_back({c.x + r * std::cos(t), c.y + r * std::sin(t)});
  }
  return l;
}

constexpr double kResolution = 1000;  // omega_length = 50 px

TEST(PrototypeLines, ChordOrientationIsCounterClockwiseWithYUp) {
  EXPECT_NEAR(chord_orientation(segment({0, 10}, {10, 0})), kPi / 4, 1e-12);  // up and to the right
  EXPECT_NEAR(chord_orientation(segment({0, 0}, {10, 10})), 3 * kPi / 4, 1e-12);
  EXPECT_NEAR(chord_orientation(segment({5, 0}, {5, 40})), kPi / 2, 1e-12);
  EXPECT_NEAR(chord_orientation(segment({40, 3}, {0, 3})), 0, 1e-12);
}

TEST(PrototypeLines, KeepOnlyLongSegmentsAlongTheDominantOrientation) {
  const std::vector<Polyline> features = {
      segment({10, 10}, {10, 200}),   // vertical, long: kept
      segment({30, 10}, {31, 210}),   // 0.3 degrees off vertical: kept
      segment({60, 10}, {70, 200}),   // 3 degrees off: dropped (omega_angle = 1.8 degrees)
      segment({10, 300}, {300, 300}), // horizontal: dropped
      segment({90, 10}, {90, 40}),    // vertical but shorter than omega_length: dropped
      circle({500, 500}, 60),         // curved: its pieces are not straight and vertical
  };
  const std::vector<Polyline> p = prototype_lines(features, {kPi / 2}, 0, kResolution, 1.0);
  ASSERT_EQ(p.size(), 2u);
  for (const Polyline& l : p) {
    EXPECT_NEAR(chord_orientation(l), kPi / 2, 0.01 * kPi);
    EXPECT_GE(polyline_length(l), 0.05 * kResolution);
  }
}

TEST(PrototypeLines, CornersSplitLinesIntoLowCurvatureSegments) {
  Polyline l = segment({100, 100}, {100, 300});
  const Polyline leg = segment({100, 300}, {300, 300});
  l.points.insert(l.points.end(), leg.points.begin() + 1, leg.points.end());  // an L
  const std::vector<Polyline> vertical = prototype_lines({l}, {kPi / 2}, 0, kResolution, 1.0);
  ASSERT_EQ(vertical.size(), 1u);
  EXPECT_NEAR(polyline_length(vertical[0]), 200, 8);
  const std::vector<Polyline> horizontal = prototype_lines({l}, {0.0}, 0, kResolution, 1.0);
  ASSERT_EQ(horizontal.size(), 1u);
  EXPECT_NEAR(chord_orientation(horizontal[0]), 0, 0.01 * kPi);
}

TEST(PrototypeLines, WithoutOrientationsCurvedPiecesAreKeptAndStraightRunsCut) {
  // A straight run then a half circle: only the bend survives.
  Polyline l = segment({100, 400}, {400, 400}, 300);
  for (int i = 1; i <= 100; ++i) {
    const double t = kPi * i / 100;
    l.points.push_back({400 + 80 * std::sin(t), 480 - 80 * std::cos(t)});
  }
  const std::vector<Polyline> p = prototype_lines({l, segment({0, 0}, {0, 500})}, {}, 0, kResolution, 1.0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(polyline_length(p[0]), kPi * 80, 0.15 * kPi * 80);
  for (const Vec2& q : p[0].points) EXPECT_GE(q.x, 395.0);
  // A circle is all bend: one prototype of its whole length.
  const std::vector<Polyline> c = prototype_lines({circle({300, 300}, 50)}, {}, 0, kResolution, 1.0);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_NEAR(polyline_length(c[0]), 2 * kPi * 50, 0.03 * 2 * kPi * 50);
}

TEST(PrototypeLines, ScaleConvertsTexturePixelsToDrawingPixels) {
  // 30 texture px at 2 drawing px per texture px = 60 px > omega_length.
  const std::vector<Polyline> p = prototype_lines({segment({5, 5}, {5, 35})}, {kPi / 2}, 0, kResolution, 2.0);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NEAR(polyline_length(p[0]), 60, 1.5);
  EXPECT_TRUE(prototype_lines({segment({5, 5}, {5, 35})}, {kPi / 2}, 0, kResolution, 1.0).empty());
}

TEST(PrototypeLines, RoughnessSmoothsAwayFineWiggles) {
  Polyline wiggly;
  for (int i = 0; i <= 400; ++i) wiggly.points.push_back({100 + 1.5 * std::sin(i * 1.3), 50.0 + i});
  const double rough = polyline_length(prototype_lines({wiggly}, {}, 0, kResolution, 1.0).empty()
                                           ? wiggly
                                           : prototype_lines({wiggly}, {}, 0, kResolution, 1.0)[0]);
  const std::vector<Polyline> smooth = prototype_lines({wiggly}, {kPi / 2}, 8, kResolution, 1.0);
  ASSERT_FALSE(smooth.empty());
  double total = 0;
  for (const Polyline& l : smooth) total += polyline_length(l);
  EXPECT_LT(total, 0.8 * rough);
  EXPECT_GT(total, 380);
}

TEST(PrototypeLines, WhenNothingAlignsTheBestAlignedAreKept) {
  const std::vector<Polyline> features = {segment({10, 10}, {10, 200}), segment({40, 10}, {60, 200})};
  const std::vector<Polyline> p = prototype_lines(features, {0.3}, 0, kResolution, 1.0);
  EXPECT_EQ(p.size(), 2u);
  EXPECT_TRUE(prototype_lines({}, {0.3}, 0, kResolution, 1.0).empty());
}

}  // namespace
}  // namespace inkmat
