// Quality measures of drawings: MAE/SSIM/ink ratio on blurred coverage (core/raster.h,
// core/blur.h), nearest-neighbour statistics (grid-accelerated) and the radially averaged power spectrum of a
// point set (triangular-shaped-cloud splat on a 2x grid + FFT, deconvolved).
#include <inkmat/reports/quality.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/blur.h>
#include <inkmat/core/fft.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

ToneFidelity tone_fidelity(const Image& drawn, const Image& target, double sigma_px, const Image& mask) {
  ToneFidelity r;
  if (drawn.empty() || drawn.width() != target.width() || drawn.height() != target.height()) return r;
  const int w = drawn.width(), h = drawn.height();
  const Image bd = gaussian_blur(drawn, sigma_px), bt = gaussian_blur(target, sigma_px);
  const bool use_mask = !mask.empty() && mask.width() == w && mask.height() == h;
  // SSIM statistics (Wang et al.'s 11x11 Gaussian window, sigma 1.5).
  auto win = [&](const cv::Mat& m) {
    cv::Mat o = m.clone();
    gaussian_blur_plane(o.ptr<float>(), o.cols, o.rows, 1.5, {.radius_px = 5});
    return o;
  };
  const cv::Mat X(h, w, CV_32F, const_cast<float*>(bd.plane(0))), Y(h, w, CV_32F, const_cast<float*>(bt.plane(0)));
  cv::Mat mx = win(X), my = win(Y), sxx = win(X.mul(X)), syy = win(Y.mul(Y)), sxy = win(X.mul(Y));
  const double C1 = 0.01 * 0.01, C2 = 0.03 * 0.03;
  double mae = 0, ssim = 0, ink_d = 0, ink_t = 0;
  std::size_t count = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (use_mask && !(mask.at(x, y) > 0.5f)) continue;
      ++count;
      mae += std::abs(static_cast<double>(bd.at(x, y)) - static_cast<double>(bt.at(x, y)));
      const double ux = static_cast<double>(mx.at<float>(y, x)), uy = static_cast<double>(my.at<float>(y, x));
      const double vx = std::max(0.0, static_cast<double>(sxx.at<float>(y, x)) - ux * ux);
      const double vy = std::max(0.0, static_cast<double>(syy.at<float>(y, x)) - uy * uy);
      const double cxy = static_cast<double>(sxy.at<float>(y, x)) - ux * uy;
      ssim += ((2 * ux * uy + C1) * (2 * cxy + C2)) / ((ux * ux + uy * uy + C1) * (vx + vy + C2));
      ink_d += static_cast<double>(drawn.at(x, y));
      ink_t += static_cast<double>(target.at(x, y));
    }
  }
  if (count == 0) return r;
  r.mae = mae / static_cast<double>(count);
  r.ssim = ssim / static_cast<double>(count);
  r.ink_ratio = ink_t > 0 ? ink_d / ink_t : (ink_d > 0 ? std::numeric_limits<double>::infinity() : 1.0);
  return r;
}

NeighbourStats nearest_neighbour_stats(const std::vector<Vec2>& points) {
  NeighbourStats s;
  const std::size_t n = points.size();
  if (n < 2) return s;
  double x0 = points[0].x, x1 = x0, y0 = points[0].y, y1 = y0;
  for (const Vec2& p : points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  const double area = std::max(1e-12, (x1 - x0) * (y1 - y0));
  const double cell = std::max(1e-9, std::sqrt(area / static_cast<double>(n)));
  const int gw = std::clamp(static_cast<int>((x1 - x0) / cell) + 1, 1, 4096), gh = std::clamp(static_cast<int>((y1 - y0) / cell) + 1, 1, 4096);
  const double cw = (x1 - x0) / gw + 1e-12, ch = (y1 - y0) / gh + 1e-12;
  auto cx_of = [&](double x) { return std::clamp(static_cast<int>((x - x0) / cw), 0, gw - 1); };
  auto cy_of = [&](double y) { return std::clamp(static_cast<int>((y - y0) / ch), 0, gh - 1); };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(gw) * gh + 1, 0), items(n);
  for (const Vec2& p : points) ++start[static_cast<std::size_t>(cy_of(p.y)) * gw + cx_of(p.x) + 1];
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) items[fill[static_cast<std::size_t>(cy_of(points[i].y)) * gw + cx_of(points[i].x)]++] = static_cast<std::uint32_t>(i);
  }
  std::vector<double> nn(n);
  const double cmin = std::min(cw, ch);
  parallel_for(n, 1024, [&](std::size_t i0, std::size_t i1, int) {
    for (std::size_t i = i0; i < i1; ++i) {
      const Vec2 p = points[i];
      const int px = cx_of(p.x), py = cy_of(p.y);
      double best = std::numeric_limits<double>::infinity();
      for (int r = 0;; ++r) {
        for (int gy = std::max(0, py - r); gy <= std::min(gh - 1, py + r); ++gy)
          for (int gx = std::max(0, px - r); gx <= std::min(gw - 1, px + r); ++gx) {
            if (std::max(std::abs(gx - px), std::abs(gy - py)) != r) continue;
            const std::size_t c = static_cast<std::size_t>(gy) * gw + gx;
            for (std::uint32_t k = start[c]; k < start[c + 1]; ++k) {
              if (items[k] == i) continue;
              const double dx = points[items[k]].x - p.x, dy = points[items[k]].y - p.y;
              best = std::min(best, dx * dx + dy * dy);
            }
          }
        const double reach = r * cmin;
        if (best <= reach * reach || r > std::max(gw, gh)) break;
      }
      nn[i] = std::sqrt(best);
    }
  });
  double sum = 0, sum2 = 0;
  for (double d : nn) sum += d;
  s.mean = sum / static_cast<double>(n);
  for (double d : nn) sum2 += (d - s.mean) * (d - s.mean);
  s.stddev = std::sqrt(sum2 / static_cast<double>(n));
  s.cv = s.mean > 0 ? s.stddev / s.mean : 0;
  return s;
}

