#include <inkmat/abstraction/texture.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/fft.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

constexpr double kTwoPi = 2 * kPi;

/// Signed frequency index of FFT row/column i of an n-point transform.
int signed_index(int i, int n) { return i <= n / 2 ? i : i - n; }

// ---------------------------------------------------------------------------------------------
// Circular 1D morphology on the orientation histogram.

std::vector<double> circular_filter(const std::vector<double>& h, int half, bool take_min) {
  const int n = static_cast<int>(h.size());
  std::vector<double> out(h.size());
  for (int i = 0; i < n; ++i) {
    double v = h[static_cast<std::size_t>(i)];
    for (int d = -half; d <= half; ++d) {
      const double u = h[static_cast<std::size_t>(((i + d) % n + n) % n)];
      v = take_min ? std::min(v, u) : std::max(v, u);
    }
    out[static_cast<std::size_t>(i)] = v;
  }
  return out;
}

std::vector<double> circular_gaussian(const std::vector<double>& h, double sigma_bins) {
  const int n = static_cast<int>(h.size());
  const int radius = std::min(n / 2, static_cast<int>(std::ceil(4 * sigma_bins)));
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double ksum = 0;
  for (int d = -radius; d <= radius; ++d) {
    const double v = std::exp(-0.5 * d * d / (sigma_bins * sigma_bins));
    kernel[static_cast<std::size_t>(d + radius)] = v;
    ksum += v;
  }
  std::vector<double> out(h.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    double acc = 0;
    for (int d = -radius; d <= radius; ++d)
      acc += kernel[static_cast<std::size_t>(d + radius)] * h[static_cast<std::size_t>(((i + d) % n + n) % n)];
    out[static_cast<std::size_t>(i)] = acc / ksum;
  }
  return out;
}

double wrap_angle(double a, double period) {
  a = std::fmod(a, period);
  if (a < 0) a += period;
  if (a >= period) a = 0;  // -tiny + period rounds to period
  return a;
}

double circular_distance(double a, double b, double period) {
  const double d = wrap_angle(a - b, period);
  return std::min(d, period - d);
}

// ---------------------------------------------------------------------------------------------
// Feature-line tracing helpers.

constexpr std::array<int, 8> kRingDx = {-1, 0, 1, 1, 1, 0, -1, -1};
constexpr std::array<int, 8> kRingDy = {-1, -1, -1, 0, 1, 1, 1, 0};

class EdgeMask {
 public:
  EdgeMask(int w, int h) : w_(w), h_(h), m_(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0) {}
  bool get(int x, int y) const { return x >= 0 && y >= 0 && x < w_ && y < h_ && m_[idx(x, y)] != 0; }
  void set(int x, int y, bool v) { m_[idx(x, y)] = v ? 1 : 0; }
  std::size_t idx(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(w_) + static_cast<std::size_t>(x);
  }
  int width() const { return w_; }
  int height() const { return h_; }
  int neighbours(int x, int y) const {
    int n = 0;
    for (std::size_t k = 0; k < 8; ++k) n += get(x + kRingDx[k], y + kRingDy[k]) ? 1 : 0;
    return n;
  }
  /// Number of 8-connected components formed by the set pixels of the 8-ring around (x,y).
  int ring_components(int x, int y) const {
    std::array<int, 8> parent{};
    std::array<bool, 8> on{};
    for (std::size_t k = 0; k < 8; ++k) {
      parent[k] = static_cast<int>(k);
      on[k] = get(x + kRingDx[k], y + kRingDy[k]);
    }
    auto find = [&](int a) {
      while (parent[static_cast<std::size_t>(a)] != a) a = parent[static_cast<std::size_t>(a)];
      return a;
    };
    for (std::size_t a = 0; a < 8; ++a)
      for (std::size_t b = a + 1; b < 8; ++b)
        if (on[a] && on[b] && std::abs(kRingDx[a] - kRingDx[b]) <= 1 && std::abs(kRingDy[a] - kRingDy[b]) <= 1)
          parent[static_cast<std::size_t>(find(static_cast<int>(a)))] = find(static_cast<int>(b));
    int count = 0;
    for (std::size_t k = 0; k < 8; ++k) count += (on[k] && find(static_cast<int>(k)) == static_cast<int>(k)) ? 1 : 0;
    return count;
  }

 private:
  int w_, h_;
  std::vector<std::uint8_t> m_;
};

