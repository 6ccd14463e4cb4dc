#include <inkmat/material/procedural.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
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

// fbm_noise with its mean removed and scaled to unit RMS (all 0 if it is constant).
std::vector<double> standard_fbm(int size, int base_frequency, int octaves, std::uint64_t seed) {
  const Image img = fbm_noise(size, std::min(base_frequency, size), octaves, 0.5, seed);
  std::vector<double> v(img.data().begin(), img.data().end());
  double mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0;
  for (double& x : v) {
    x -= mean;
    var += x * x;
  }
  const double rms = std::sqrt(var / static_cast<double>(v.size()));
  for (double& x : v) x = rms > 1e-12 ? x / rms : 0.0;
  return v;
}

// The integer wave vector (cycles across the map along x and y up) of length within 10% of
// `cycles` whose direction, modulo pi, is nearest to theta; ties go to the length nearest `cycles`.
std::pair<int, int> wave_vector(int cycles, double theta) {
  auto angle_error = [&](int a, int b) {
    const double d = std::fmod(std::fabs(std::atan2(b, a) - theta), kPi);
    return std::min(d, kPi - d);
  };
  int best_a = static_cast<int>(std::lround(cycles * std::cos(theta)));
  int best_b = static_cast<int>(std::lround(cycles * std::sin(theta)));
  if (best_a == 0 && best_b == 0) best_a = 1;
  double best_angle = angle_error(best_a, best_b);
  double best_length = std::fabs(std::hypot(best_a, best_b) - cycles);
  const int reach = static_cast<int>(std::ceil(1.1 * cycles));
  for (int b = 0; b <= reach; ++b)
    for (int a = -reach; a <= reach; ++a) {
      const double len = std::hypot(a, b);
      if ((a == 0 && b == 0) || len < 0.9 * cycles || len > 1.1 * cycles) continue;
      const double err = angle_error(a, b), len_err = std::fabs(len - cycles);
      if (err < best_angle - 1e-12 || (err < best_angle + 1e-12 && len_err < best_length)) {
        best_a = a;
        best_b = b;
        best_angle = err;
        best_length = len_err;
      }
    }
  return {best_a, best_b};
}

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

Image grain_height(int size, int ridges, double angle_deg, double waviness, int octaves, std::uint64_t seed) {
  ridges = std::max(1, ridges);
  octaves = std::max(1, octaves);
  const std::size_t n = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  // The height varies along the wave vector k, perpendicular to the ridges.
  // (modulo pi, so that angles 180 degrees apart give the same map, not its negative)
  const double theta = std::fmod(std::fmod((angle_deg + 90) * kPi / 180, kPi) + kPi, kPi);
  const std::pair<int, int> k = wave_vector(ridges, theta);
  const int ka = k.first, kb = k.second;
  const double k_length = std::hypot(ka, kb);
  // Warp: two fbm fields on lattices of 2 and 3 cells, so that neither lattice's flat lines
  // (value noise has zero slope across them) straighten the ridges along rows or columns.
  std::vector<double> warp = standard_fbm(size, 2, octaves, mix64(seed ^ 0x7761727032ULL));
  {
    const std::vector<double> w3 = standard_fbm(size, 3, octaves, mix64(seed ^ 0x7761727033ULL));
    for (std::size_t i = 0; i < n; ++i) warp[i] = (warp[i] + w3[i]) / std::sqrt(2.0);
  }
  const std::vector<double> sharpness = standard_fbm(size, 3, octaves, mix64(seed ^ 0x7368617270ULL));
  const std::vector<double> drift = standard_fbm(size, 6, octaves, mix64(seed ^ 0x6472696674ULL));
  const std::vector<double> detail = standard_fbm(size, std::max(8, 4 * ridges), 2, mix64(seed ^ 0x64657461696cULL));
  // Bands of stronger and weaker ridges: a sum of waves whose integer wave vectors lie within
  // 10 degrees of k, 0.15 to 0.7 times as long, bent by the same warp as the ridges (in map
  // units), so the bands follow the ridges and change slowly along them.
  struct Wave { int a, b; double phase, warp_scale; };
  std::vector<Wave> waves;
  {
    const int reach = static_cast<int>(std::ceil(0.7 * ridges));
    for (int wb = 0; wb <= reach; ++wb)
      for (int wa = -reach; wa <= reach; ++wa) {
        const double len = std::hypot(wa, wb);
        if (len < std::max(1.0, 0.15 * ridges) || len > 0.7 * ridges || (wb == 0 && wa < 0)) continue;
        double d = std::fmod(std::fabs(std::atan2(wb, wa) - theta), kPi);
        d = std::min(d, kPi - d);
        if (d <= 10 * kPi / 180) waves.push_back({wa, wb, 0, len / k_length});
      }
    // A seeded choice of 12 (hash order; std::shuffle differs between standard libraries).
    auto key = [&](const Wave& w) {
      return mix64(seed ^ 0x62616e6473ULL ^ mix64(static_cast<std::uint64_t>(static_cast<std::uint32_t>(w.a)) << 32 |
                                                  static_cast<std::uint32_t>(w.b)));
    };
    std::sort(waves.begin(), waves.end(), [&](const Wave& p, const Wave& q) { return key(p) < key(q); });
    if (waves.size() > 12) waves.resize(12);
    for (Wave& w : waves) w.phase = unit_double(mix64(key(w)));
  }
  // The warp moves the ridges sideways by waviness * size / 24 (RMS), whatever their number:
  // bends keep their angles when the ridges get finer. In ridge phase that is:
  const double shift = waviness * k_length / 24;
  const double band_norm = waves.empty() ? 0.0 : std::sqrt(2.0 / static_cast<double>(waves.size()));
  std::vector<double> h(n);
  parallel_for_rows(size, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < size; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x);
        const double px = (x + 0.5) / size, py_up = -(y + 0.5) / size;
        // Phase in ridge spacings: k.p with p = (x, y up) / size changes by whole numbers from
        // one tile to the next (ka per map width, kb per map height), and the warp tiles.
        const double phase = ka * px + kb * py_up + shift * warp[i];
        const double c = 0.5 + 0.5 * std::sin(2 * kPi * phase);
        double band = 0;
        for (const Wave& w : waves)
          band += std::cos(2 * kPi * (w.a * px + w.b * py_up + w.phase + w.warp_scale * shift * warp[i]));
        band *= band_norm;  // unit RMS
        // Crests from round (exponent 1) to narrow (3), varying along the ridges; ridge height
        // from 0.55 to 1 in bands.
        const double exponent = 1 + 2 * std::clamp(0.5 + 0.35 * sharpness[i], 0.0, 1.0);
        const double ridge = std::pow(c, exponent) * (0.775 + 0.225 * std::clamp(band / 1.5, -1.0, 1.0));
        // Fine grain lines parallel to the ridges, drifting against them, and a little speckle.
        const double fine = 0.5 + 0.5 * std::sin(2 * kPi * (3 * phase + 0.4 * drift[i]));
        h[i] = ridge + 0.12 * fine + 0.04 * detail[i];
      }
  });
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  const double range = *hi - *lo;
  Image img = Image::gray(size, size);
  for (std::size_t i = 0; i < n; ++i) img.data()[i] = static_cast<float>(range > 0 ? (h[i] - *lo) / range : 0.5);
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
