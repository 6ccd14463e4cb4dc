#include <inkmat/core/image.h>

#include <cmath>

#include <inkmat/core/error.h>

namespace inkmat {

Image::Image(int width, int height, std::vector<std::string> channel_names, float fill)
    : width_(width), height_(height), names_(std::move(channel_names)) {
  INKMAT_CHECK(width >= 0 && height >= 0, width << "x" << height);
  data_.assign(pixel_count() * names_.size(), fill);
}

Vec3 Image::rgb_at(int x, int y) const {
  if (channels() >= 3) return {at(x, y, 0), at(x, y, 1), at(x, y, 2)};
  const double g = at(x, y, 0);
  return {g, g, g};
}

void Image::set_rgb(int x, int y, const Vec3& v) {
  at(x, y, 0) = static_cast<float>(v.x);
  at(x, y, 1) = static_cast<float>(v.y);
  at(x, y, 2) = static_cast<float>(v.z);
}

Vec3 Image::sample_rgb_wrap(double u, double v) const {
  // Texel centres sit at (i + 0.5) / width; v is flipped so that v = 0 is the bottom row.
  const double fx = u * width_ - 0.5;
  const double fy = (1.0 - v) * height_ - 0.5;
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const double tx = fx - x0f, ty = fy - y0f;
  auto wrap = [](long i, int n) { long m = i % n; return static_cast<int>(m < 0 ? m + n : m); };
  const int x0 = wrap(static_cast<long>(x0f), width_), x1 = wrap(static_cast<long>(x0f) + 1, width_);
  const int y0 = wrap(static_cast<long>(y0f), height_), y1 = wrap(static_cast<long>(y0f) + 1, height_);
  const Vec3 a = rgb_at(x0, y0), b = rgb_at(x1, y0), c = rgb_at(x0, y1), d = rgb_at(x1, y1);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

}  // namespace inkmat
