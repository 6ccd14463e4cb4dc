// core/fft.h: the one FFTW wrapper (spectra of sinusoids, round trips, plans shared by threads).
#include <cmath>
#include <complex>
#include <cstddef>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/fft.h>
#include <inkmat/core/vec.h>

namespace inkmat {
namespace {

TEST(Fft, SinusoidHasItsEnergyInOneBin1d) {
  const int n = 60, k0 = 7;
  const RealFft1d fft(n);
  FftBuffer<double> in(n);
  FftBuffer<Complex> out(static_cast<std::size_t>(fft.spectrum_size()));
  for (int j = 0; j < n; ++j) in[static_cast<std::size_t>(j)] = 3.0 * std::cos(2 * kPi * k0 * j / n + 0.4);
  const std::vector<double> kept(in.data(), in.data() + n);
  fft.forward(in.data(), out.data());
  // 3 cos(2 pi k0 j / n + phi) -> (3 n / 2) e^{i phi} at k0, nothing elsewhere.
  EXPECT_NEAR(std::abs(out[k0]), 1.5 * n, 1e-9);
  EXPECT_NEAR(std::arg(out[k0]), 0.4, 1e-12);
  for (int k = 0; k < fft.spectrum_size(); ++k) {
    if (k == k0) continue;
    EXPECT_LT(std::abs(out[static_cast<std::size_t>(k)]), 1e-9) << "bin " << k;
  }
  for (int j = 0; j < n; ++j) EXPECT_EQ(in[static_cast<std::size_t>(j)], kept[static_cast<std::size_t>(j)]) << "input kept";
}

TEST(Fft, SinusoidHasItsEnergyInOneBin2d) {
  const int w = 40, h = 24, kx = 3, ky = 5;  // h - ky would be the conjugate's row (kx = 0 only)
  const RealFft2d fft(w, h);
  const FftBuffer<Complex> b = fft.buffer();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) fft.real_row(b.data(), y)[x] = std::cos(2 * kPi * (static_cast<double>(kx * x) / w + static_cast<double>(ky * y) / h));
  fft.forward(b.data());
  double total = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < fft.half_width(); ++x) {
      const Complex z = b[static_cast<std::size_t>(y * fft.half_width() + x)];
      if (x == kx && y == ky) {
        EXPECT_NEAR(z.real(), 0.5 * w * h, 1e-9);
        EXPECT_NEAR(z.imag(), 0.0, 1e-9);
      } else {
        total += std::norm(z);
      }
    }
  EXPECT_LT(total, 1e-18 * w * h * w * h) << "energy outside bin (" << kx << ", " << ky << ")";
}

// In place with an odd width (rows padded to 2 (w/2 + 1) doubles) and out of place, which must
// agree with each other.
TEST(Fft, ForwardThenInverseReturnsTheInputTimesN) {
  const int w = 37, h = 20;
  const RealFft2d fft(w, h);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  FftBuffer<double> flat(static_cast<std::size_t>(w) * h);
  const FftBuffer<Complex> b = fft.buffer();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) fft.real_row(b.data(), y)[x] = flat[static_cast<std::size_t>(y * w + x)] = u(rng);
  FftBuffer<Complex> out(fft.spectrum_size());
  fft.forward(flat.data(), out.data());
  fft.forward(b.data());
  for (std::size_t i = 0; i < fft.spectrum_size(); ++i) EXPECT_NEAR(std::abs(out[i] - b[i]), 0.0, 1e-12) << "bin " << i;
  fft.inverse(b.data());
  const double n = static_cast<double>(w) * h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      EXPECT_NEAR(fft.real_row(b.data(), y)[x], n * flat[static_cast<std::size_t>(y * w + x)], 1e-11) << x << "," << y;
}

TEST(Fft, OnePlanFromTwoThreadsGivesIdenticalResults) {
  const int w = 64, h = 48, n1 = 90;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> image(static_cast<std::size_t>(w) * h), signal(n1);
  for (double& v : image) v = u(rng);
  for (double& v : signal) v = u(rng);
  // One thread's run: each transform 50 times, keeping the last spectra.
  auto run = [&](std::vector<Complex>& spec2d, std::vector<Complex>& spec1d) {
    const RealFft2d fft(w, h);  // the same cached plans in every thread
    const RealFft1d fft1(n1);
    const FftBuffer<Complex> b = fft.buffer();
    FftBuffer<double> in(n1);
    FftBuffer<Complex> out(static_cast<std::size_t>(fft1.spectrum_size()));
    for (int rep = 0; rep < 50; ++rep) {
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) fft.real_row(b.data(), y)[x] = image[static_cast<std::size_t>(y * w + x)];
      fft.forward(b.data());
      std::copy(signal.begin(), signal.end(), in.data());
      fft1.forward(in.data(), out.data());
    }
    spec2d.assign(b.data(), b.data() + fft.spectrum_size());
    spec1d.assign(out.data(), out.data() + out.size());
  };
  std::vector<Complex> ref2, ref1, a2, a1, b2, b1;
  run(ref2, ref1);
  std::thread ta([&] { run(a2, a1); });
  std::thread tb([&] { run(b2, b1); });
  ta.join();
  tb.join();
  EXPECT_EQ(a2, ref2);
  EXPECT_EQ(b2, ref2);
  EXPECT_EQ(a1, ref1);
  EXPECT_EQ(b1, ref1);
}

TEST(Fft, ANonPositiveSizeIsRefused) {
  EXPECT_ANY_THROW(RealFft1d(0));
  EXPECT_ANY_THROW(RealFft2d(16, -1));
}

}  // namespace
}  // namespace inkmat
