#include <inkmat/abstraction/spherical_harmonics.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>

#include <inkmat/core/error.h>
#include <inkmat/core/quadrature.h>
#include <inkmat/core/fft.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kY00 = 0.28209479177387814347;  // sqrt(1/(4 pi)) = Y_00

// A seed Pbar_m^m below this ends the m loop: seeds only fall with m from there on (their ratio
// sqrt((2m+1)/(2m)) sin t is < 1 unless sin t ~ 1, where seeds are not small), and the largest
// growth of a column from its seed, sqrt((2L+1)/(2m+1) binom(L+m, 2m)) (|Gegenbauer| <= its
// value at 1), is below 1e107 for L <= 512 and 1e209 for L <= 1000, so everything dropped is
// below 1e-91. It also keeps subnormals (slow) out of the recurrences.
constexpr double kTinySeed = 1e-300;

// ---------------------------------------------------------------------------------------------
// Recurrence coefficients of the fully normalised associated Legendre functions, column by
// column (fixed m), for bands up to cap:
//   Pbar_m^m     = sqrt((2m+1)/(2m)) sin t Pbar_{m-1}^{m-1},   Pbar_0^0 = sqrt(1/(4 pi))
//   Pbar_{m+1}^m = sqrt(2m+3) x Pbar_m^m
//   Pbar_l^m     = a_lm x Pbar_{l-1}^m - b_lm Pbar_{l-2}^m,
//   a_lm = sqrt((4l^2-1)/(l^2-m^2)),  b_lm = a_lm sqrt(((l-1)^2-m^2)/(4(l-1)^2-1)).
// Every factor is O(1): no factorials, so nothing overflows at any band.
class LegendreTable {
 public:
  explicit LegendreTable(int cap) : cap_(cap), offset_(static_cast<std::size_t>(cap) + 2), seed_(static_cast<std::size_t>(cap) + 1),
                                    first_(static_cast<std::size_t>(cap) + 1) {
    std::size_t total = 0;
    for (int m = 0; m <= cap; ++m) {
      offset_[static_cast<std::size_t>(m)] = total;
      total += static_cast<std::size_t>(cap - m + 1);
    }
    offset_[static_cast<std::size_t>(cap) + 1] = total;
    a_.assign(total, 0.0);
    b_.assign(total, 0.0);
    for (int m = 0; m <= cap; ++m) {
      seed_[static_cast<std::size_t>(m)] = m == 0 ? kY00 : std::sqrt((2.0 * m + 1) / (2.0 * m));
      first_[static_cast<std::size_t>(m)] = std::sqrt(2.0 * m + 3);
      double* a = a_.data() + offset_[static_cast<std::size_t>(m)];
      double* b = b_.data() + offset_[static_cast<std::size_t>(m)];
      const double mm = static_cast<double>(m) * m;
      for (int l = m + 2; l <= cap; ++l) {
        const double ll = static_cast<double>(l) * l, l1 = static_cast<double>(l - 1) * (l - 1);
        const double al = std::sqrt((4 * ll - 1) / (ll - mm));
        a[l - m] = al;
        b[l - m] = al * std::sqrt((l1 - mm) / (4 * l1 - 1));
      }
    }
  }
  int cap() const { return cap_; }
  double seed_ratio(int m) const { return seed_[static_cast<std::size_t>(m)]; }  // m >= 1
  double first(int m) const { return first_[static_cast<std::size_t>(m)]; }
  // Indexed by l - m; entries 0 and 1 are unused.
  const double* a(int m) const { return a_.data() + offset_[static_cast<std::size_t>(m)]; }
  const double* b(int m) const { return b_.data() + offset_[static_cast<std::size_t>(m)]; }

 private:
  int cap_;
  std::vector<std::size_t> offset_;
  std::vector<double> seed_, first_, a_, b_;
};

// One table shared by all calls, rebuilt larger when a call needs more bands. Callers keep
// their shared_ptr, so a rebuild never pulls a table from under a running call.
std::shared_ptr<const LegendreTable> legendre_table(int band_limit) {
  static std::mutex mutex;
  static std::shared_ptr<const LegendreTable> table;
  std::lock_guard<std::mutex> lock(mutex);
  if (!table || table->cap() < band_limit) table = std::make_shared<const LegendreTable>(std::max(band_limit, 64));
  return table;
}

// Pbar_m^m(x) from sin t, by the seed recurrence; 0 once it falls below kTinySeed.
double legendre_seed(const LegendreTable& t, int m, double s) {
  double p = kY00;
  for (int k = 1; k <= m; ++k) {
    p *= t.seed_ratio(k) * s;
    if (p < kTinySeed) return 0;
  }
  return p;
}

// Pbar_l^m(x), l = m..L, into out[l - m], from the seed pmm = Pbar_m^m(x).
void legendre_column(const LegendreTable& t, int m, int L, double x, double pmm, double* out) {
  out[0] = pmm;
  if (L == m) return;
  double p2 = pmm, p1 = t.first(m) * x * pmm;
  out[1] = p1;
  const double* a = t.a(m);
  const double* b = t.b(m);
  for (int k = 2; k <= L - m; ++k) {
    const double p = a[k] * x * p1 - b[k] * p2;
    out[k] = p;
    p2 = p1;
    p1 = p;
  }
}