struct PixelChain {
  std::vector<std::array<int, 2>> pixels;
  bool closed = false;
};

/// Follows the thinned edge pixels into chains: first from every node (endpoint or junction)
/// along each unvisited branch until the next node, then around the remaining (node-free)
/// cycles. Junction pixels end chains and may end several; raster order keeps it deterministic.
std::vector<PixelChain> trace_chains(const EdgeMask& mask) {
  const int w = mask.width(), h = mask.height();
  std::vector<int> count(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (mask.get(x, y)) count[mask.idx(x, y)] = mask.neighbours(x, y);
  std::vector<std::uint8_t> visited(count.size(), 0);
  auto is_node = [&](int x, int y) { return count[mask.idx(x, y)] != 2; };
  auto is_junction = [&](int x, int y) { return count[mask.idx(x, y)] >= 3; };

  // Walks from `start` through `first` until a node, a visited pixel or (cycles) back to start.
  auto walk = [&](int sx, int sy, int fx, int fy) {
    PixelChain c;
    c.pixels.push_back({sx, sy});
    int px = sx, py = sy, cx = fx, cy = fy;
    for (;;) {
      c.pixels.push_back({cx, cy});
      if (is_node(cx, cy)) {
        if (!is_junction(cx, cy)) visited[mask.idx(cx, cy)] = 1;
        break;
      }
      visited[mask.idx(cx, cy)] = 1;
      int nx = -1, ny = -1;
      for (std::size_t k = 0; k < 8; ++k) {
        const int qx = cx + kRingDx[k], qy = cy + kRingDy[k];
        if (mask.get(qx, qy) && !(qx == px && qy == py)) {
          nx = qx;
          ny = qy;
          break;
        }
      }
      if (nx < 0) break;
      if (nx == sx && ny == sy) {  // back at the start of a cycle
        c.closed = !is_node(sx, sy);
        if (!c.closed) c.pixels.push_back({sx, sy});
        break;
      }
      if (!is_node(nx, ny) && visited[mask.idx(nx, ny)]) break;
      px = cx;
      py = cy;
      cx = nx;
      cy = ny;
    }
    return c;
  };

  std::vector<PixelChain> chains;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask.get(x, y) || !is_node(x, y) || count[mask.idx(x, y)] == 0) continue;
      if (!is_junction(x, y)) {
        if (visited[mask.idx(x, y)]) continue;
        visited[mask.idx(x, y)] = 1;
      }
      for (std::size_t k = 0; k < 8; ++k) {
        const int qx = x + kRingDx[k], qy = y + kRingDy[k];
        if (!mask.get(qx, qy) || is_junction(qx, qy) || visited[mask.idx(qx, qy)]) continue;
        chains.push_back(walk(x, y, qx, qy));
      }
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!mask.get(x, y) || is_node(x, y) || visited[mask.idx(x, y)]) continue;
      visited[mask.idx(x, y)] = 1;
      for (std::size_t k = 0; k < 8; ++k) {
        const int qx = x + kRingDx[k], qy = y + kRingDy[k];
        if (mask.get(qx, qy)) {
          chains.push_back(walk(x, y, qx, qy));
          break;
        }
      }
    }
  return chains;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Roughness

