#include <inkmat/core/image.h>

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>

#include <inkmat/core/error.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/sampling.h>

namespace inkmat {

namespace {
// Large images are backed by transparent huge pages where the system offers them on request
// (transparent_hugepage "madvise", Debian's default): a 4096² render faults its maps in 2 MB
// pages instead of 4 KB ones, about 0.8 s less (docs/BENCHMARKS.md, "Memory"). Advised before
// the first touch; harmless where huge pages are off.
void advise_huge_pages(void* data, std::size_t bytes) {
  constexpr std::size_t kHuge = std::size_t{2} << 20;
  if (bytes < 4 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}
}  // namespace

Image::Image(int width, int height, std::vector<std::string> channel_names, float fill)
    : width_(width), height_(height), names_(std::move(channel_names)) {
  INKMAT_CHECK(width >= 0 && height >= 0, width << "x" << height);
  const std::size_t n = pixel_count() * names_.size();
  data_.reserve(n);
  advise_huge_pages(data_.data(), n * sizeof(float));
  data_.resize(n);  // unwritten (ImageAllocator): filled below
  constexpr std::size_t kChunk = std::size_t{1} << 20;  // floats: 4 MB, two huge pages
  if (n >= 4 * kChunk) {
    parallel_for(n, kChunk, [&](std::size_t b, std::size_t e, int) { std::fill(data_.begin() + static_cast<std::ptrdiff_t>(b), data_.begin() + static_cast<std::ptrdiff_t>(e), fill); });
  } else {
    std::fill(data_.begin(), data_.end(), fill);
  }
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