struct Polar {
  double x = 1, s = 0;     // cos t, sin t
  double cp = 1, sp = 0;   // cos p, sin p
};
Polar polar_of(const Vec3& d) {
  const double r = length(d);
  INKMAT_CHECK(r > 0 && std::isfinite(r), "spherical harmonics need a nonzero finite direction, got (" << d.x << ", "
                                                                                                      << d.y << ", " << d.z << ")");
  Polar p;
  const double rho = std::hypot(d.x, d.y);
  p.x = std::clamp(d.z / r, -1.0, 1.0);
  p.s = rho / r;  // from x and y, not sqrt(1 - x^2): accurate near the poles
  if (rho > 0) {
    p.cp = d.x / rho;
    p.sp = d.y / rho;
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
// The shared back end of both projections: rings of constant t, each given by its cos t and the
// Fourier series of the ring's (weighted) samples in p,
//   F_r(m) = sum_k g_rk exp(-i m p_k),   m = 0..mcut_r,
// (mcut_r: beyond it every Pbar_l^m(x_r), l <= L, is negligible). Then
//   c_l0 = sum_r Pbar_l^0(x_r) Re F_r(0),
//   c_lm = sqrt2 sum_r Pbar_l^m(x_r) Re F_r(m),   c_l-m = -sqrt2 sum_r Pbar_l^m(x_r) Im F_r(m).
struct RingSpectra {
  std::vector<double> x, s;
  std::vector<int> mcut;
  std::vector<std::size_t> offset;  // F of ring r at offset[r] + m
  std::vector<double> re, im;

  void resize_rings(std::size_t n) {
    x.assign(n, 0);
    s.assign(n, 0);
    mcut.assign(n, 0);
    offset.assign(n + 1, 0);
  }
  void allocate_spectra() {
    for (std::size_t r = 0; r < mcut.size(); ++r) offset[r + 1] = offset[r] + static_cast<std::size_t>(mcut[r]) + 1;
    re.assign(offset.back(), 0);
    im.assign(offset.back(), 0);
  }
};

// Four doubles, as GCC/Clang vector extensions: plain SSE2 pairs by default, one register where
// the target has wider vectors. IEEE operations lane by lane, so results do not change with it.
typedef double V4 __attribute__((vector_size(32)));

// Parallel over m: every m writes its own coefficients (l, +-m) and sums its rings in ring
// order. The m range is cut into contiguous chunks of about equal work (fixed by the data, not
// by the thread count); a chunk carries the seeds Pbar_m^m(x_r) of all rings along its m, after
// computing them up to its first m by the very same products, so results are bit-identical
// however the chunks fall on threads. Rings go four at a time (one per vector lane) through the
// l recurrence: four independent chains that also hide each other's latency.
ShCoefficients legendre_sum(const RingSpectra& rings, int L) {
  const auto table_ptr = legendre_table(L);
  const LegendreTable& table = *table_ptr;
  const std::size_t R = rings.x.size();

  // Work of column m: (L - m + 1) x (rings with mcut >= m).
  std::vector<std::size_t> rings_at(static_cast<std::size_t>(L) + 2, 0);
  for (std::size_t r = 0; r < R; ++r) ++rings_at[static_cast<std::size_t>(rings.mcut[r])];
  for (int m = L - 1; m >= 0; --m) rings_at[static_cast<std::size_t>(m)] += rings_at[static_cast<std::size_t>(m) + 1];
  double total_work = 0;
  for (int m = 0; m <= L; ++m) total_work += static_cast<double>(L - m + 1) * static_cast<double>(rings_at[static_cast<std::size_t>(m)]);
  constexpr int kChunks = 32;
  std::vector<int> chunk_start{0};
  double work = 0;
  for (int m = 0; m <= L; ++m) {
    work += static_cast<double>(L - m + 1) * static_cast<double>(rings_at[static_cast<std::size_t>(m)]);
    if (m < L && work >= total_work * static_cast<double>(chunk_start.size()) / kChunks) chunk_start.push_back(m + 1);
  }
  chunk_start.push_back(L + 1);

  ShCoefficients out(L);
  parallel_for(chunk_start.size() - 1, 1, [&](std::size_t cb, std::size_t ce, int) {
    std::vector<double> seed(R);
    std::vector<V4> acc_re, acc_im;
    std::vector<std::size_t> act;
    for (std::size_t chunk = cb; chunk < ce; ++chunk) {
      const int m0 = chunk_start[chunk], m1 = chunk_start[chunk + 1];
      for (std::size_t r = 0; r < R; ++r) {
        double p = kY00;
        for (int m = 1; m <= m0 && p != 0; ++m) {
          p *= table.seed_ratio(m) * rings.s[r];
          if (p < kTinySeed) p = 0;
        }
        seed[r] = p;
      }
      for (int m = m0; m < m1; ++m) {
        if (m > m0)
          for (std::size_t r = 0; r < R; ++r) {
            double p = seed[r];
            if (p == 0) continue;
            p *= table.seed_ratio(m) * rings.s[r];
            seed[r] = p < kTinySeed ? 0 : p;
          }
        const std::size_t mu = static_cast<std::size_t>(m);
        const int n = L - m + 1;
        const V4 zero = {0, 0, 0, 0};
        acc_re.assign(static_cast<std::size_t>(n), zero);
        acc_im.assign(static_cast<std::size_t>(n), zero);
        act.clear();
        for (std::size_t r = 0; r < R; ++r)
          if (rings.mcut[r] >= m && seed[r] != 0) act.push_back(r);
        const double* a = table.a(m);
        const double* bb = table.b(m);
        const double c1 = table.first(m);
        // Lane k of the accumulators sums the rings act[k], act[k+4], ... in order; the lanes
        // are added at the end.
        for (std::size_t i = 0; i < act.size(); i += 4) {
          V4 x = zero, p2 = zero, fr = zero, fi = zero;
          for (std::size_t k = 0; k < 4 && i + k < act.size(); ++k) {
            const std::size_t r = act[i + k];
            x[k] = rings.x[r];
            p2[k] = seed[r];
            fr[k] = rings.re[rings.offset[r] + mu];
            fi[k] = rings.im[rings.offset[r] + mu];
          }
          acc_re[0] += p2 * fr;
          acc_im[0] += p2 * fi;
          if (n == 1) continue;
          V4 p1 = c1 * x * p2;
          acc_re[1] += p1 * fr;
          acc_im[1] += p1 * fi;
          V4* are = acc_re.data();
          V4* aim = acc_im.data();
          for (int j = 2; j < n; ++j) {
            const V4 p = a[j] * x * p1 - bb[j] * p2;
            are[j] += p * fr;
            aim[j] += p * fi;
            p2 = p1;
            p1 = p;
          }
        }
        std::vector<double> are(static_cast<std::size_t>(n)), aim(static_cast<std::size_t>(n));
        for (std::size_t j = 0; j < static_cast<std::size_t>(n); ++j) {
          are[j] = ((acc_re[j][0] + acc_re[j][1]) + acc_re[j][2]) + acc_re[j][3];
          aim[j] = ((acc_im[j][0] + acc_im[j][1]) + acc_im[j][2]) + acc_im[j][3];
        }
        for (int l = m; l <= L; ++l) {
          const std::size_t j = static_cast<std::size_t>(l - m);
          if (m == 0) {
            out.at(l, 0) = are[j];
          } else {
            out.at(l, m) = kSqrt2 * are[j];
            out.at(l, -m) = -kSqrt2 * aim[j];
          }
        }
      }
    }
  });
  return out;
}

// ---------------------------------------------------------------------------------------------
// Per-thread FFT buffers (core/fft.h), grown to the largest ring's transform.
struct FftBuffers {
  FftBuffer<double> in;
  FftBuffer<Complex> out;
  int capacity = 0;
  void reserve(int n) {
    if (n <= capacity) return;
    in = FftBuffer<double>(static_cast<std::size_t>(n));
    out = FftBuffer<Complex>(static_cast<std::size_t>(n / 2 + 1));
    capacity = n;
  }
};

// Smallest n >= target among 8, 10, 12, 16, 18, 20, 24, 30, 32, 36, ... (c 2^a, c in {8, 9, 10,
// 12, 15}, even): fast FFT sizes at most 25% above the target, and few of them, so that rings
// share plans and neighbouring rings often share their sample weights.
int fft_size(int target) {
  for (int scale = 1;; scale *= 2)
    for (int c : {8, 9, 10, 12, 15})
      if (c * scale >= target && (c * scale) % 2 == 0) return c * scale;
}

// Cubic Lagrange weights of the nodes -1, 0, 1, 2 at fraction f in [0, 1).
inline std::array<double, 4> cubic_weights(double f) {
  const double fm1 = f - 1, fm2 = f - 2, fp1 = f + 1;
  return {-f * fm1 * fm2 * (1.0 / 6), fp1 * fm1 * fm2 * 0.5, -fp1 * f * fm2 * 0.5, fp1 * f * fm1 * (1.0 / 6)};
}

// atan2 for the fast projection, two divisions and no polynomial of high degree: with r the
// smaller over the larger of |x|, |y| and r_i = i/64 near it, atan r = atan r_i + atan d,
// d = (r - r_i)/(1 + r r_i), |d| <= 1/128, where four terms of the series leave < 1e-20.
// (vec.h's fast_atan2 has a degree-13 polynomial behind an unpredictable branch; this runs
// three times per point.)
class TableAtan2 {
 public:
  TableAtan2() {
    for (int i = 0; i <= kSteps; ++i) table_[static_cast<std::size_t>(i)] = std::atan(static_cast<double>(i) / kSteps);
  }
  // In [-pi, pi]; 0 for (0, 0).
  double operator()(double y, double x) const {
    const double ax = std::abs(x), ay = std::abs(y);
    const double a = std::min(ax, ay), b = std::max(ax, ay);
    if (!(b > 0)) return 0;
    const int i = static_cast<int>(a / b * kSteps + 0.5);
    const double ri = static_cast<double>(i) * (1.0 / kSteps);
    const double d = (a - ri * b) / (b + ri * a);
    const double d2 = d * d;
    double phi = table_[static_cast<std::size_t>(i)] + d * (1 - d2 * (1.0 / 3 - d2 * (1.0 / 5 - d2 * (1.0 / 7))));
    phi = ay > ax ? kPi / 2 - phi : phi;
    phi = x < 0 ? kPi - phi : phi;
    return y < 0 ? -phi : phi;
  }

 private:
  static constexpr int kSteps = 64;
  std::array<double, kSteps + 1> table_{};
};
const TableAtan2& table_atan2() {
  static const TableAtan2 t;
  return t;
}

// Grid of the fast projection. The splat is cubic Lagrange interpolation (in t and in p), whose
// error on a trig polynomial of degree k sampled at step h is at most (9/16)(k h)^4/4! of its
// amplitude; at k h = 0.25 that is 9e-5, so band energies (two such errors, one per direction,
// each entering the energy twice, and mostly averaging out) stay well inside 1e-3 of the exact
// projection (measured on random sets, L = 16..200: 5e-5 typical, 4e-4 at worst).
constexpr double kRingStep = 0.25;    // L x (ring spacing in t)
constexpr double kSampleStep = 0.25;  // mcut x (sample spacing in p)
// A column whose |Pbar_l^m(x_r)| stays below this for every l <= L is dropped (ring weights sum
// to at most ~1.3 x the total weight, so coefficients move by < 1e-15 of it).
constexpr double kColumnEpsilon = 1e-15;

bool column_matters(const LegendreTable& t, int m, int L, double x, double s, std::vector<double>& scratch) {
  const double seed = legendre_seed(t, m, s);
  if (seed == 0) return false;
  legendre_column(t, m, L, x, seed, scratch.data());
  for (int k = 0; k <= L - m; ++k)
    if (std::abs(scratch[static_cast<std::size_t>(k)]) >= kColumnEpsilon) return true;
  return false;
}

// Largest m whose column matters at x (binary search: beyond the turning point m ~ L sin t the
// columns decay monotonically with m).
int column_cutoff(const LegendreTable& t, int L, double x, double s, std::vector<double>& scratch) {
  if (s == 0) return 0;
  int lo = 0, hi = L + 1;  // column lo matters (m = 0 always does), hi does not
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (column_matters(t, mid, L, x, s, scratch)) lo = mid;
    else hi = mid;
  }
  return lo;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

void sh_eval(const Vec3& d, int band_limit, double* out) {
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  const int L = band_limit;
  std::fill(out, out + sh_count(L), 0.0);
  const Polar q = polar_of(d);
  const auto table_ptr = legendre_table(L);
  const LegendreTable& table = *table_ptr;
  thread_local std::vector<double> column;
  column.resize(static_cast<std::size_t>(L) + 1);
  double pmm = kY00, cm = 1, sm = 0;
  for (int m = 0; m <= L; ++m) {
    if (m > 0) {
      pmm *= table.seed_ratio(m) * q.s;
      if (pmm < kTinySeed) break;
      const double c = cm * q.cp - sm * q.sp;
      sm = sm * q.cp + cm * q.sp;
      cm = c;
    }
    legendre_column(table, m, L, q.x, pmm, column.data());
    for (int l = m; l <= L; ++l) {
      const double v = column[static_cast<std::size_t>(l - m)];
      if (m == 0) {
        out[sh_index(l, 0)] = v;
      } else {
        out[sh_index(l, m)] = kSqrt2 * v * cm;
        out[sh_index(l, -m)] = kSqrt2 * v * sm;
      }
    }
  }
}

double sh_basis(int l, int m, const Vec3& d) {
  INKMAT_CHECK(l >= 0 && m >= -l && m <= l, "no basis function (" << l << ", " << m << ")");
  const Polar q = polar_of(d);
  const auto table_ptr = legendre_table(l);
  const int am = std::abs(m);
  const double seed = legendre_seed(*table_ptr, am, q.s);
  if (seed == 0) return 0;
  std::vector<double> column(static_cast<std::size_t>(l - am) + 1);
  legendre_column(*table_ptr, am, l, q.x, seed, column.data());
  const double v = column.back();
  if (m == 0) return v;
  const double p = std::atan2(q.sp, q.cp);
  return kSqrt2 * v * (m > 0 ? std::cos(am * p) : std::sin(am * p));
}

double sh_reconstruct(const ShCoefficients& f, const Vec3& d) {
  thread_local std::vector<double> y;
  y.resize(sh_count(f.band_limit));
  sh_eval(d, f.band_limit, y.data());
  double sum = 0;
  for (std::size_t i = 0; i < y.size(); ++i) sum += f.c[i] * y[i];
  return sum;
}

ShCoefficients sh_project_function(const std::function<double(const Vec3&)>& f, int band_limit) {
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  const int L = band_limit;
  // L+1 Gauss–Legendre rings integrate polynomials of degree 2L+1 in cos t exactly, and 2L+2
  // uniform samples integrate trig polynomials of degree 2L+1 in p exactly: f Y_lm has degree
  // <= 2L in both (Pbar_l^m Pbar_l'^m is a polynomial in cos t for equal m).
  const int nt = L + 1, np = 2 * L + 2;
  const GaussLegendre rule(nt);
  const std::vector<double>& gx = rule.x;
  const std::vector<double>& gw = rule.w;

  RingSpectra rings;
  rings.resize_rings(static_cast<std::size_t>(nt));
  for (std::size_t r = 0; r < static_cast<std::size_t>(nt); ++r) {
    rings.x[r] = gx[r];
    rings.s[r] = std::sqrt(std::max(0.0, (1 - gx[r]) * (1 + gx[r])));
    rings.mcut[r] = L;
  }
  rings.allocate_spectra();

  // f is called from this thread only (callers' callables need not be thread-safe).
  const RealFft1d fft(np);
  FftBuffers buf;
  buf.reserve(np);
  std::vector<double> cp(static_cast<std::size_t>(np)), sp(static_cast<std::size_t>(np));
  for (int k = 0; k < np; ++k) {
    cp[static_cast<std::size_t>(k)] = std::cos(2 * kPi * k / np);
    sp[static_cast<std::size_t>(k)] = std::sin(2 * kPi * k / np);
  }
  for (std::size_t r = 0; r < static_cast<std::size_t>(nt); ++r) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(np); ++k)
      buf.in[k] = f({rings.s[r] * cp[k], rings.s[r] * sp[k], rings.x[r]});
    fft.forward(buf.in.data(), buf.out.data());
    const double scale = gw[r] * 2 * kPi / np;
    for (int m = 0; m <= L; ++m) {
      rings.re[rings.offset[r] + static_cast<std::size_t>(m)] = scale * buf.out[static_cast<std::size_t>(m)].real();
      rings.im[rings.offset[r] + static_cast<std::size_t>(m)] = scale * buf.out[static_cast<std::size_t>(m)].imag();
    }
  }
  return legendre_sum(rings, L);
}

