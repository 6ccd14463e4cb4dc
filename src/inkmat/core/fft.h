#pragma once
// The one FFT of inkmat, over FFTW (which only core/fft.cpp includes).
//
//  * Transforms are unnormalised with FFTW's sign: X[k] = sum_j x[j] e^{-2 pi i j k / n}, so a
//    forward then inverse transform returns the input times the number of points.
//  * Plans come from one process-wide cache keyed by (kind, size), made with FFTW_ESTIMATE
//    (milliseconds, never touching the data, deterministic: the same size always gives the
//    same plan, hence the same bits) under one mutex, since FFTW's planner is not thread-safe
//    across the whole process. Plans live until exit; inkmat uses a handful of sizes.
//  * Execution is on the caller's buffers (FFTW's new-array interface), which is thread-safe:
//    several threads may run one plan at once, each on its own buffers. The buffers must have
//    the alignment the plans were made for: take them from FftBuffer (fftw_malloc).
//  * Complex values are std::complex<double>, layout-compatible with fftw_complex.
#include <complex>
#include <cstddef>
#include <utility>

struct fftw_plan_s;  // FFTW's plan type (fftw_plan is a pointer to it)

namespace inkmat {

using Complex = std::complex<double>;

namespace fft_detail {
void* aligned_alloc_bytes(std::size_t bytes);  // fftw_malloc; throws on failure
void aligned_free(void* p);                    // fftw_free
}  // namespace fft_detail

/// `size` values of T (double or Complex) from fftw_malloc, freed on destruction; contents
/// are uninitialised.
template <class T>
class FftBuffer {
 public:
  FftBuffer() = default;
  explicit FftBuffer(std::size_t size)
      : data_(static_cast<T*>(fft_detail::aligned_alloc_bytes(size * sizeof(T)))), size_(size) {}
  ~FftBuffer() { fft_detail::aligned_free(data_); }
  FftBuffer(FftBuffer&& o) noexcept : data_(o.data_), size_(o.size_) { o.data_ = nullptr, o.size_ = 0; }
  FftBuffer& operator=(FftBuffer&& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
    return *this;
  }
  FftBuffer(const FftBuffer&) = delete;
  FftBuffer& operator=(const FftBuffer&) = delete;

  T* data() const { return data_; }
  std::size_t size() const { return size_; }
  T& operator[](std::size_t i) const { return data_[i]; }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// 1-D real-to-complex transform of n points, out of place: n doubles in, n/2 + 1 complex
/// values (the non-negative frequencies) out. The input is preserved.
class RealFft1d {
 public:
  explicit RealFft1d(int n);
  int size() const { return n_; }
  int spectrum_size() const { return n_ / 2 + 1; }
  /// `in` holds n values, `out` n/2 + 1; both from FftBuffer.
  void forward(const double* in, Complex* out) const;

 private:
  int n_;
  fftw_plan_s* plan_;
};

/// 2-D real<->complex transforms of an h x w (rows x columns) array, row-major.
///
/// In place (one buffer per transform, which halves the memory and first-touch page faults of
/// out-of-place transforms): a buffer holds the half spectrum, h x (w/2 + 1) complex values,
/// or the real array with rows padded to 2 (w/2 + 1) doubles (FFTW's in-place layout; see
/// real_row). Out of place (forward only): an unpadded h x w real array in, the half spectrum
/// out.
class RealFft2d {
 public:
  RealFft2d(int width, int height);
  int width() const { return w_; }
  int height() const { return h_; }
  int half_width() const { return w_ / 2 + 1; }
  std::size_t spectrum_size() const { return static_cast<std::size_t>(h_) * static_cast<std::size_t>(half_width()); }

  /// One in-place buffer.
  FftBuffer<Complex> buffer() const { return FftBuffer<Complex>(spectrum_size()); }
  /// `count` in-place buffers in one allocation (buffer_in(b, i) is the i-th): slots start on
  /// 64-byte boundaries, so each keeps fftw_malloc's alignment.
  FftBuffer<Complex> buffers(int count) const { return FftBuffer<Complex>(slot() * static_cast<std::size_t>(count)); }
  Complex* buffer_in(const FftBuffer<Complex>& b, int i) const { return b.data() + slot() * static_cast<std::size_t>(i); }
  /// Row y of the real array in in-place buffer b (w values, then padding).
  static double* real(Complex* b) { return reinterpret_cast<double*>(b); }
  double* real_row(Complex* b, int y) const {
    return real(b) + static_cast<std::size_t>(y) * 2 * static_cast<std::size_t>(half_width());
  }
  const double* real_row(const Complex* b, int y) const { return real_row(const_cast<Complex*>(b), y); }

  /// In place: the real array of b -> its half spectrum.
  void forward(Complex* b) const;
  /// In place: a half spectrum -> the real array of b (times w h).
  void inverse(Complex* b) const;
  /// Out of place: `in` (h x w doubles, unpadded, preserved) -> `out` (the half spectrum).
  void forward(const double* in, Complex* out) const;

 private:
  std::size_t slot() const { return (spectrum_size() + 3) / 4 * 4; }  // 4 complex = 64 bytes
  int w_, h_;
  fftw_plan_s* forward_in_place_;
  fftw_plan_s* inverse_in_place_;
};

}  // namespace inkmat