Roughness measure_roughness(const Image& normal_map) {
  INKMAT_CHECK(normal_map.channels() >= 3, "normal map needs 3 channels, has " << normal_map.channels());
  const int w = normal_map.width(), h = normal_map.height();
  Roughness result;
  result.side = std::max(w, h);
  if (normal_map.empty()) return result;
  const int S = result.side;
  // Largest |k| is sqrt(0.5^2 + 0.5^2) cycles per pixel (the spectrum's corner); its ceil bin
  // is the last one that can receive energy.
  const int omega_limit = static_cast<int>(std::floor(S * std::sqrt(0.5))) + 1;
  const std::size_t bins = static_cast<std::size_t>(omega_limit) + 1;

  const RealFft2d fft(w, h);
  const int hw = fft.half_width();
  const double pixels = static_cast<double>(w) * static_cast<double>(h);
  const double norm = 1.0 / (pixels * pixels);
  // One spectrum per component, each binned in its own task and summed in a fixed order below:
  // the result does not depend on which thread ran which FFT.
  std::array<std::vector<double>, 3> part;
  std::array<std::vector<double>, 3> weight;  // how many frequencies (split linearly) each bin holds
  // One transform buffer per component, all in one allocation (see intensity_from_normals).
  const FftBuffer<Complex> buffers = fft.buffers(3);
  parallel_for(3, 1, [&](std::size_t c0, std::size_t c1, int) {
    for (std::size_t c = c0; c < c1; ++c) {
      Complex* const buf = fft.buffer_in(buffers, static_cast<int>(c));
      const float* src = normal_map.plane(static_cast<int>(c));
      double mean = 0;
      for (std::size_t i = 0; i < normal_map.pixel_count(); ++i) mean += static_cast<double>(src[i]);
      mean /= pixels;
      for (int y = 0; y < h; ++y) {
        double* row = fft.real_row(buf, y);
        const float* s = src + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (int x = 0; x < w; ++x) row[x] = static_cast<double>(s[x]) - mean;
      }
      fft.forward(buf);
      std::vector<double>& spec = part[c];
      std::vector<double>& count = weight[c];
      spec.assign(bins, 0.0);
      count.assign(bins, 0.0);
      for (int yi = 0; yi < h; ++yi) {
        const double ky = static_cast<double>(signed_index(yi, h)) / h;
        const Complex* zrow = buf + static_cast<std::size_t>(yi) * static_cast<std::size_t>(hw);
        for (int xi = 0; xi < hw; ++xi) {
          const double kx = static_cast<double>(xi) / w;
          const double k2 = kx * kx + ky * ky;
          if (k2 == 0) continue;
          const Complex z = zrow[xi];
          // The half spectrum stands for columns xi and w - xi, except DC and Nyquist columns.
          const double multiplicity = (xi == 0 || 2 * xi == w) ? 1.0 : 2.0;
          // Spectral derivative: |d n/dx|^2 <-> (2 pi |k|)^2 |N(k)|^2. With `norm` the spectrum
          // sums to the mean of |grad n|^2 over the pixels (Parseval), before the averaging below.
          const double e = multiplicity * kTwoPi * kTwoPi * k2 * (z.real() * z.real() + z.imag() * z.imag()) * norm;
          const double omega = S * std::sqrt(k2);
          const auto i0 = static_cast<std::size_t>(omega);
          const double t = omega - static_cast<double>(i0);
          spec[i0] += (1 - t) * e;
          spec[i0 + 1] += t * e;
          count[i0] += (1 - t) * multiplicity;
          count[i0 + 1] += t * multiplicity;
        }
      }
    }
  });
  result.spectrum.assign(bins, 0.0);
  for (const auto& p : part)
    for (std::size_t i = 0; i < bins; ++i) result.spectrum[i] += p[i];
  // Radially *averaged*: each bin holds the mean energy of its frequencies, not their sum. A
  // ring's sum grows with its length, which favours fine frequencies by omega on top of the
  // derivative's omega^2; on the 8-bit ambientCG maps the summed spectrum peaked at the
  // Nyquist ring on quantisation noise (r = 1.0-1.8 px for bark, rock, bricks and metals
  // alike), while the mean finds the bump scale (rock 85 px, its displacement map's
  // autocorrelation length is 81 px). A single frequency is unaffected.
  for (std::size_t i = 0; i < bins; ++i)
    if (weight[0][i] > 0) result.spectrum[i] /= weight[0][i];

  // The peak is searched inside the Nyquist circle (omega <= S/2, 0.5 cycles per pixel along
  // every direction): the corner bins beyond it hold few frequencies, all diagonal, and their
  // averages are noise.
  //
  // The peak is found on the spectrum smoothed over +-5% in omega (at least +-1 bin), then
  // refined to the highest raw bin in that window: a real texture's spectrum is a broad hump
  // with single-bin spikes (one chance alignment of features), and the hump, not a spike, is
  // the bump scale. A lone frequency (a sinusoid) keeps its own bin.
  const std::size_t search_end = std::min(bins, static_cast<std::size_t>(S / 2) + 1);
  const auto half_window = [](std::size_t i) { return std::max<std::size_t>(1, i / 20); };
  std::vector<double> prefix(bins + 1, 0.0);
  for (std::size_t i = 0; i < bins; ++i) prefix[i + 1] = prefix[i] + result.spectrum[i];
  const auto smoothed = [&](std::size_t i) {
    const std::size_t half = half_window(i);
    const std::size_t a = std::max<std::size_t>(1, i - std::min(i, half)), b = std::min(bins - 1, i + half);
    return (prefix[b + 1] - prefix[a]) / static_cast<double>(b + 1 - a);
  };
  std::size_t hump = 1;
  double best = -1;
  for (std::size_t i = 1; i < search_end; ++i)
    if (const double v = smoothed(i); v > best) { best = v; hump = i; }
  std::size_t peak = hump;
  {
    const std::size_t half = half_window(hump);
    const std::size_t a = std::max<std::size_t>(1, hump - std::min(hump, half));
    const std::size_t b = std::min(search_end - 1, hump + half);
    for (std::size_t i = a; i <= b; ++i)
      if (result.spectrum[i] > result.spectrum[peak]) peak = i;
  }
  // A flat map leaves only rounding noise; 1e-20 is far below any real map's mean squared
  // normal gradient (a slope of 1e-6 per pixel gives 1e-12).
  if (!(result.spectrum[peak] > 1e-20)) return result;
  // Energy centroid of the peak bin and its neighbours: exact for one frequency, whose energy
  // the linear split puts into two adjacent bins.
  double num = 0, den = 0;
  for (std::size_t i = peak - 1; i <= std::min(peak + 1, bins - 1); ++i) {
    num += static_cast<double>(i) * result.spectrum[i];
    den += result.spectrum[i];
  }
  result.omega_max = num / den;
  result.roughness_px = S / (2 * result.omega_max);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Intensity images

Image intensity_from_diffuse(const Image& diffuse_map) {
  INKMAT_CHECK(diffuse_map.channels() == 1 || diffuse_map.channels() >= 3,
               "diffuse map needs 1 or 3 channels, has " << diffuse_map.channels());
  Image out = Image::gray(diffuse_map.width(), diffuse_map.height());
  if (diffuse_map.channels() == 1) {
    std::copy(diffuse_map.plane(0), diffuse_map.plane(0) + diffuse_map.pixel_count(), out.plane(0));
    return out;
  }
  parallel_for_rows(diffuse_map.height(), 32, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < diffuse_map.width(); ++x)
        out.at(x, y) = static_cast<float>(luminance(diffuse_map.rgb_at(x, y)));
  });
  return out;
}

