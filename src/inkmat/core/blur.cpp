// Gaussian blur through OpenCV's separable filter, with the border rule stated by the caller.
#include <inkmat/core/blur.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

int opencv_border(BlurBorder border) {
  switch (border) {
    case BlurBorder::replicate: return cv::BORDER_REPLICATE;
    case BlurBorder::zero: return cv::BORDER_CONSTANT;
    case BlurBorder::reflect: break;
  }
  return cv::BORDER_REFLECT;
}

}  // namespace

namespace {
// Planes from this size up are blurred in bands of rows on both cores. Each band is a view into
// the whole plane, so OpenCV reads the rows beyond it as they are (the border rule applies at
// the plane's own edges only): every pixel comes out as from one call, bit for bit (tested).
constexpr std::size_t kBandedFrom = std::size_t{1} << 20;
constexpr int kBandRows = 256;

void blur_bands(const float* src, float* dst, int width, int height, double sigma_px, int radius, int border) {
  const cv::Mat whole(height, width, CV_32F, const_cast<float*>(src));
  const cv::Size kernel(2 * radius + 1, 2 * radius + 1);
  parallel_for_rows(height, kBandRows, [&](int y0, int y1, int) {
    cv::Mat out(y1 - y0, width, CV_32F, dst + static_cast<std::size_t>(y0) * static_cast<std::size_t>(width));
    cv::GaussianBlur(whole.rowRange(y0, y1), out, kernel, sigma_px, sigma_px, border);
  });
}
}  // namespace

void gaussian_blur_plane(float* plane, int width, int height, double sigma_px, const BlurOptions& options) {
  if (plane == nullptr || width <= 0 || height <= 0 || !(sigma_px > 0)) return;
  const int radius = options.radius_px > 0 ? options.radius_px : static_cast<int>(std::ceil(4 * sigma_px));
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (n >= kBandedFrom && height > kBandRows) {
    const std::vector<float> src(plane, plane + n);
    blur_bands(src.data(), plane, width, height, sigma_px, radius, opencv_border(options.border));
    return;
  }
  cv::Mat m(height, width, CV_32F, plane);
  cv::GaussianBlur(m, m, cv::Size(2 * radius + 1, 2 * radius + 1), sigma_px, sigma_px, opencv_border(options.border));
}

void gaussian_blur_plane(const float* src, float* dst, int width, int height, double sigma_px, const BlurOptions& options) {
  if (src == nullptr || dst == nullptr || width <= 0 || height <= 0) return;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (!(sigma_px > 0)) {
    std::copy(src, src + n, dst);
    return;
  }
  const int radius = options.radius_px > 0 ? options.radius_px : static_cast<int>(std::ceil(4 * sigma_px));
  if (n >= kBandedFrom && height > kBandRows) {
    blur_bands(src, dst, width, height, sigma_px, radius, opencv_border(options.border));
    return;
  }
  const cv::Mat in(height, width, CV_32F, const_cast<float*>(src));
  cv::Mat out(height, width, CV_32F, dst);
  cv::GaussianBlur(in, out, cv::Size(2 * radius + 1, 2 * radius + 1), sigma_px, sigma_px, opencv_border(options.border));
}

Image gaussian_blur(const Image& image, double sigma_px, const BlurOptions& options) {
  if (image.empty() || !(sigma_px > 0)) return image;
  Image out = image;
  for (int c = 0; c < out.channels(); ++c) gaussian_blur_plane(out.plane(c), out.width(), out.height(), sigma_px, options);
  return out;
}

}  // namespace inkmat
