// Stipple placement (paper §5.3): weighted Lloyd relaxation (Secord 2002) on the pixel grid,
// made fast.
//
//  1. Target coverage c(p) -> nominal ink x(p) = g(c) (dot area times number density), where g
//     inverts the measured coverage of a relaxed blue-noise set of overlapping dots (table below).
//  2. Initial points: Hilbert-curve error diffusion of the density x (exactly N points, stratified
//     along the curve, so already far from white noise).
//  3. Lloyd iterations with weight x² (a centroidal Voronoi set has point density proportional to
//     weight^(1/2) in 2D, Gersho), first on a 2x downsampled grid, then at full resolution, with
//     over-relaxation. Each iteration: sites bucketed in a uniform grid of blocks; per block of
//     pixels a pruned candidate list (a site can own a pixel of the block only if its distance to
//     the block is below the smallest "farthest distance" of any site); per pixel the nearest
//     candidate. Centroid sums are exact int64 (quantised weights), so the result does not depend
//     on the thread count or the order of the reduction.
#include <inkmat/ink/stipple.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <inkmat/core/hash.h>
#include <inkmat/core/image.h>
#include <inkmat/core/parallel.h>
#include <inkmat/ink/hilbert.h>

namespace inkmat {
namespace {

// Coverage of relaxed (this engine's) blue-noise dots as a function of nominal ink x = rho * a,
// measured on flat tones (512², several dot sizes) and tabulated at x = 0, 0.1, ..., 2.0.
// Below x ~ 0.6 dots hardly overlap (coverage = x); above, overlaps grow.
constexpr std::array<double, 21> kCoverageOfInk = {
    0.0,   0.1,   0.2,   0.3,   0.4,   0.5,   0.5996, 0.6963, 0.785,   0.860,   0.912,
    0.949, 0.975, 0.987, 0.994, 0.998, 0.9992, 0.9996, 0.9998, 0.99993, 0.99997};

double coverage_of_ink(double x) {
  const double t = std::clamp(x, 0.0, 2.0) * 10.0;
  const int i = std::min(19, static_cast<int>(t));
  const double f = t - i;
  return kCoverageOfInk[static_cast<std::size_t>(i)] * (1 - f) + kCoverageOfInk[static_cast<std::size_t>(i) + 1] * f;
}

float clean(float v) { return std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f; }

// The nominal ink per pixel: a view-sized plane, written on both cores, never zeroed first
// (ImageAllocator).
using InkPlane = std::vector<double, ImageAllocator<double>>;

struct Level {
  int w = 0, h = 0;
  double scale = 1;  // full-resolution pixels per level pixel
  std::vector<std::uint32_t, ImageAllocator<std::uint32_t>> wq;  // quantised Lloyd weight, 0 = no ink
};

constexpr double kWeightScale = 1 << 20;

// The first dots: one wherever the density accumulated along the Hilbert curve
// (ink/hilbert.h) passes another 1/count of its total.
std::vector<Vec2> hilbert_init(const InkPlane& density, int w, int h, int count, std::uint64_t seed) {
  double total = 0;
  for (double v : density) total += v;
  std::vector<Vec2> pts;
  pts.reserve(static_cast<std::size_t>(count));
  if (total <= 0 || count <= 0) return pts;
  const double step = total / count;
  const double offset = unit_double(mix64(seed ^ 0x51ed270b27a3c2d1ULL));
  double acc = -offset * step;  // a point is emitted whenever acc crosses 0
  int last_x = -1, last_y = -1;
  // Blocks without ink (the paper round the object, a highlight) are skipped whole.
  const int bw = (w + static_cast<int>(kHilbertBlock) - 1) / static_cast<int>(kHilbertBlock);
  const int bh = (h + static_cast<int>(kHilbertBlock) - 1) / static_cast<int>(kHilbertBlock);
  std::vector<std::uint8_t> inked(static_cast<std::size_t>(bw) * bh, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (density[static_cast<std::size_t>(y) * w + x] > 0)
        inked[static_cast<std::size_t>(y / static_cast<int>(kHilbertBlock)) * bw + x / static_cast<int>(kHilbertBlock)] = 1;
  hilbert_walk(
      w, h, [&](int bx, int by) { return inked[static_cast<std::size_t>(by) * bw + bx] != 0; },
      [&](std::uint32_t x, std::uint32_t y) {
        const double v = density[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x];
        if (v <= 0) return true;
        last_x = static_cast<int>(x);
        last_y = static_cast<int>(y);
        acc += v;
        while (acc >= 0 && static_cast<int>(pts.size()) < count) {
          const std::uint64_t k = mix64(seed * 0x9e3779b97f4a7c15ULL + pts.size());
          pts.push_back({x + unit_double(k), y + unit_double(mix64(k))});
          acc -= step;
        }
        return static_cast<int>(pts.size()) < count;
      });
  while (static_cast<int>(pts.size()) < count && last_x >= 0) {  // rounding leftovers
    const std::uint64_t k = mix64(seed * 0x9e3779b97f4a7c15ULL + pts.size());
    pts.push_back({last_x + unit_double(k), last_y + unit_double(mix64(k))});
  }
  return pts;
}

struct Cand {
  std::uint32_t index;
  float x, y, dmin2;
};

// Weighted Lloyd iterations of `sites` (full-resolution coordinates) on a level.
void lloyd(const Level& L, std::vector<Vec2>& sites, int iterations, double omega) {
  const std::size_t n = sites.size();
  if (n == 0 || iterations <= 0) return;
  std::size_t positive = 0;
  for (auto v : L.wq) positive += v > 0;
  if (positive == 0) return;
  const double spacing = std::sqrt(static_cast<double>(positive) / static_cast<double>(n));
  const int B = std::clamp(static_cast<int>(std::lround(1.5 * spacing)), 4, 32);
  const int gw = (L.w + B - 1) / B, gh = (L.h + B - 1) / B;
  // Blocks holding ink.
  std::vector<std::uint8_t> block_ink(static_cast<std::size_t>(gw) * gh, 0);
  for (int y = 0; y < L.h; ++y)
    for (int x = 0; x < L.w; ++x)
      if (L.wq[static_cast<std::size_t>(y) * L.w + x]) block_ink[static_cast<std::size_t>(y / B) * gw + x / B] = 1;

  // Per-thread sums of mass and moments: integers, so their total does not depend on which
  // thread summed which block (exact, associative addition).
  std::vector<std::vector<std::int64_t>> acc(static_cast<std::size_t>(thread_slot_count()));
  std::vector<float> sx(n), sy(n);
  std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(gw) * gh + 1), cell_items(n);
  const double inv = 1.0 / L.scale;

  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < n; ++i) {
      sx[i] = static_cast<float>(sites[i].x * inv);
      sy[i] = static_cast<float>(sites[i].y * inv);
    }
    // Counting sort of sites into cells (stable: index order within a cell).
    std::fill(cell_start.begin(), cell_start.end(), 0u);
    auto cell_of = [&](std::size_t i) {
      const int cx = std::clamp(static_cast<int>(sx[i] / static_cast<float>(B)), 0, gw - 1);
      const int cy = std::clamp(static_cast<int>(sy[i] / static_cast<float>(B)), 0, gh - 1);
      return static_cast<std::size_t>(cy) * gw + cx;
    };
    for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of(i) + 1];
    for (std::size_t c = 0; c + 1 < cell_start.size(); ++c) cell_start[c + 1] += cell_start[c];
    {
      std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
      for (std::size_t i = 0; i < n; ++i) cell_items[fill[cell_of(i)]++] = static_cast<std::uint32_t>(i);
    }
    for (auto& a : acc) a.assign(3 * n, 0);