Image intensity_from_normals(const Image& normal_map) {
  INKMAT_CHECK(normal_map.channels() >= 3, "normal map needs 3 channels, has " << normal_map.channels());
  const int w = normal_map.width(), h = normal_map.height();
  Image out = Image::gray(w, h);
  if (normal_map.empty()) return out;
  const RealFft2d fft(w, h);
  const int hw = fft.half_width();
  // Slopes of the height h(x, y_rows): n ∝ (-dh/dx, -dh/dy_up, 1) and dh/dy_up = -dh/dy_rows,
  // so p = dh/dx = -nx/nz and q = dh/dy_rows = +ny/nz. nz is clamped so that grazing normals
  // (slopes beyond 20) cannot dominate the integral.
  constexpr double kMinNz = 0.05;
  // P and Q in one allocation: two adjacent big blocks, freed together, would make malloc give
  // the memory back to the system and fault it in anew on every call (measured: 4000 page
  // faults, 45 ms per 1024^2 call on the development VM).
  const FftBuffer<Complex> both = fft.buffers(2);
  const std::array<Complex*, 2> spec{fft.buffer_in(both, 0), fft.buffer_in(both, 1)};
  parallel_for(2, 1, [&](std::size_t c0, std::size_t c1, int) {
    for (std::size_t c = c0; c < c1; ++c) {
      const float* n = normal_map.plane(c == 0 ? 0 : 1);
      const float* nz = normal_map.plane(2);
      const double sign = c == 0 ? -1.0 : 1.0;
      for (int y = 0; y < h; ++y) {
        double* row = fft.real_row(spec[c], y);
        const std::size_t o = static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
        for (int x = 0; x < w; ++x)
          row[x] = sign * static_cast<double>(n[o + static_cast<std::size_t>(x)]) /
                   std::max(kMinNz, static_cast<double>(nz[o + static_cast<std::size_t>(x)]));
      }
      fft.forward(spec[c]);
    }
  });
  // Frankot–Chellappa: the least-squares integrable height, H = -i (wx P + wy Q) / (wx^2 + wy^2)
  // (FFTW's forward sign: d/dx <-> i wx). DC (the unknown offset) and the Nyquist row/column,
  // where a real derivative has no defined phase, are set to zero.
  Complex* hs = spec[0];
  const Complex* qs = spec[1];
  for (int yi = 0; yi < h; ++yi) {
    const double wy = kTwoPi * signed_index(yi, h) / h;
    for (int xi = 0; xi < hw; ++xi) {
      const double wx = kTwoPi * xi / w;
      const std::size_t k = static_cast<std::size_t>(yi) * static_cast<std::size_t>(hw) + static_cast<std::size_t>(xi);
      const double d = wx * wx + wy * wy;
      const bool nyquist = (2 * xi == w) || (2 * yi == h);
      if (d == 0 || nyquist) {
        hs[k] = 0;
        continue;
      }
      const double re = wx * hs[k].real() + wy * qs[k].real();
      const double im = wx * hs[k].imag() + wy * qs[k].imag();
      hs[k] = {im / d, -re / d};  // -i (re + i im) = im - i re
    }
  }
  fft.inverse(hs);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int y = 0; y < h; ++y) {
    const double* row = fft.real_row(hs, y);
    for (int x = 0; x < w; ++x) {
      lo = std::min(lo, row[x]);
      hi = std::max(hi, row[x]);
    }
  }
  // A flat map has no relief: all zeros (an image with no gradient and no feature lines). The
  // unnormalised inverse FFT scales heights by w h; 1e-12 of that is far below any relief.
  if (!(hi - lo > 1e-12 * static_cast<double>(w) * static_cast<double>(h))) return out;
  for (int y = 0; y < h; ++y) {
    const double* row = fft.real_row(hs, y);
    for (int x = 0; x < w; ++x) out.at(x, y) = static_cast<float>((row[x] - lo) / (hi - lo));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Orientations

Image orientation_image(const Image& intensity) {
  INKMAT_CHECK(intensity.channels() >= 1, "intensity image has no channel");
  const int w = intensity.width(), h = intensity.height();
  Image out(w, h, {"A", "M"});
  if (intensity.empty()) return out;
  // Scharr 3x3 (the rotation-accurate Sobel: its angular error is a few hundredths of a degree
  // at stripe periods of 10+ px, where Sobel's is tenths), with wrap-around neighbours since
  // maps are tileable. Written out rather than cv::Scharr, which has no BORDER_WRAP (it would
  // need a padded copy) and runs on OpenCV's own thread pool next to ours; one fused pass also
  // gives angle and magnitude without intermediate images.
  const float* src = intensity.plane(0);
  float* a = out.plane(0);
  float* m = out.plane(1);
  parallel_for_rows(h, 32, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y) {
      const float* up = src + static_cast<std::size_t>((y + h - 1) % h) * static_cast<std::size_t>(w);
      const float* mid = src + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
      const float* down = src + static_cast<std::size_t>((y + 1) % h) * static_cast<std::size_t>(w);
      for (int x = 0; x < w; ++x) {
        const int l = x == 0 ? w - 1 : x - 1, r = x == w - 1 ? 0 : x + 1;
        auto d = [](float p, float q) { return static_cast<double>(p) - static_cast<double>(q); };
        // Weights 3-10-3 across, 1/32: the response to a unit slope is 1.
        const double dx = (3 * d(up[r], up[l]) + 10 * d(mid[r], mid[l]) + 3 * d(down[r], down[l])) / 32;
        const double dy_up = (3 * d(up[l], down[l]) + 10 * d(up[x], down[x]) + 3 * d(up[r], down[r])) / 32;
        const double mag = std::sqrt(dx * dx + dy_up * dy_up);
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x);
        m[i] = static_cast<float>(mag);
        double angle = mag > 0 ? fast_atan2(dy_up, dx) : 0.0;  // (-pi, pi]
        if (angle < 0) angle += kTwoPi;
        a[i] = static_cast<float>(angle);
        if (a[i] >= static_cast<float>(kTwoPi)) a[i] = 0.0f;  // float rounding of 2 pi - tiny
      }
    }
  });
  return out;
}

