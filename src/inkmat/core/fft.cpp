#include <inkmat/core/fft.h>

#include <map>
#include <mutex>
#include <new>
#include <tuple>

#include <fftw3.h>

#include <inkmat/core/error.h>

namespace inkmat {

namespace fft_detail {

void* aligned_alloc_bytes(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  void* p = fftw_malloc(bytes);
  if (!p) throw std::bad_alloc();
  return p;
}

void aligned_free(void* p) { fftw_free(p); }

}  // namespace fft_detail

namespace {

static_assert(sizeof(Complex) == sizeof(fftw_complex), "std::complex<double> must be layout-compatible with fftw_complex");

fftw_complex* as_fftw(Complex* p) { return reinterpret_cast<fftw_complex*>(p); }

enum class Kind { r2c_1d, r2c_2d_in_place, c2r_2d_in_place, r2c_2d_out_of_place };

// The process-wide plan cache. One mutex serialises all planning (FFTW's planner is not
// thread-safe, whatever the plan); execution needs no lock.
class PlanCache {
 public:
  static PlanCache& instance() {
    static PlanCache cache;
    return cache;
  }
  PlanCache(const PlanCache&) = delete;
  PlanCache& operator=(const PlanCache&) = delete;
  ~PlanCache() {
    for (auto& [key, plan] : plans_) fftw_destroy_plan(plan);
  }

  // Plans are made on scratch buffers from fftw_malloc, so their alignment is the one
  // FftBuffer gives; FFTW_ESTIMATE never reads or writes them.
  fftw_plan get(Kind kind, int n0, int n1 = 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_tuple(kind, n0, n1);
    if (auto it = plans_.find(key); it != plans_.end()) return it->second;
    fftw_plan plan = nullptr;
    const auto n0s = static_cast<std::size_t>(n0), n1s = static_cast<std::size_t>(n1);
    switch (kind) {
      case Kind::r2c_1d: {
        FftBuffer<double> in(n0s);
        FftBuffer<Complex> out(n0s / 2 + 1);
        plan = fftw_plan_dft_r2c_1d(n0, in.data(), as_fftw(out.data()), FFTW_ESTIMATE);
        break;
      }
      case Kind::r2c_2d_in_place:
      case Kind::c2r_2d_in_place: {
        // n0 = height (rows), n1 = width.
        FftBuffer<Complex> b(n0s * (n1s / 2 + 1));
        double* real = reinterpret_cast<double*>(b.data());
        plan = kind == Kind::r2c_2d_in_place ? fftw_plan_dft_r2c_2d(n0, n1, real, as_fftw(b.data()), FFTW_ESTIMATE)
                                             : fftw_plan_dft_c2r_2d(n0, n1, as_fftw(b.data()), real, FFTW_ESTIMATE);
        break;
      }
      case Kind::r2c_2d_out_of_place: {
        FftBuffer<double> in(n0s * n1s);
        FftBuffer<Complex> out(n0s * (n1s / 2 + 1));
        plan = fftw_plan_dft_r2c_2d(n0, n1, in.data(), as_fftw(out.data()), FFTW_ESTIMATE);
        break;
      }
    }
    INKMAT_CHECK(plan != nullptr || n1 > 0, "FFTW could not plan a 1-D transform of size " << n0);
    INKMAT_CHECK(plan != nullptr, "FFTW could not plan a 2-D transform of " << n1 << "x" << n0 << " (width x height)");
    plans_.emplace(key, plan);
    return plan;
  }

 private:
  PlanCache() = default;
  std::mutex mutex_;
  std::map<std::tuple<Kind, int, int>, fftw_plan> plans_;
};

}  // namespace

RealFft1d::RealFft1d(int n) : n_(n) {
  INKMAT_CHECK(n > 0, "FFT size must be positive, got " << n);
  plan_ = PlanCache::instance().get(Kind::r2c_1d, n);
}

void RealFft1d::forward(const double* in, Complex* out) const {
  // An out-of-place r2c plan preserves its input (FFTW's default for r2c).
  fftw_execute_dft_r2c(plan_, const_cast<double*>(in), as_fftw(out));
}

RealFft2d::RealFft2d(int width, int height) : w_(width), h_(height) {
  INKMAT_CHECK(width > 0 && height > 0, "FFT size must be positive, got " << width << "x" << height);
  forward_in_place_ = PlanCache::instance().get(Kind::r2c_2d_in_place, height, width);
  inverse_in_place_ = PlanCache::instance().get(Kind::c2r_2d_in_place, height, width);
}

void RealFft2d::forward(Complex* b) const { fftw_execute_dft_r2c(forward_in_place_, real(b), as_fftw(b)); }

void RealFft2d::inverse(Complex* b) const { fftw_execute_dft_c2r(inverse_in_place_, as_fftw(b), real(b)); }

void RealFft2d::forward(const double* in, Complex* out) const {
  // Looked up per call (the cache's lock, then a map search: nothing next to a 2-D transform),
  // so that in-place users never plan it.
  const fftw_plan plan = PlanCache::instance().get(Kind::r2c_2d_out_of_place, h_, w_);
  fftw_execute_dft_r2c(plan, const_cast<double*>(in), as_fftw(out));
}

}  // namespace inkmat
