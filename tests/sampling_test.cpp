// core/sampling.h: the one bilinear sampler (pixel centres, linearity, wrap and clamp edges).
#include <array>
#include <string>

#include <gtest/gtest.h>

#include <inkmat/core/image.h>
#include <inkmat/core/sampling.h>

namespace inkmat {
namespace {

/// 4x3, two channels: v(x, y) = 1 + x + 10 y and its square.
Image pattern() {
  Image img(4, 3, {"A", "B"});
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 4; ++x) {
      img.at(x, y, 0) = static_cast<float>(1 + x + 10 * y);
      img.at(x, y, 1) = img.at(x, y, 0) * img.at(x, y, 0);
    }
  return img;
}

TEST(Sampling, PixelCentresAreExact) {
  const Image img = pattern();
  for (Edge e : {Edge::wrap, Edge::clamp})
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x)
        for (int c = 0; c < 2; ++c)
          EXPECT_EQ(sample_bilinear(img, x + 0.5, y + 0.5, e, e, c), static_cast<double>(img.at(x, y, c)))
              << x << "," << y << " channel " << c;
}

TEST(Sampling, LinearBetweenCentres) {
  const Image img = pattern();
  // Channel 0 is linear in x and y, so bilinear reproduces it anywhere inside the centres.
  for (double px : {0.5, 0.8, 1.5, 2.25, 3.5})
    for (double py : {0.5, 1.1, 2.0, 2.5})
      EXPECT_NEAR(sample_bilinear(img, px, py, Edge::clamp, Edge::clamp), 1 + (px - 0.5) + 10 * (py - 0.5), 1e-12)
          << px << "," << py;
}

TEST(Sampling, HandComputedValue) {
  const Image img = pattern();
  // (1.25, 1.75): between columns 0 and 1 (x weight 0.75 on column 1), rows 1 and 2 (0.25 on
  // row 2). Channel 1 holds the squares 121, 144 (row 1) and 441, 484 (row 2):
  // 0.75 (0.25 * 121 + 0.75 * 144) + 0.25 (0.25 * 441 + 0.75 * 484) = 0.75 * 138.25 + 0.25 * 473.25.
  EXPECT_EQ(sample_bilinear(img, 1.25, 1.75, Edge::clamp, Edge::clamp, 1), 222.0);
}

TEST(Sampling, WrapAndClampAtTheEdges) {
  const Image img = pattern();
  // A quarter pixel left of column 0's centre: clamp reads column 0, wrap mixes in column 3.
  EXPECT_EQ(sample_bilinear(img, 0.25, 1.5, Edge::clamp, Edge::clamp), 11.0);
  EXPECT_DOUBLE_EQ(sample_bilinear(img, 0.25, 1.5, Edge::wrap, Edge::clamp), 0.75 * 11 + 0.25 * 14);
  // Half a pixel past the right edge's centre: wrap is midway between columns 3 and 0.
  EXPECT_DOUBLE_EQ(sample_bilinear(img, 4.0, 1.5, Edge::wrap, Edge::clamp), 0.5 * (14 + 11));
  EXPECT_EQ(sample_bilinear(img, 4.0, 1.5, Edge::clamp, Edge::clamp), 14.0);
  // Far outside: clamp keeps the border exactly; wrap repeats with the period.
  EXPECT_EQ(sample_bilinear(img, -7.0, 30.0, Edge::clamp, Edge::clamp), 21.0);
  EXPECT_EQ(sample_bilinear(img, 1.5 + 4 * 3, 0.5 - 3 * 2, Edge::wrap, Edge::wrap), 2.0);
  // Each axis keeps its own rule: wrap in x, clamp in y, above the top row.
  EXPECT_DOUBLE_EQ(sample_bilinear(img, 0.0, -2.0, Edge::wrap, Edge::clamp), 0.5 * (1 + 4));
}

TEST(Sampling, ChannelsRgbAndTapsAgreeWithSingleChannels) {
  const Image img = pattern();
  const auto both = sample_bilinear_channels<2>(img, 2.9, 0.7, Edge::wrap, Edge::clamp);
  EXPECT_EQ(both[0], sample_bilinear(img, 2.9, 0.7, Edge::wrap, Edge::clamp, 0));
  EXPECT_EQ(both[1], sample_bilinear(img, 2.9, 0.7, Edge::wrap, Edge::clamp, 1));
  // rgb_at semantics: a gray image repeats channel 0.
  Image gray = Image::gray(2, 1);
  gray.at(0, 0) = 2;
  gray.at(1, 0) = 4;
  EXPECT_EQ(sample_bilinear_rgb(gray, 1.0, 0.5, Edge::clamp, Edge::clamp), Vec3(3, 3, 3));
  const BilinearTaps taps = bilinear_taps(1.25, 1.75, 4, 3, Edge::clamp, Edge::clamp);
  EXPECT_EQ(taps.x.i0, 0);
  EXPECT_EQ(taps.x.i1, 1);
  EXPECT_EQ(taps.x.f, 0.75);
  EXPECT_EQ(taps.y.i0, 1);
  EXPECT_EQ(taps.y.i1, 2);
  EXPECT_EQ(taps.y.f, 0.25);
}

}  // namespace
}  // namespace inkmat