    parallel_for(static_cast<std::size_t>(gh), 1, [&](std::size_t b0, std::size_t b1, int t) {
      std::vector<std::int64_t>& A = acc[static_cast<std::size_t>(t)];
      std::vector<Cand> found;
      std::vector<float> cx, cy;
      std::vector<std::uint32_t> ci;
      for (int by = static_cast<int>(b0); by < static_cast<int>(b1); ++by) {
        for (int bx = 0; bx < gw; ++bx) {
          if (!block_ink[static_cast<std::size_t>(by) * gw + bx]) continue;
          const int x0 = bx * B, x1 = std::min(L.w, x0 + B), y0 = by * B, y1 = std::min(L.h, y0 + B);
          const float rx0 = static_cast<float>(x0) + 0.5f, rx1 = static_cast<float>(x1) - 0.5f;
          const float ry0 = static_cast<float>(y0) + 0.5f, ry1 = static_cast<float>(y1) - 0.5f;
          found.clear();
          float U = std::numeric_limits<float>::infinity();
          const int rmax = std::max(gw, gh);
          for (int r = 0; r <= rmax; ++r) {
            const int cy0 = by - r, cy1 = by + r, cx0 = bx - r, cx1 = bx + r;
            auto visit = [&](int gx, int gy) {
              const std::size_t c = static_cast<std::size_t>(gy) * gw + gx;
              for (std::uint32_t k = cell_start[c]; k < cell_start[c + 1]; ++k) {
                const std::uint32_t i = cell_items[k];
                const float px = sx[i], py = sy[i];
                const float dx = px < rx0 ? rx0 - px : (px > rx1 ? px - rx1 : 0.0f);
                const float dy = py < ry0 ? ry0 - py : (py > ry1 ? py - ry1 : 0.0f);
                const float fx = std::max(std::abs(px - rx0), std::abs(px - rx1));
                const float fy = std::max(std::abs(py - ry0), std::abs(py - ry1));
                const float dmin2 = dx * dx + dy * dy;
                U = std::min(U, fx * fx + fy * fy);
                if (dmin2 <= U) found.push_back({i, px, py, dmin2});
              }
            };
            for (int gy = std::max(0, cy0); gy <= std::min(gh - 1, cy1); ++gy) {
              if (gy == cy0 || gy == cy1) {
                for (int gx = std::max(0, cx0); gx <= std::min(gw - 1, cx1); ++gx) visit(gx, gy);
              } else {
                if (cx0 >= 0) visit(cx0, gy);
                if (cx1 <= gw - 1 && cx1 != cx0) visit(cx1, gy);
              }
            }
            const float reach = static_cast<float>(r * B) + 0.5f;
            if (U < reach * reach) break;
          }
          std::sort(found.begin(), found.end(), [](const Cand& a, const Cand& b) { return a.index < b.index; });
          cx.clear();
          cy.clear();
          ci.clear();
          for (const Cand& f : found)
            if (f.dmin2 <= U) {
              cx.push_back(f.x);
              cy.push_back(f.y);
              ci.push_back(f.index);
            }
          const std::size_t m = ci.size();
          if (m == 0) continue;
          for (int y = y0; y < y1; ++y) {
            const std::uint32_t* row = L.wq.data() + static_cast<std::size_t>(y) * L.w;
            const float py = static_cast<float>(y) + 0.5f;
            for (int x = x0; x < x1; ++x) {
              const std::uint32_t wv = row[x];
              if (!wv) continue;
              const float px = static_cast<float>(x) + 0.5f;
              float best = std::numeric_limits<float>::infinity();
              std::size_t bj = 0;
              for (std::size_t j = 0; j < m; ++j) {
                const float dx = cx[j] - px, dy = cy[j] - py;
                const float d = dx * dx + dy * dy;
                if (d < best) {
                  best = d;
                  bj = j;
                }
              }
              std::int64_t* a = A.data() + 3 * static_cast<std::size_t>(ci[bj]);
              a[0] += wv;
              a[1] += static_cast<std::int64_t>(wv) * x;
              a[2] += static_cast<std::int64_t>(wv) * y;
            }
          }
        }
      }
    });

