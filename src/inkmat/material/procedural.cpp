#include <inkmat/material/procedural.h>

#include <cmath>
#include <random>
#include <vector>

#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

double lattice(std::uint64_t seed, int octave, int ix, int iy) {
  const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(octave) * 0x100000001b3ULL ^
                                             mix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32 |
                                                   static_cast<std::uint32_t>(iy))));
  return unit_double(h);
}
double smooth(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

}  // namespace

Image fbm_noise(int size, int base_frequency, int octaves, double gain, std::uint64_t seed) {
  Image img = Image::gray(size, size);
  double total_amp = 0;
  for (int o = 0, amp_i = 0; o < octaves; ++o, ++amp_i) total_amp += std::pow(gain, o);
  parallel_for_rows(size, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < size; ++x) {
        double v = 0, amp = 1;
        int freq = std::max(1, base_frequency);
        for (int o = 0; o < octaves; ++o) {
          const double fx = (x + 0.5) * freq / size, fy = (y + 0.5) * freq / size;
          const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
          const double tx = smooth(fx - ix), ty = smooth(fy - iy);
          auto L = [&](int a, int b) { return lattice(seed, o, ((a % freq) + freq) % freq, ((b % freq) + freq) % freq); };
          const double top = L(ix, iy) * (1 - tx) + L(ix + 1, iy) * tx;
          const double bottom = L(ix, iy + 1) * (1 - tx) + L(ix + 1, iy + 1) * tx;
          v += amp * (top * (1 - ty) + bottom * ty);
          amp *= gain;
          freq *= 2;
        }
        img.at(x, y) = static_cast<float>(v / total_amp);
      }
  });
  return img;
}

Image dome_bumps(int size, int count, double radius_px, std::uint64_t seed) {
  Image img = Image::gray(size, size);
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); };
  struct Dome { double x, y, r, h; };
  std::vector<Dome> domes(static_cast<std::size_t>(count));
  for (auto& d : domes) d = {uniform() * size, uniform() * size, radius_px * (0.6 + 0.8 * uniform()), 0.5 + 0.5 * uniform()};
  for (const auto& d : domes) {
    const int r = static_cast<int>(std::ceil(d.r));
    for (int dy = -r; dy <= r; ++dy)
      for (int dx = -r; dx <= r; ++dx) {
        const double px = std::floor(d.x) + dx + 0.5 - d.x, py = std::floor(d.y) + dy + 0.5 - d.y;
        const double q = (px * px + py * py) / (d.r * d.r);
        if (q >= 1) continue;
        const int x = ((static_cast<int>(std::floor(d.x)) + dx) % size + size) % size;
        const int y = ((static_cast<int>(std::floor(d.y)) + dy) % size + size) % size;
        const double hgt = d.h * (1 - q) * (1 - q);  // smooth at the rim
        img.at(x, y) = std::max(img.at(x, y), static_cast<float>(hgt));
      }
  }
  return img;
}

Image normals_from_height(const Image& height, double amplitude) {
  const int w = height.width(), h = height.height();
  Image n(w, h, {"X", "Y", "Z"});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int xl = (x + w - 1) % w, xr = (x + 1) % w, yu = (y + h - 1) % h, yd = (y + 1) % h;
      const double dhdx = 0.5 * static_cast<double>(height.at(xr, y) - height.at(xl, y)) * amplitude;
      const double dhdy_up = 0.5 * static_cast<double>(height.at(x, yu) - height.at(x, yd)) * amplitude;  // rows grow downwards
      const Vec3 v = normalize(Vec3{-dhdx, -dhdy_up, 1});
      n.at(x, y, 0) = static_cast<float>(v.x);
      n.at(x, y, 1) = static_cast<float>(v.y);
      n.at(x, y, 2) = static_cast<float>(v.z);
    }
  return n;
}

Image flat_normals(int width, int height) {
  Image n(width, height, {"X", "Y", "Z"});
  std::fill(n.plane(2), n.plane(2) + n.pixel_count(), 1.0f);
  return n;
}

}  // namespace inkmat
