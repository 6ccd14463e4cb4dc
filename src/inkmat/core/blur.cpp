// Gaussian blur through OpenCV's separable filter, with the border rule stated by the caller.
#include <inkmat/core/blur.h>

#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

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

void gaussian_blur_plane(float* plane, int width, int height, double sigma_px, const BlurOptions& options) {
  if (plane == nullptr || width <= 0 || height <= 0 || !(sigma_px > 0)) return;
  const int radius = options.radius_px > 0 ? options.radius_px : static_cast<int>(std::ceil(4 * sigma_px));
  cv::Mat m(height, width, CV_32F, plane);
  cv::GaussianBlur(m, m, cv::Size(2 * radius + 1, 2 * radius + 1), sigma_px, sigma_px, opencv_border(options.border));
}

Image gaussian_blur(const Image& image, double sigma_px, const BlurOptions& options) {
  if (image.empty() || !(sigma_px > 0)) return image;
  Image out = image;
  for (int c = 0; c < out.channels(); ++c) gaussian_blur_plane(out.plane(c), out.width(), out.height(), sigma_px, options);
  return out;
}

}  // namespace inkmat