    parallel_for(n, 4096, [&](std::size_t i0, std::size_t i1, int) {
      for (std::size_t i = i0; i < i1; ++i) {
        std::int64_t m = 0, mx = 0, my = 0;
        for (const auto& a : acc) {
          m += a[3 * i];
          mx += a[3 * i + 1];
          my += a[3 * i + 2];
        }
        if (m <= 0) continue;
        const double cxv = static_cast<double>(mx) / static_cast<double>(m) + 0.5;
        const double cyv = static_cast<double>(my) / static_cast<double>(m) + 0.5;
        const double ox = sites[i].x * inv, oy = sites[i].y * inv;
        double nx = ox + omega * (cxv - ox), ny = oy + omega * (cyv - oy);
        nx = std::clamp(nx, 0.0, std::nextafter(static_cast<double>(L.w), 0.0));
        ny = std::clamp(ny, 0.0, std::nextafter(static_cast<double>(L.h), 0.0));
        if (L.wq[static_cast<std::size_t>(ny) * L.w + static_cast<std::size_t>(nx)] == 0) {
          nx = cxv;
          ny = cyv;
        }
        sites[i] = {nx * L.scale, ny * L.scale};
      }
    });
  }
}

// The Lloyd weight of a pixel: its ink squared (computed where it is read, not stored: an
// image of doubles less at every view size).
double lloyd_weight(const InkPlane& ink, std::size_t i) { return ink[i] * ink[i]; }

