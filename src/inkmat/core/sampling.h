#pragma once
// The one bilinear sampler of inkmat: of an Image, or of any grid through a fetch callable.
//
// Convention (every caller's): coordinates are in pixels, pixel (x, y) covers [x, x+1) x
// [y, y+1) with its centre at (x + 0.5, y + 0.5); a lookup at a centre returns that pixel
// exactly, and between centres it is linear along each axis. Callers with normalised (s, t)
// in [0, 1] pass (s * width, t * height).
//
// Each axis has its own edge rule:
//  * wrap:  the grid repeats (tileable maps; longitude of a lat-long map);
//  * clamp: coordinates beyond the outermost centres read the border pixel, exactly (the
//           coordinate is clamped to [0.5, n - 0.5] before the lookup).
//
// Arithmetic, kept in one place so that every lookup rounds alike: the two rows are
// interpolated along x, then the rows along y, in double.
#include <algorithm>
#include <array>
#include <cmath>

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

enum class Edge { wrap, clamp };

/// The two neighbours along one axis and the weight of the second.
struct BilinearAxis {
  int i0 = 0, i1 = 0;
  double f = 0;  // weight of i1; i0 gets 1 - f
};

/// `p` in pixels along an axis of n > 0 pixels.
inline BilinearAxis bilinear_axis(double p, int n, Edge edge) {
  if (edge == Edge::wrap) {
    const double g = p - 0.5;
    const double g0 = std::floor(g);
    const auto wrap = [n](long i) {
      const long m = i % n;
      return static_cast<int>(m < 0 ? m + n : m);
    };
    return {wrap(static_cast<long>(g0)), wrap(static_cast<long>(g0) + 1), g - g0};
  }
  const double g = std::clamp(p - 0.5, 0.0, n - 1.0);
  const int i = static_cast<int>(g);
  return {i, std::min(i + 1, n - 1), g - i};
}

/// The four pixels around a point and their weights: (x.i0, y.i0) gets (1 - x.f)(1 - y.f), etc.
struct BilinearTaps {
  BilinearAxis x, y;

  /// The interpolated value of fetch(column, row), which returns double or Vec3.
  template <class Fetch>
  auto mix(const Fetch& fetch) const {
    const auto top = fetch(x.i0, y.i0) * (1 - x.f) + fetch(x.i1, y.i0) * x.f;
    const auto bottom = fetch(x.i0, y.i1) * (1 - x.f) + fetch(x.i1, y.i1) * x.f;
    return top * (1 - y.f) + bottom * y.f;
  }
};

/// Taps at pixel coordinates (px, py) of a width x height grid (both > 0).
inline BilinearTaps bilinear_taps(double px, double py, int width, int height, Edge edge_x, Edge edge_y) {
  return {bilinear_axis(px, width, edge_x), bilinear_axis(py, height, edge_y)};
}

/// Channel `channel` of img at pixel coordinates (px, py).
inline double sample_bilinear(const Image& img, double px, double py, Edge edge_x, Edge edge_y, int channel = 0) {
  return bilinear_taps(px, py, img.width(), img.height(), edge_x, edge_y).mix([&](int x, int y) {
    return static_cast<double>(img.at(x, y, channel));
  });
}

/// Channels 0..2 of img (Image::rgb_at: a gray image repeats channel 0) at (px, py).
inline Vec3 sample_bilinear_rgb(const Image& img, double px, double py, Edge edge_x, Edge edge_y) {
  return bilinear_taps(px, py, img.width(), img.height(), edge_x, edge_y).mix([&](int x, int y) {
    return img.rgb_at(x, y);
  });
}

/// N consecutive channels from `first` at (px, py), the taps computed once.
template <int N>
std::array<double, N> sample_bilinear_channels(const Image& img, double px, double py, Edge edge_x, Edge edge_y,
                                               int first = 0) {
  const BilinearTaps taps = bilinear_taps(px, py, img.width(), img.height(), edge_x, edge_y);
  std::array<double, N> out{};
  for (int c = 0; c < N; ++c)
    out[static_cast<std::size_t>(c)] = taps.mix([&](int x, int y) { return static_cast<double>(img.at(x, y, first + c)); });
  return out;
}

}  // namespace inkmat
