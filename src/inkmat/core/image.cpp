#include <inkmat/core/image.h>

#include <inkmat/core/error.h>
#include <inkmat/core/sampling.h>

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
  // v is flipped so that v = 0 is the bottom row.
  return sample_bilinear_rgb(*this, u * width_, (1.0 - v) * height_, Edge::wrap, Edge::wrap);
}

}  // namespace inkmat