// (The largest is the same whichever core found it.)
double max_lloyd_weight(const InkPlane& ink) {
  constexpr std::size_t kChunk = std::size_t{1} << 18;
  std::vector<double> chunk_max((ink.size() + kChunk - 1) / kChunk, 0.0);
  parallel_for(ink.size(), kChunk, [&](std::size_t b, std::size_t e, int) {
    double m = 0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, lloyd_weight(ink, i));
    chunk_max[b / kChunk] = m;
  });
  double wmax = 0;
  for (double m : chunk_max) wmax = std::max(wmax, m);
  return wmax;
}

Level make_level(const InkPlane& ink, int w, int h, int factor) {
  Level L;
  L.w = (w + factor - 1) / factor;
  L.h = (h + factor - 1) / factor;
  L.scale = factor;
  const double wmax = max_lloyd_weight(ink);
  if (wmax <= 0) {
    L.wq.assign(static_cast<std::size_t>(L.w) * L.h, 0);
    return L;
  }
  L.wq.resize(static_cast<std::size_t>(L.w) * L.h);  // every entry written below
  const double norm = kWeightScale / (wmax * factor * factor);
  const auto quantise = [&](double sum) { return static_cast<std::uint32_t>(std::max(1.0, std::round(sum * norm))); };
  if (factor == 1) {  // a level pixel's sum is its one pixel's weight
    parallel_for(L.wq.size(), std::size_t{1} << 18, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) {
        const double v = lloyd_weight(ink, i);
        L.wq[i] = v > 0 ? quantise(v) : 0;
      }
    });
    return L;
  }
  // By rows of the level: each level pixel sums its image pixels in the same order (rows down,
  // then along each row) whichever core takes it.
  parallel_for_rows(L.h, 16, [&](int ly0, int ly1, int) {
    std::vector<double> sum(static_cast<std::size_t>(L.w));
    for (int ly = ly0; ly < ly1; ++ly) {
      std::fill(sum.begin(), sum.end(), 0.0);
      for (int y = ly * factor; y < std::min(h, (ly + 1) * factor); ++y)
        for (int x = 0; x < w; ++x) sum[static_cast<std::size_t>(x / factor)] += lloyd_weight(ink, static_cast<std::size_t>(y) * w + x);
      for (int lx = 0; lx < L.w; ++lx) {
        const double v = sum[static_cast<std::size_t>(lx)];
        L.wq[static_cast<std::size_t>(ly) * L.w + lx] = v > 0 ? quantise(v) : 0;
      }
    }
  });
  return L;
}

// A level `up` times finer than the image (each pixel split into up x up cells of its weight).
Level make_fine_level(const InkPlane& ink, int w, int h, int up) {
  Level L;
  L.w = w * up;
  L.h = h * up;
  L.scale = 1.0 / up;
  L.wq.assign(static_cast<std::size_t>(L.w) * L.h, 0);
  const double wmax = max_lloyd_weight(ink);
  if (wmax <= 0) return L;
  for (int y = 0; y < L.h; ++y)
    for (int x = 0; x < L.w; ++x) {
      const double v = lloyd_weight(ink, static_cast<std::size_t>(y / up) * w + x / up);
      if (v > 0) L.wq[static_cast<std::size_t>(y) * L.w + x] = static_cast<std::uint32_t>(std::max(1.0, std::round(v / wmax * kWeightScale)));
    }
  return L;
}

}  // namespace

