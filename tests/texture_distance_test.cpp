// The texture marks' distance read where asked (ink/texture_distance.h) against the full
// distance transform it replaces.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <inkmat/ink/texture_distance.h>

namespace inkmat {
namespace {

// The full transform, as §5.4 measured it before: every marked cell of the 2x grid, OpenCV's
// precise Euclidean distance, halved.
cv::Mat full_transform(const std::vector<Polyline>& marks, int w, int h) {
  cv::Mat ink(h * kTextureGridScale, w * kTextureGridScale, CV_8U, cv::Scalar(255));
  for (const Polyline& l : marks)
    for (const Vec2& p : subdivide_polyline(l.points, 0.25)) {
      const int x = static_cast<int>(std::floor(p.x * kTextureGridScale)), y = static_cast<int>(std::floor(p.y * kTextureGridScale));
      if (x >= 0 && y >= 0 && x < ink.cols && y < ink.rows) ink.at<unsigned char>(y, x) = 0;
    }
  cv::Mat dist;
  cv::distanceTransform(ink, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  dist *= 1.0 / kTextureGridScale;
  return dist;
}

TEST(TextureDistance, IsTheFullTransformBitForBitWithinReach) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> pos(-10, 130);
  const int w = 120, h = 90;
  std::vector<Polyline> marks;
  for (int i = 0; i < 25; ++i) {  // curves, some leaving the view
    Polyline l;
    Vec2 p{pos(rng), pos(rng) * 0.75};
    for (int k = 0; k < 6; ++k) {
      l.points.push_back(p);
      p = p + Vec2{pos(rng) * 0.1 - 6, pos(rng) * 0.1 - 6};
    }
    marks.push_back(l);
  }
  const double reach = 9.5;
  const TextureDistance sparse(marks, w, h, reach);
  const cv::Mat full = full_transform(marks, w, h);
  int exact = 0, far = 0;
  for (double y = -3; y < h + 3; y += 0.37)
    for (double x = -3; x < w + 3; x += 0.41) {
      const int gx = std::clamp(static_cast<int>(std::floor(x * 2)), 0, full.cols - 1);
      const int gy = std::clamp(static_cast<int>(std::floor(y * 2)), 0, full.rows - 1);
      const double want = full.at<float>(gy, gx), got = sparse.at({x, y});
      if (want <= reach) {
        ASSERT_EQ(got, want) << x << "," << y;
        ++exact;
      } else {
        ASSERT_GE(got, reach) << x << "," << y;
        ++far;
      }
    }
  EXPECT_GT(exact, 10000);
  EXPECT_GT(far, 1000);
}

TEST(TextureDistance, NoMarksIsInfinitelyFar) {
  const TextureDistance none({}, 50, 50, 10);
  EXPECT_TRUE(std::isinf(none.at({25, 25})));
  const TextureDistance outside({Polyline{{{-20, -20}, {-30, -25}}, false}}, 50, 50, 10);
  EXPECT_TRUE(std::isinf(outside.at({0, 0})));
}

}  // namespace
}  // namespace inkmat
