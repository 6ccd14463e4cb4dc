#pragma once
// Measures of a drawing's quality (issue 4, `inkmat eval`): tone fidelity and blue-noise
// quality of stipples.
//
//   input:  dots (centres + diameter, pixels) or a rasterised ink-coverage image, the target
//   output: numbers: MAE, SSIM, total ink ratio; nearest-neighbour distance statistics; the
//           radially averaged power spectrum of a point set
#include <vector>

#include <inkmat/core/blur.h>
#include <inkmat/core/image.h>
#include <inkmat/core/raster.h>
#include <inkmat/core/vec.h>

namespace inkmat {

/// The reference target for tone fidelity: ink coverage 1 - (0.1 + 0.85 max(0, n.l))
/// of a Lambert sphere of `radius_px` centred in a size x size image, lit from the upper left
/// and front (l = (-1, 1, 1)/sqrt 3, camera space); 0 off the sphere. `mask` (optional) gets 1
/// on the sphere.
Image shaded_sphere_target(int size, double radius_px, Image* mask = nullptr);

struct ToneFidelity {
  double mae = 0;        // mean |blur(drawn) - blur(target)| over the mask (or all pixels)
  double ssim = 0;       // mean SSIM (Wang et al. 2004, 11x11 Gaussian window sigma 1.5, on the blurred images)
  double ink_ratio = 0;  // sum(drawn coverage) / sum(target coverage), over the mask
};
/// Compares drawn coverage with target coverage after blurring both at sigma_px; `mask` may be
/// empty (all pixels count).
ToneFidelity tone_fidelity(const Image& drawn, const Image& target, double sigma_px, const Image& mask = {});

/// Mean distance between neighbouring dots for a point set (sqrt(area / count) style estimate
/// is not used: the mean nearest-neighbour distance itself).
struct NeighbourStats {
  double mean = 0, stddev = 0, cv = 0;  // of the nearest-neighbour distances
};
NeighbourStats nearest_neighbour_stats(const std::vector<Vec2>& points);

/// Radially averaged power spectrum of a point set in a width x height domain (periodogram of
/// the points as deltas, normalised so white noise gives 1 at every frequency), bins of one
/// cycle per max(width, height) pixels. Bins 0 .. max(width, height)/2 (bin 0, the DC term,
/// is left out and reads 0); computed by a quadratic-B-spline splat on a 2x grid + FFT,
/// deconvolved (the aliasing left is below 0.2% at the last bin).
std::vector<double> radial_power_spectrum(const std::vector<Vec2>& points, int width, int height);

}  // namespace inkmat
