#pragma once
// The one Gaussian blur of images and float planes, through OpenCV. The caller states the
// border rule; the kernel reaches 4 sigma unless a radius is given.
#include <inkmat/core/image.h>

namespace inkmat {

enum class BlurBorder {
  reflect,    // cba|abc: the edge pixel repeated in mirror (no energy lost, no edge bias)
  replicate,  // aaa|abc: the edge value held (fields that must not bend at the border)
  zero,       // 000|abc: nothing outside (a mask that fades out at the frame)
};

struct BlurOptions {
  BlurBorder border = BlurBorder::reflect;
  int radius_px = 0;  // kernel half-width; 0: ceil(4 sigma)
};

/// Every channel blurred with standard deviation sigma_px; sigma_px <= 0 returns the image.
/// Kernels wider than the image are fine: the border rule is applied as often as needed.
Image gaussian_blur(const Image& image, double sigma_px, const BlurOptions& options = {});

/// One row-major float plane (width x height, rows contiguous) blurred in place. Planes of a
/// million pixels and more are blurred on both cores (a copy of the plane meanwhile).
void gaussian_blur_plane(float* plane, int width, int height, double sigma_px, const BlurOptions& options = {});
/// The same from `src` into `dst` (both width x height, not overlapping): no copy.
void gaussian_blur_plane(const float* src, float* dst, int width, int height, double sigma_px,
                         const BlurOptions& options = {});

}  // namespace inkmat
