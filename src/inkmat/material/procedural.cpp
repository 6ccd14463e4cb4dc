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
  // Each octave's lattice values, hashed once rather than four times per pixel (the same
  // values: the drawing does not change). An octave with more cells than the map has pixels
  // has no table: its lattice is hashed where it is used.
  const int kMaxTableFrequency = size;
  std::vector<std::vector<double>> tables(static_cast<std::size_t>(std::max(0, octaves)));
  for (int o = 0, freq = std::max(1, base_frequency); o < octaves; ++o, freq = freq <= kMaxTableFrequency ? 2 * freq : freq) {
    if (freq > kMaxTableFrequency) continue;
    auto& t = tables[static_cast<std::size_t>(o)];
    t.resize(static_cast<std::size_t>(freq) * static_cast<std::size_t>(freq));
    for (int b = 0; b < freq; ++b)
      for (int a = 0; a < freq; ++a) t[static_cast<std::size_t>(b) * static_cast<std::size_t>(freq) + static_cast<std::size_t>(a)] = lattice(seed, o, a, b);
  }
  parallel_for_rows(size, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < size; ++x) {
        double v = 0, amp = 1;
        int freq = std::max(1, base_frequency);
        for (int o = 0; o < octaves; ++o) {
          const double fx = (x + 0.5) * freq / size, fy = (y + 0.5) * freq / size;
          const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
          const double tx = smooth(fx - ix), ty = smooth(fy - iy);
          const std::vector<double>& table = tables[static_cast<std::size_t>(o)];
          auto L = [&](int a, int b) {
            a = ((a % freq) + freq) % freq, b = ((b % freq) + freq) % freq;
            return table.empty() ? lattice(seed, o, a, b)
                                 : table[static_cast<std::size_t>(b) * static_cast<std::size_t>(freq) + static_cast<std::size_t>(a)];
          };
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

namespace {

// Rescales h to [0, 1] (0.5 everywhere for a constant field) into a gray image.
Image normalized_image(int size, const std::vector<double>& h) {
  const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
  const double range = *hi - *lo;
  Image img = Image::gray(size, size);
  for (std::size_t i = 0; i < h.size(); ++i) img.data()[i] = static_cast<float>(range > 0 ? (h[i] - *lo) / range : 0.5);
  return img;
}

// Per-thread random numbers in [-1, 1].
double thread_random(std::uint64_t seed, int set, int index, int what) {
  const std::uint64_t key = mix64(seed ^ mix64((static_cast<std::uint64_t>(set) << 40) ^
                                               (static_cast<std::uint64_t>(what) << 32) ^
                                               static_cast<std::uint32_t>(index)));
  return 2 * unit_double(key) - 1;
}

struct Thread {
  double centre;                // in pitches, thread i nominally at i + 0.5
  double half_width;            // in pitches
  double a1, p1, a2, p2;        // slow thickness variation along the thread (1 and 2..3 cycles per map)
  int f2;
};

}  // namespace

// The thread's height: base + undulation x (+1 over a crossing, -1 under) + profile x the round
// cross-section. Chosen so that each stretch of thread over a crossing is an island of its own
// at the middle height, where the binary threshold of §4.3 falls: its crest (over, centre) is 1,
// its edges there 0.75, and where it dives under the next thread (undulation 0) at most 0.4, like
// the gaps (0). Its iso-line is then the outline of that stretch, sides along the thread, as a
// thresholded photograph of burlap outlines its threads (paper Fig. 8a). (Before, the dive only
// dropped to 0.7: the threads formed one connected plateau and the iso-lines ringed the holes.)
constexpr double kWeaveUndulation = 0.6, kWeaveProfile = 0.25, kWeaveBase = 0.15;

Image weave_height(int size, int threads, double gap, double irregularity, double fuzz, std::uint64_t seed) {
  threads = std::max(2, threads + (threads % 2));
  gap = std::clamp(gap, 0.0, 0.9);
  irregularity = std::clamp(irregularity, 0.0, 1.0);
  fuzz = std::clamp(fuzz, 0.0, 1.0);
  const std::size_t n = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  // set 0: warp (columns, running along v), set 1: weft (rows, running along u).
  std::vector<Thread> sets[2];
  for (int set = 0; set < 2; ++set) {
    for (int i = 0; i < threads; ++i) {
      Thread t;
      t.centre = i + 0.5 + 0.12 * irregularity * thread_random(seed, set, i, 0);
      t.half_width = 0.5 * (1 - gap) * (1 + 0.15 * irregularity * thread_random(seed, set, i, 1));
      t.a1 = 0.1 * irregularity * (0.5 + 0.5 * thread_random(seed, set, i, 2));
      t.p1 = thread_random(seed, set, i, 3);
      t.a2 = 0.05 * irregularity * (0.5 + 0.5 * thread_random(seed, set, i, 4));
      t.p2 = thread_random(seed, set, i, 5);
      t.f2 = 2 + (thread_random(seed, set, i, 6) > 0 ? 1 : 0);
      sets[set].push_back(t);
    }
  }
  const std::vector<double> fibres =
      fuzz > 0 ? standard_fbm(size, std::min(size, 4 * threads), 3, mix64(seed ^ 0x66757a7aULL)) : std::vector<double>(n, 0.0);
  const double pitch_px = static_cast<double>(size) / threads;
  std::vector<double> h(n);
  parallel_for_rows(size, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < size; ++x) {
        // Position in pitches: u across the warp threads, v (rows, down) across the weft threads.
        const double u = (x + 0.5) / pitch_px, v = (y + 0.5) / pitch_px;
        double best = 0;  // the gaps between threads
        for (int set = 0; set < 2; ++set) {
          const double across = set == 0 ? u : v, along = set == 0 ? v : u;
          const double along_map = along / threads;  // 0..1 along the thread over the map
          const int base = static_cast<int>(std::floor(across));
          for (int di = -1; di <= 1; ++di) {
            const int i = base + di;
            const int wrapped = ((i % threads) + threads) % threads;
            const Thread& t = sets[set][static_cast<std::size_t>(wrapped)];
            const double centre = t.centre + (i - wrapped);
            const double width = t.half_width * (1 + t.a1 * std::sin(2 * kPi * (along_map + t.p1)) +
                                                 t.a2 * std::sin(2 * kPi * (t.f2 * along_map + t.p2)));
            const double d = (across - centre) / width;
            if (std::fabs(d) >= 1) continue;
            // Over at crossing j when i + j is even (warp) or odd (weft): the thread's height
            // follows cos(pi (along - 0.5)) with the sign of its index.
            const double sign = ((wrapped + set) % 2 == 0) ? 1.0 : -1.0;
            const double undulation = sign * std::cos(kPi * (along - 0.5));
            const double profile = std::sqrt(1 - d * d);
            best = std::max(best, kWeaveBase + kWeaveUndulation * undulation + kWeaveProfile * profile);
          }
        }
        const std::size_t k = static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x);
        h[k] = best + 0.25 * fuzz * fibres[k];
      }
  });
  return normalized_image(size, h);
}