Orientations measure_orientations(const Image& intensity, const OrientationOptions& options) {
  INKMAT_CHECK(options.bins >= 8, "bins " << options.bins);
  INKMAT_CHECK(options.tophat_width_rad > 0 && options.tophat_width_rad < kPi,
               "tophat_width_rad " << options.tophat_width_rad);
  const int bins = options.bins;
  const auto nb = static_cast<std::size_t>(bins);
  Orientations result;
  result.histogram.assign(nb, 0.0);
  result.tophat.assign(nb, 0.0);
  if (intensity.empty()) return result;
  const Image orient = orientation_image(intensity);
  const float* a = orient.plane(0);
  const float* m = orient.plane(1);

  // Magnitude-weighted histogram, each angle split linearly between the two nearest bin
  // centres ((i + 1/2) 2 pi / bins): the centroid refinement below is then exact for a single
  // direction. Per-chunk partial sums, added in chunk order, keep it deterministic.
  const std::size_t n = orient.pixel_count();
  constexpr std::size_t kGrain = 1 << 15;
  std::vector<std::vector<double>> partial((n + kGrain - 1) / kGrain, std::vector<double>(nb, 0.0));
  parallel_for(n, kGrain, [&](std::size_t b, std::size_t e, int) {
    std::vector<double>& hist = partial[b / kGrain];
    for (std::size_t i = b; i < e; ++i) {
      const double u = static_cast<double>(a[i]) / kTwoPi * bins - 0.5;
      const double f = std::floor(u);
      const double t = u - f;
      const int i0 = static_cast<int>(f);
      hist[static_cast<std::size_t>((i0 % bins + bins) % bins)] += (1 - t) * static_cast<double>(m[i]);
      hist[static_cast<std::size_t>(((i0 + 1) % bins + bins) % bins)] += t * static_cast<double>(m[i]);
    }
  });
  double total = 0;
  for (const auto& p : partial)
    for (std::size_t i = 0; i < nb; ++i) result.histogram[i] += p[i];
  for (double v : result.histogram) total += v;
  if (!(total > 0)) return result;
  for (double& v : result.histogram) v /= total;

  if (options.smoothing_rad > 0)
    result.histogram = circular_gaussian(result.histogram, options.smoothing_rad / kTwoPi * bins);

  // Circular white top-hat: histogram minus its opening (erosion, then dilation) by a flat
  // element of tophat_width_rad. What survives is every peak narrower than the element.
  const int half = std::max(1, static_cast<int>(std::lround(options.tophat_width_rad / kTwoPi * bins / 2)));
  const std::vector<double> opening = circular_filter(circular_filter(result.histogram, half, true), half, false);
  for (std::size_t i = 0; i < nb; ++i) result.tophat[i] = std::max(0.0, result.histogram[i] - opening[i]);

  struct Peak {
    double angle, height;
  };
  std::vector<Peak> candidates;
  const double threshold = options.peak_threshold / bins;
  const double bin_width = kTwoPi / bins;
  for (int i = 0; i < bins; ++i) {
    const double c = result.tophat[static_cast<std::size_t>(i)];
    const double l = result.tophat[static_cast<std::size_t>((i + bins - 1) % bins)];
    const double r = result.tophat[static_cast<std::size_t>((i + 1) % bins)];
    if (!(c > threshold && c > l && c >= r)) continue;
    // Sub-bin position from the peak bin and its two neighbours. Unsmoothed, a single
    // direction fills two adjacent bins (linear split) and their centroid is exact; smoothed,
    // a peak is close to a Gaussian, for which a parabola through the logarithms is exact.
    double offset = (r - l) / (l + c + r);
    if (options.smoothing_rad > 0 && l > 0 && r > 0) {
      const double ll = std::log(l), lc = std::log(c), lr = std::log(r);
      const double den = ll - 2 * lc + lr;
      offset = den < 0 ? std::clamp(0.5 * (ll - lr) / den, -0.5, 0.5) : 0.0;
    }
    candidates.push_back({wrap_angle((i + 0.5 + offset) * bin_width, kTwoPi), c});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Peak& p, const Peak& q) { return p.height > q.height; });
  // A top-hat bump is at most one element wide, so every local maximum on it lies within half
  // the element of its highest one: those are one peak. (A full element would also merge
  // distinct directions 90 degrees apart, cross-hatching, with the default 150-degree element.)
  std::vector<Peak> peaks;
  for (const Peak& p : candidates) {
    const bool near_stronger = std::any_of(peaks.begin(), peaks.end(), [&](const Peak& q) {
      return circular_distance(p.angle, q.angle, kTwoPi) < options.tophat_width_rad / 2;
    });
    if (!near_stronger) peaks.push_back(p);
  }
  for (const Peak& p : peaks) result.gradient_peaks_rad.push_back(p.angle);
  std::sort(result.gradient_peaks_rad.begin(), result.gradient_peaks_rad.end());

  // Polyline directions (perpendicular to the gradient, modulo pi). Gradient peaks theta and
  // theta + pi (the two sides of the same lines) fall together: peaks whose strokes lie within a
  // quarter of the element width (so within pi +- width/4 of each other as gradients) merge into
  // their height-weighted mean (doubled-angle average); unpaired peaks stay on their own.
  struct Cluster {
    double sx = 0, sy = 0, first = 0;
  };
  std::vector<Cluster> clusters;
  for (const Peak& p : peaks) {  // strongest first
    const double s = wrap_angle(p.angle + kPi / 2, kPi);
    auto it = std::find_if(clusters.begin(), clusters.end(), [&](const Cluster& c) {
      return circular_distance(s, c.first, kPi) < options.tophat_width_rad / 4;
    });
    if (it == clusters.end()) it = clusters.insert(clusters.end(), Cluster{0, 0, s});
    it->sx += p.height * std::cos(2 * s);
    it->sy += p.height * std::sin(2 * s);
  }
  for (const Cluster& c : clusters)
    result.dominant_orientations_rad.push_back(wrap_angle(std::atan2(c.sy, c.sx) / 2, kPi));
  std::sort(result.dominant_orientations_rad.begin(), result.dominant_orientations_rad.end());
  return result;
}