ShCoefficients sh_project_points_exact(const std::vector<Vec3>& dirs, const std::vector<double>& weights,
                                       int band_limit) {
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  INKMAT_CHECK(dirs.size() == weights.size(), dirs.size() << " directions but " << weights.size() << " weights");
  const std::size_t count = sh_count(band_limit), n = dirs.size();
  ShCoefficients out(band_limit);
  // Fixed chunks of points, summed into per-chunk accumulators and added in chunk order, a
  // round of 16 chunks at a time (bounded memory); independent of the thread count.
  constexpr std::size_t kChunk = 256, kRound = 16;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<double>> acc(kRound);
  for (std::size_t c0 = 0; c0 < chunks; c0 += kRound) {
    const std::size_t cn = std::min(kRound, chunks - c0);
    parallel_for(cn, 1, [&](std::size_t b, std::size_t e, int) {
      std::vector<double> y(count);
      for (std::size_t c = b; c < e; ++c) {
        auto& a = acc[c];
        a.assign(count, 0.0);
        const std::size_t i1 = std::min(n, (c0 + c + 1) * kChunk);
        for (std::size_t i = (c0 + c) * kChunk; i < i1; ++i) {
          sh_eval(dirs[i], band_limit, y.data());
          const double w = weights[i];
          for (std::size_t j = 0; j < count; ++j) a[j] += w * y[j];
        }
      }
    });
    for (std::size_t c = 0; c < cn; ++c)
      for (std::size_t j = 0; j < count; ++j) out.c[j] += acc[c][j];
  }
  return out;
}

