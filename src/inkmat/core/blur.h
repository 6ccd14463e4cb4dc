#pragma once
// The one Gaussian blur of images (every channel), through OpenCV.
#include <inkmat/core/image.h>

namespace inkmat {

/// Gaussian blur with standard deviation sigma_px (border: reflect; kernels longer than the
/// image are clamped to it). sigma_px <= 0 returns the image.
Image gaussian_blur(const Image& image, double sigma_px);

}  // namespace inkmat