// ---------------------------------------------------------------------------------------------
// Feature lines


std::vector<Polyline> extract_feature_lines(const Image& intensity, const FeatureLineOptions& options) {
  INKMAT_CHECK(intensity.channels() >= 1, "intensity image has no channel");
  const int w = intensity.width(), h = intensity.height();
  if (intensity.empty()) return {};
  const float* src = intensity.plane(0);
  const auto [lo_it, hi_it] = std::minmax_element(src, src + intensity.pixel_count());
  if (!(*hi_it > *lo_it)) return {};
  float lo = *lo_it, hi = *hi_it;
  if (options.range_percentile > 0) {
    // Robust extremes: a few specks (a bright fleck in a bark photograph) would otherwise set
    // the threshold, and only the specks would be outlined.
    std::vector<float> v(src, src + intensity.pixel_count());
    const auto at = [&](double q) {
      const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
      std::nth_element(v.begin(), v.begin() + k, v.end());
      return v[static_cast<std::size_t>(k)];
    };
    lo = at(options.range_percentile / 100.0);
    hi = at(1.0 - options.range_percentile / 100.0);
    if (!(hi > lo)) { lo = *lo_it; hi = *hi_it; }
  }
  const float mid = 0.5f * (lo + hi);

  // §4.3: binary at the middle intensity first, so that Canny only sees the big steps.
  cv::Mat binary(h, w, CV_8U);
  for (int y = 0; y < h; ++y) {
    auto* row = binary.ptr<std::uint8_t>(y);
    const float* in = src + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    for (int x = 0; x < w; ++x) row[x] = in[x] > mid ? 255 : 0;
  }
  cv::Mat edges;
  // Any binary step has a gradient of 4 * 255 (Sobel 3x3), far above both hysteresis thresholds.
  cv::Canny(binary, edges, 100, 200, 3, true);

  // One-pixel-wide 8-connected curves: remove every edge pixel whose removal keeps its
  // neighbours connected (the corner pixel of an L step), so that only true junctions have
  // three or more neighbours. Sequential raster order: deterministic.
  EdgeMask mask(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) mask.set(x, y, edges.at<std::uint8_t>(y, x) != 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (mask.get(x, y) && mask.neighbours(x, y) >= 2 && mask.ring_components(x, y) == 1) mask.set(x, y, false);

  std::vector<Polyline> lines;
  for (const PixelChain& chain : trace_chains(mask)) {
    Polyline line;
    line.closed = chain.closed;
    // Pixel centres. Canny keeps the lower-index pixel of a binary step, so a line lies on
    // the dark or the bright side of the boundary by up to half a pixel.
    for (const auto& p : chain.pixels) line.points.push_back({p[0] + 0.5, p[1] + 0.5});
    if (line.points.size() < 2 || polyline_length(line.points, line.closed) < options.min_length_px) continue;
    // Resampled at about 1 px first, so that the smoothing's sigma is in pixels.
    line.points = smooth_polyline(resample_polyline(line.points, line.closed, 1.0), line.closed, options.smoothing_px);
    line.points = simplify_polyline(line.points, line.closed, options.simplify_px);
    lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace inkmat