// The fast projection (see the header):
//  1. rings sit at t_j = j pi/J (j = 0..J, the poles included); a point with t in bucket k
//     (t_k <= t < t_k+1) is splatted onto rings k-1..k+2 with cubic Lagrange weights. A node
//     beyond a pole (t < 0 or t > pi) is the ring on the other side of it, half a turn away in
//     p: Y(-t, p) = Y(t, p + pi). A point at a pole lands on the pole ring with weight 1: exact.
//  2. the points are sorted by bucket (a stable counting sort over fixed chunks of points) into
//     8-byte records: the fraction in the bucket and the azimuth, both in 32-bit fixed point
//     (2e-10 of a ring step, 1.5e-9 rad: far below the splat's error). Records are small on
//     purpose: fresh memory (page faults) costs more than the arithmetic of the sort.
//  3. each touched ring finds mcut (its last column that matters) and its number of samples in
//     p, M ~ 2 pi mcut / kSampleStep (M even: half a turn is M/2 samples);
//  4. the rings are cut into segments (contiguous, by a budget of samples and points fixed by
//     the data alone); a segment runs once through the buckets around it and splats each point
//     on its four rings (cubic in p again), then Fourier-transforms its rings. Every ring sums
//     its points in sorted order, whichever thread runs its segment: the result does not depend
//     on the thread count.
//  5. legendre_sum.
ShCoefficients sh_project_points(const std::vector<Vec3>& dirs, const std::vector<double>& weights, int band_limit) {
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  INKMAT_CHECK(dirs.size() == weights.size(), dirs.size() << " directions but " << weights.size() << " weights");
  const int L = band_limit;
  const std::size_t n = dirs.size();
  if (n == 0) return ShCoefficients(L);
  INKMAT_CHECK(n < (std::size_t{1} << 32), "the fast projection takes fewer than 2^32 points, got " << n);
  const int J = std::max(4, static_cast<int>(std::ceil(kPi * L / kRingStep)));
  const double inv_dt = J / kPi;
  const TableAtan2& atan2_ = table_atan2();
  auto bucket_of = [&atan2_, inv_dt, J](const Vec3& d, double& frac) {
    const double u = atan2_(std::sqrt(d.x * d.x + d.y * d.y), d.z) * inv_dt;  // t in [0, pi], in ring steps
    const int k = std::clamp(static_cast<int>(u), 0, J - 1);
    frac = std::clamp(u - k, 0.0, 1.0);  // 1 only at the south pole
    return k;
  };

  // 2a. Counts per (chunk, bucket); are all weights equal (a normal map: no weight array)?
  constexpr std::size_t kPointChunk = 65536;
  const std::size_t point_chunks = (n + kPointChunk - 1) / kPointChunk;
  std::vector<std::vector<std::uint32_t>> chunk_pos(point_chunks);
  std::vector<char> chunk_uniform(point_chunks, 1);
  parallel_for(point_chunks, 1, [&](std::size_t cb, std::size_t ce, int) {
    const Vec3* D = dirs.data();
    const double* W = weights.data();
    for (std::size_t c = cb; c < ce; ++c) {
      std::vector<std::uint32_t> counts(static_cast<std::size_t>(J), 0);
      bool same = true;
      const std::size_t i1 = std::min(n, (c + 1) * kPointChunk);
      for (std::size_t i = c * kPointChunk; i < i1; ++i) {
        const Vec3 d = D[i];
        INKMAT_CHECK(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z) && (d.x != 0 || d.y != 0 || d.z != 0),
                     "spherical harmonics need nonzero finite directions, got (" << d.x << ", " << d.y << ", " << d.z << ")");
        double f;
        ++counts[static_cast<std::size_t>(bucket_of(d, f))];
        same = same && W[i] == W[0];
      }
      chunk_uniform[c] = same;
      chunk_pos[c] = std::move(counts);
    }
  });
  const bool uniform = std::all_of(chunk_uniform.begin(), chunk_uniform.end(), [](char u) { return u != 0; });
  // Bucket starts; each chunk's count becomes its first write position in the bucket.
  std::vector<std::size_t> start(static_cast<std::size_t>(J) + 1, 0);
  {
    std::size_t pos = 0;
    for (std::size_t k = 0; k < static_cast<std::size_t>(J); ++k) {
      start[k] = pos;
      for (std::size_t c = 0; c < point_chunks; ++c) {
        const std::uint32_t cnt = chunk_pos[c][k];
        chunk_pos[c][k] = static_cast<std::uint32_t>(pos - start[k]);
        pos += cnt;
      }
    }
    start[static_cast<std::size_t>(J)] = pos;
  }

  // 2b. The sorted records.
  struct Record {
    std::uint32_t frac;     // fraction in the bucket x (2^32 - 1)
    std::uint32_t azimuth;  // p in turns x 2^32
  };
  std::vector<Record> rec(n);
  std::vector<double> sorted_w(uniform ? 0 : n);
  parallel_for(point_chunks, 1, [&](std::size_t cb, std::size_t ce, int) {
    std::vector<std::size_t> dest(static_cast<std::size_t>(J));
    const Vec3* D = dirs.data();
    Record* out = rec.data();
    for (std::size_t c = cb; c < ce; ++c) {
      for (std::size_t k = 0; k < static_cast<std::size_t>(J); ++k) dest[k] = start[k] + chunk_pos[c][k];
      const std::size_t i1 = std::min(n, (c + 1) * kPointChunk);
      for (std::size_t i = c * kPointChunk; i < i1; ++i) {
        const Vec3 d = D[i];
        double f;
        const std::size_t j = dest[static_cast<std::size_t>(bucket_of(d, f))]++;
        double turns = atan2_(d.y, d.x) * (1 / (2 * kPi));
        turns = turns < 0 ? turns + 1 : turns;
        out[j].frac = static_cast<std::uint32_t>(f * 4294967295.0 + 0.5);
        // turns in [0, 1]; 1 (by rounding) wraps to 0 in the conversion to 32 bits
        out[j].azimuth = static_cast<std::uint32_t>(static_cast<std::uint64_t>(turns * 4294967296.0 + 0.5));
        if (!uniform) sorted_w[j] = weights[i];
      }
    }
  });
  std::vector<std::vector<std::uint32_t>>().swap(chunk_pos);

  // 3. Rings touched by some bucket (ring j takes buckets j-2..j+1): geometry, mcut, samples.
  auto bucket_size = [&](int k) { return start[static_cast<std::size_t>(k) + 1] - start[static_cast<std::size_t>(k)]; };
  std::vector<int> ring_index, slot_of(static_cast<std::size_t>(J) + 1, -1);
  for (int j = 0; j <= J; ++j) {
    bool touched = false;
    for (int k = std::max(0, j - 2); k <= std::min(J - 1, j + 1) && !touched; ++k) touched = bucket_size(k) > 0;
    if (!touched) continue;
    slot_of[static_cast<std::size_t>(j)] = static_cast<int>(ring_index.size());
    ring_index.push_back(j);
  }
  const std::size_t R = ring_index.size();
  const auto table_ptr = legendre_table(L);
  RingSpectra rings;
  rings.resize_rings(R);
  std::vector<int> fft_n(R, 0);
  parallel_for(R, 8, [&](std::size_t b, std::size_t e, int) {
    std::vector<double> scratch(static_cast<std::size_t>(L) + 1);
    for (std::size_t r = b; r < e; ++r) {
      const int j = ring_index[r];
      rings.x[r] = j == 0 ? 1.0 : (j == J ? -1.0 : std::cos(j * kPi / J));
      rings.s[r] = (j == 0 || j == J) ? 0.0 : std::sin(j * kPi / J);
      rings.mcut[r] = column_cutoff(*table_ptr, L, rings.x[r], rings.s[r], scratch);
      const int mc = rings.mcut[r];
      fft_n[r] = mc == 0 ? 0 : fft_size(std::max({8, 2 * mc + 2, static_cast<int>(std::ceil(2 * kPi * mc / kSampleStep))}));
    }
  });
  rings.allocate_spectra();

  int max_fft = 0;
  std::vector<RealFft1d> ring_fft;  // one per distinct size (few: see fft_size)
  std::vector<std::size_t> ring_plan(R, 0);
  for (std::size_t r = 0; r < R; ++r)
    if (fft_n[r] > 0) {
      std::size_t i = 0;
      while (i < ring_fft.size() && ring_fft[i].size() != fft_n[r]) ++i;
      if (i == ring_fft.size()) ring_fft.emplace_back(fft_n[r]);
      ring_plan[r] = i;
      max_fft = std::max(max_fft, fft_n[r]);
    }

  // 4. Segments: at most ~1/8 of the points and 2^18 samples (2 MB of grid) each.
  // Ring r's samples k = 0..M-1 live at grid[base_r + 1 + k]; a stencil starting at k0 in
  // [0, M) covers grid[base_r + k0 .. base_r + k0 + 3], and the spill-over wraps around
  // afterwards. A ring that needs m = 0 only (M = 0) keeps its total weight in grid[base_r].
  std::vector<std::size_t> seg_start{0};
  {
    constexpr std::size_t kMaxSamples = std::size_t{1} << 18;
    const std::size_t max_points = n / 8 + 1;
    std::size_t samples = 0, points = 0;
    for (std::size_t r = 0; r < R; ++r) {
      const std::size_t s_r = fft_n[r] == 0 ? 1 : static_cast<std::size_t>(fft_n[r]) + 3;
      const std::size_t p_r = bucket_size(std::min(ring_index[r], J - 1));
      if (r > seg_start.back() && (samples + s_r > kMaxSamples || points + p_r > max_points)) {
        seg_start.push_back(r);
        samples = points = 0;
      }
      samples += s_r;
      points += p_r;
    }
    seg_start.push_back(R);
  }
  // Per-thread scratch only: each segment writes its own rings.
  const int threads = thread_slot_count();
  std::vector<FftBuffers> buffers(static_cast<std::size_t>(threads));
  std::vector<std::vector<double>> grids(static_cast<std::size_t>(threads));
  std::vector<std::vector<std::size_t>> bases(static_cast<std::size_t>(threads));
  parallel_for(seg_start.size() - 1, 1, [&](std::size_t sb, std::size_t se, int thread) {
    FftBuffers& buf = buffers[static_cast<std::size_t>(thread)];
    std::vector<double>& grid = grids[static_cast<std::size_t>(thread)];
    std::vector<std::size_t>& base = bases[static_cast<std::size_t>(thread)];
    buf.reserve(max_fft);
    for (std::size_t seg = sb; seg < se; ++seg) {
      const std::size_t r0 = seg_start[seg], r1 = seg_start[seg + 1];
      const int ja = ring_index[r0], jb = ring_index[r1 - 1];
      base.assign(r1 - r0 + 1, 0);
      for (std::size_t r = r0; r < r1; ++r)
        base[r - r0 + 1] = base[r - r0] + (fft_n[r] == 0 ? 1 : static_cast<std::size_t>(fft_n[r]) + 3);
      grid.assign(base.back(), 0.0);
      // The four nodes of bucket k: slot in this segment (or -1), samples, half a turn or not.
      for (int k = std::max(0, ja - 2); k <= std::min(J - 1, jb + 1); ++k) {
        const std::size_t i0 = start[static_cast<std::size_t>(k)], i1 = start[static_cast<std::size_t>(k) + 1];
        if (i0 == i1) continue;  // (the rings of an empty bucket may be untouched)
        std::array<int, 4> slot{};
        std::array<double, 4> to_u{}, half{};
        std::array<int, 4> M{};
        for (int node = 0; node < 4; ++node) {
          int j = k - 1 + node;
          bool mirrored = false;
          if (j < 0) j = -j, mirrored = true;
          else if (j > J) j = 2 * J - j, mirrored = true;
          const std::size_t ni = static_cast<std::size_t>(node);
          slot[ni] = -1;
          if (j < ja || j > jb) continue;
          const std::size_t r = static_cast<std::size_t>(slot_of[static_cast<std::size_t>(j)]);
          slot[ni] = static_cast<int>(r - r0);
          M[ni] = fft_n[r];
          to_u[ni] = M[ni] * (1 / 4294967296.0);  // exact: M < 2^21, azimuth < 2^32
          half[ni] = mirrored ? M[ni] / 2 : 0;
        }
        for (std::size_t i = i0; i < i1; ++i) {
          const Record q = rec[i];
          const double w = uniform ? 1.0 : sorted_w[i];
          const std::array<double, 4> wt = cubic_weights(q.frac * (1 / 4294967295.0));
          // Sample weights, recomputed only when a node's ring has another M or side.
          double last_to_u = -1, last_half = -1;
          int k0 = 0;
          std::array<double, 4> wp{};
          for (std::size_t node = 0; node < 4; ++node) {
            if (slot[node] < 0 || wt[node] == 0) continue;
            const double v = w * wt[node];
            double* g = grid.data() + base[static_cast<std::size_t>(slot[node])];
            if (M[node] == 0) {
              g[0] += v;
              continue;
            }
            if (to_u[node] != last_to_u || half[node] != last_half) {
              double u = q.azimuth * to_u[node] + half[node];
              u = u >= M[node] ? u - M[node] : u;
              k0 = static_cast<int>(u);
              wp = cubic_weights(u - k0);
              last_to_u = to_u[node];
              last_half = half[node];
            }
            g += k0;
            g[0] += v * wp[0];
            g[1] += v * wp[1];
            g[2] += v * wp[2];
            g[3] += v * wp[3];
          }
        }
      }
      const double scale = uniform ? weights[0] : 1.0;
      for (std::size_t r = r0; r < r1; ++r) {
        double* g = grid.data() + base[r - r0];
        const std::size_t off = rings.offset[r];
        const int Mr = fft_n[r];
        if (Mr == 0) {
          rings.re[off] = scale * g[0];
          rings.im[off] = 0;
          continue;
        }
        g[Mr] += g[0];  // sample -1 is sample M-1
        g[1] += g[Mr + 1];
        g[2] += g[Mr + 2];
        std::copy(g + 1, g + 1 + Mr, buf.in.data());
        ring_fft[ring_plan[r]].forward(buf.in.data(), buf.out.data());
        for (int m = 0; m <= rings.mcut[r]; ++m) {
          rings.re[off + static_cast<std::size_t>(m)] = scale * buf.out[static_cast<std::size_t>(m)].real();
          rings.im[off + static_cast<std::size_t>(m)] = scale * buf.out[static_cast<std::size_t>(m)].imag();
        }
      }
    }
  });
  return legendre_sum(rings, L);
}