double stipple_ink_for_coverage(double coverage) {
  const double c = std::clamp(coverage, 0.0, 1.0);
  if (c <= 0) return 0;
  if (c >= kCoverageOfInk.back()) return 2.0;
  double lo = 0, hi = 2.0;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (lo + hi);
    (coverage_of_ink(mid) < c ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double stipple_total_ink_area(const Image& coverage) {
  if (coverage.empty()) return 0;
  const float* p = coverage.plane(0);
  double total = 0;
  for (std::size_t i = 0; i < coverage.pixel_count(); ++i) total += stipple_ink_for_coverage(clean(p[i]));
  return total;
}

double stipple_diameter_for_count(const Image& coverage, int count) {
  if (count <= 0) return 0;
  const double area = stipple_total_ink_area(coverage) / count;
  return std::sqrt(4 * area / kPi);
}

namespace {
/// place_stipples; `release` is null or the coverage itself, freed once read.
std::vector<Vec2> place_stipples_releasing(const Image& coverage, const StippleOptions& options, Image* release) {
  if (coverage.empty()) return {};
  const int w = coverage.width(), h = coverage.height();
  const std::size_t np = coverage.pixel_count();
  const float* src = coverage.plane(0);
  // Nominal ink per pixel, via a small lookup table over coverage (fine steps).
  constexpr int kTable = 4096;
  std::vector<double> table(kTable + 1);
  for (int i = 0; i <= kTable; ++i) table[static_cast<std::size_t>(i)] = stipple_ink_for_coverage(static_cast<double>(i) / kTable);
  InkPlane ink(np);
  parallel_for(np, std::size_t{1} << 18, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t i = b; i < e; ++i) {
      const float c = clean(src[i]);
      if (c <= 0) {
        ink[i] = 0;
        continue;
      }
      const double t = static_cast<double>(c) * kTable;
      const int k = std::min(kTable - 1, static_cast<int>(t));
      const double f = t - k;
      ink[i] = std::max(1e-9, table[static_cast<std::size_t>(k)] * (1 - f) + table[static_cast<std::size_t>(k) + 1] * f);
    }
  });
  double total = 0;  // summed in pixel order, as hilbert_init sums it
  for (double v : ink) total += v;
  if (release) *release = {};
  if (total <= 0) return {};
  const double d = options.dot_diameter_px;
  int count = 0;
  if (options.count) {
    count = std::max(0, *options.count);
  } else {
    if (!(d > 0) || !std::isfinite(d)) return {};
    count = static_cast<int>(std::lround(total / (kPi * d * d / 4)));
  }
  if (count == 0) return {};

  std::vector<Vec2> sites = hilbert_init(ink, w, h, count, options.seed);
  const double spacing = std::sqrt(static_cast<double>(np) / count);
  // The grid most iterations run on: the image, or where the dots are 20 pixels apart and more
  // (a 4096² view's 30k dots), a 2^k x coarser one that keeps them at least 10 of its pixels
  // apart, as a 2048² view's are on the image itself; the last few then run on the image.
  // Cells of a few hundred pixels converge no better than cells of a hundred, for 4x the work
  // (most of a 4096² view's stipple stage).
  int factor = 1;
  while (spacing / (2 * factor) >= 10) factor *= 2;
  if (spacing >= 6 && w >= 64 && h >= 64) {
    const Level coarse = make_level(ink, w, h, 2 * factor);
    lloyd(coarse, sites, 12, 1.8);
  }
  const Level fine = make_level(ink, w, h, factor);
  const int fine_iters = 16, up_iters = 4;
  if (factor > 1) {
    lloyd(fine, sites, fine_iters - up_iters, 1.8);
    lloyd(make_level(ink, w, h, 1), sites, up_iters, 1.8);
  } else if (spacing < 8) {  // small cells: a few last iterations on a 2x finer grid (NN-CV 0.079 -> 0.065 at spacing 4)
    lloyd(fine, sites, fine_iters - up_iters, 1.8);
    const Level finer = make_fine_level(ink, w, h, 2);
    lloyd(finer, sites, up_iters, 1.8);
  } else {
    lloyd(fine, sites, fine_iters, 1.8);
  }

  // Dots only on inked pixels: move any stray site to the nearest inked pixel's centre.
  for (Vec2& s : sites) {
    const int px = std::clamp(static_cast<int>(s.x), 0, w - 1), py = std::clamp(static_cast<int>(s.y), 0, h - 1);
    if (ink[static_cast<std::size_t>(py) * w + px] > 0) continue;
    double best = std::numeric_limits<double>::infinity();
    Vec2 to = s;
    for (int r = 1; r < std::max(w, h) && !std::isfinite(best); ++r) {
      for (int y = std::max(0, py - r); y <= std::min(h - 1, py + r); ++y)
        for (int x = std::max(0, px - r); x <= std::min(w - 1, px + r); ++x) {
          if (ink[static_cast<std::size_t>(y) * w + x] <= 0) continue;
          const double dx = x + 0.5 - s.x, dy = y + 0.5 - s.y, dd = dx * dx + dy * dy;
          if (dd < best) {
            best = dd;
            to = {x + 0.5, y + 0.5};
          }
        }
    }
    s = to;
  }
  return sites;
}

}  // namespace

std::vector<Vec2> place_stipples(const Image& coverage, const StippleOptions& options) {
  return place_stipples_releasing(coverage, options, nullptr);
}

std::vector<Vec2> place_stipples(Image&& coverage, const StippleOptions& options) {
  return place_stipples_releasing(coverage, options, &coverage);
}

}  // namespace inkmat