Image scratches_height(int size, int density, double angle_deg, std::uint64_t seed) {
  density = std::max(0, density);
  const std::size_t n = static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  const double theta = std::fmod(std::fmod(angle_deg * kPi / 180, kPi) + kPi, kPi);
  // Direction in pixel coordinates (x right, rows down).
  const double dx = std::cos(theta), dy = -std::sin(theta);
  std::vector<double> h(n, 0.0);
  {
    const std::vector<double> base = standard_fbm(size, 8, 4, mix64(seed ^ 0x6d6574616cULL));
    for (std::size_t i = 0; i < n; ++i) h[i] = 0.03 * base[i];
  }
  std::mt19937_64 rng(mix64(seed ^ 0x7363726174ULL));
  auto uniform = [&] { return unit_double(rng()); };
  const bool along_x = std::fabs(dx) >= std::fabs(dy);
  auto add = [&](int px, int py, double value) {
    const int wx = ((px % size) + size) % size, wy = ((py % size) + size) % size;
    h[static_cast<std::size_t>(wy) * static_cast<std::size_t>(size) + static_cast<std::size_t>(wx)] -= value;
  };
  for (int s = 0; s < density; ++s) {
    const double sx = uniform() * size, sy = uniform() * size;
    const double length = (0.3 + 0.7 * uniform()) * size;
    const double depth = 0.3 + 0.7 * uniform();
    const double sigma = 0.45 + 0.55 * uniform();
    const double taper = 0.15 * length;
    const double reach = 3 * sigma;
    // Endpoints (unwrapped); walk the major axis in whole pixels, the minor one across the groove.
    const double ex = sx + dx * length, ey = sy + dy * length;
    const double major = along_x ? std::fabs(dx) : std::fabs(dy);
    const double half_span = reach / major + 1;
    const double m0 = std::floor(std::min(along_x ? sx : sy, along_x ? ex : ey) - reach);
    const double m1 = std::ceil(std::max(along_x ? sx : sy, along_x ? ex : ey) + reach);
    for (int m = static_cast<int>(m0); m <= static_cast<int>(m1); ++m) {
      const double mc = m + 0.5;
      // The line's minor coordinate at this major coordinate.
      const double t_line = along_x ? (mc - sx) / dx : (mc - sy) / dy;
      const double minor_c = along_x ? sy + dy * t_line : sx + dx * t_line;
      for (int q = static_cast<int>(std::floor(minor_c - half_span)); q <= static_cast<int>(std::ceil(minor_c + half_span)); ++q) {
        const double px = along_x ? mc : q + 0.5, py = along_x ? q + 0.5 : mc;
        const double rx = px - sx, ry = py - sy;
        const double t = rx * dx + ry * dy;          // along the scratch
        const double dist = std::fabs(-rx * dy + ry * dx);  // across it
        if (t < 0 || t > length || dist > reach) continue;
        const double e = std::clamp(std::min(t, length - t) / taper, 0.0, 1.0);
        const double end = e * e * (3 - 2 * e);
        add(along_x ? m : q, along_x ? q : m, depth * end * std::exp(-0.5 * dist * dist / (sigma * sigma)));
      }
    }
  }
  return normalized_image(size, h);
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