// ---------------------------------------------------------------------------------------------

std::vector<double> zonal_coefficients_cosine_power(double n, int band_limit) {
  INKMAT_CHECK(std::isfinite(n) && n >= 0, "cosine power exponent must be finite and >= 0, got " << n);
  INKMAT_CHECK(band_limit >= 0, "negative band limit " << band_limit);
  // rho_l = sqrt((2l+1)/(4 pi)) (n+1) I_l, carried as J_l = (n+1) I_l: J_0 = 1, J_1 = (n+1)/(n+2).
  std::vector<double> rho(static_cast<std::size_t>(band_limit) + 1);
  double j2 = 1, j1 = (n + 1) / (n + 2);
  for (int l = 0; l <= band_limit; ++l) {
    double jl;
    if (l == 0) jl = j2;
    else if (l == 1) jl = j1;
    else {
      jl = j2 * (n - l + 2) / (n + l + 1);
      j2 = j1;
      j1 = jl;
    }
    rho[static_cast<std::size_t>(l)] = std::sqrt((2.0 * l + 1) / (4 * kPi)) * jl;
  }
  return rho;
}

ShCoefficients sh_convolve_zonal(const ShCoefficients& p, const std::vector<double>& zonal) {
  INKMAT_CHECK(zonal.size() >= static_cast<std::size_t>(p.band_limit) + 1,
               "zonal kernel has " << zonal.size() << " bands, the function " << p.band_limit + 1);
  ShCoefficients out(p.band_limit);
  for (int l = 0; l <= p.band_limit; ++l) {
    const double k = std::sqrt(4 * kPi / (2.0 * l + 1)) * zonal[static_cast<std::size_t>(l)];
    for (int m = -l; m <= l; ++m) out.at(l, m) = k * p.at(l, m);
  }
  return out;
}

