// Gaussian blur through OpenCV, with the border rule stated by the caller.
#include <inkmat/core/blur.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace inkmat {

Image gaussian_blur(const Image& image, double sigma_px) {
  if (image.empty() || !(sigma_px > 0)) return image;
  Image out = image;
  const int ks = 2 * static_cast<int>(std::ceil(4 * sigma_px)) + 1;
  for (int c = 0; c < image.channels(); ++c) {
    const cv::Mat src(image.height(), image.width(), CV_32F, const_cast<float*>(image.plane(c)));
    cv::Mat dst(image.height(), image.width(), CV_32F, out.plane(c));
    // Kernels longer than the image would wrap the reflection: clamp the size.
    const int kx = std::min(ks, 2 * ((image.width() - 1) / 2) + 1), ky = std::min(ks, 2 * ((image.height() - 1) / 2) + 1);
    cv::GaussianBlur(src, dst, cv::Size(std::max(1, kx), std::max(1, ky)), sigma_px, sigma_px, cv::BORDER_REFLECT);
  }
  return out;
}

}  // namespace inkmat