std::vector<double> radial_power_spectrum(const std::vector<Vec2>& points, int width, int height) {
  const int L = std::max(width, height);
  if (width <= 0 || height <= 0) return {};
  const int bins = L / 2 + 1;
  std::vector<double> sum(static_cast<std::size_t>(bins), 0.0), cnt(static_cast<std::size_t>(bins), 0.0);
  const std::size_t n = points.size();
  if (n == 0) return sum;
  // Splat with the triangular-shaped cloud kernel (quadratic B-spline) on a grid of half-pixel cells.
  const int gx = 2 * width, gy = 2 * height;
  const int cxn = gx / 2 + 1;
  const RealFft2d fft(gx, gy);
  FftBuffer<double> in(static_cast<std::size_t>(gx) * gy);
  FftBuffer<Complex> outc(fft.spectrum_size());
  std::fill(in.data(), in.data() + in.size(), 0.0);
  for (const Vec2& p : points) {
    const double u = p.x * 2.0, v = p.y * 2.0;  // grid units, cell centres at integer + 0.5
    const int iu = static_cast<int>(std::floor(u)), iv = static_cast<int>(std::floor(v));
    const double fu = u - iu - 0.5, fv = v - iv - 0.5;  // offset from the nearest cell centre, [-0.5, 0.5)
    const double wu[3] = {0.5 * (0.5 - fu) * (0.5 - fu), 0.75 - fu * fu, 0.5 * (0.5 + fu) * (0.5 + fu)};
    const double wv[3] = {0.5 * (0.5 - fv) * (0.5 - fv), 0.75 - fv * fv, 0.5 * (0.5 + fv) * (0.5 + fv)};
    for (int a = 0; a < 3; ++a) {
      const int yy = ((iv - 1 + a) % gy + gy) % gy;
      for (int b = 0; b < 3; ++b) {
        const int xx = ((iu - 1 + b) % gx + gx) % gx;
        in[static_cast<std::size_t>(yy) * gx + xx] += wu[b] * wv[a];
      }
    }
  }
  fft.forward(in.data(), outc.data());
  auto sinc = [](double t) { return t == 0 ? 1.0 : std::sin(kPi * t) / (kPi * t); };
  const int kxmax = width / 2, kymax = height / 2;
  for (int ky = -kymax; ky <= kymax; ++ky) {
    const int row = (ky % gy + gy) % gy;
    const double dy = std::pow(sinc(static_cast<double>(ky) / gy), 3);
    for (int kx = 0; kx <= kxmax; ++kx) {
      if (kx == 0 && ky <= 0) continue;  // DC excluded; the half plane kx = 0, ky > 0 stands for both signs
      const double dx = std::pow(sinc(static_cast<double>(kx) / gx), 3);
      const Complex F = outc[static_cast<std::size_t>(row) * cxn + static_cast<std::size_t>(kx)];
      const double t = dx * dy;
      const double p = (F.real() * F.real() + F.imag() * F.imag()) / (t * t) / static_cast<double>(n);
      const double fr = std::hypot(static_cast<double>(kx) * L / width, static_cast<double>(ky) * L / height);
      const int bin = static_cast<int>(std::lround(fr));
      if (bin < bins) {
        sum[static_cast<std::size_t>(bin)] += p;
        cnt[static_cast<std::size_t>(bin)] += 1;
      }
    }
  }
  for (int b = 0; b < bins; ++b) sum[static_cast<std::size_t>(b)] = cnt[static_cast<std::size_t>(b)] > 0 ? sum[static_cast<std::size_t>(b)] / cnt[static_cast<std::size_t>(b)] : 0.0;
  return sum;
}

Image shaded_sphere_target(int size, double radius_px, Image* mask) {
  Image img = Image::gray(size, size);
  if (mask) *mask = Image::gray(size, size);
  const double c = 0.5 * size, s3 = 1.0 / std::sqrt(3.0);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double nx = (x + 0.5 - c) / radius_px, ny = -(y + 0.5 - c) / radius_px, r2 = nx * nx + ny * ny;
      if (r2 >= 1) continue;
      const double nl = (-nx + ny + std::sqrt(1 - r2)) * s3;
      img.at(x, y) = static_cast<float>(1 - (0.1 + 0.85 * std::max(0.0, nl)));
      if (mask) mask->at(x, y) = 1;
    }
  return img;
}

}  // namespace inkmat