std::vector<double> sh_band_energies(const ShCoefficients& f) {
  std::vector<double> e(static_cast<std::size_t>(f.band_limit) + 1, 0.0);
  for (int l = 0; l <= f.band_limit; ++l) {
    double s = 0;
    for (int m = -l; m <= l; ++m) s += f.at(l, m) * f.at(l, m);
    e[static_cast<std::size_t>(l)] = s;
  }
  return e;
}

double sh_energy_cutoff(const std::vector<double>& band_energies, double fraction) {
  INKMAT_CHECK(fraction > 0 && fraction <= 1, "energy fraction must be in (0, 1], got " << fraction);
  double total = 0;
  for (double e : band_energies) {
    INKMAT_CHECK(e >= 0 && std::isfinite(e), "band energies must be finite and >= 0, got " << e);
    total += e;
  }
  if (!(total > 0)) return 0;
  const double target = fraction * total;
  double cumulative = 0;
  for (std::size_t l = 0; l < band_energies.size(); ++l) {
    const double previous = cumulative;
    cumulative += band_energies[l];
    if (cumulative >= target) {
      if (l == 0) return 0;
      // Linear between (l-1, previous) and (l, cumulative); band_energies[l] > 0 here.
      return static_cast<double>(l - 1) + (target - previous) / band_energies[l];
    }
  }
  return static_cast<double>(band_energies.size() - 1);  // not reached: the last sum is the total
}

}  // namespace inkmat
