#pragma once
// Texture parameters of paper §4.3: roughness, dominant orientations and feature lines, all
// measured on the flat material sample (its maps), never on the rendered view.
//
//   input:  the material's normal map (tangent space, procedural.h layout: +X along image
//           right, +Y along image *up*, +Z out) and, when it has one, its diffuse map
//   output: Roughness, Orientations, feature lines (polylines in material-texture pixels)
//
// Angles: radians, counter-clockwise from the image's +x axis as displayed (y up), so a pixel
// step (dx, dy_rows) has angle atan2(-dy_rows, dx). Gradient directions are modulo 2 pi,
// stroke (line) directions modulo pi; a stroke runs perpendicular to the gradient.
#include <optional>
#include <string>
#include <vector>

#include <inkmat/abstraction/measures.h>
#include <inkmat/core/image.h>
#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>
#include <inkmat/scene/analysis_settings.h>

namespace inkmat {

// ---------------------------------------------------------------------------------------------
// Roughness (§4.3): the scale of the most distinctive bumps, in normal-map pixels.

// Method: each normal component (mean removed) is Fourier transformed; its exact spectral
// derivative energy (2 pi |k|)^2 |N_c(k)|^2 is summed over X, Y, Z and binned by
// omega = S |k|, k = (kx / W, ky / H) in cycles per pixel, each frequency's energy split
// linearly between bins floor(omega) and floor(omega) + 1, and each bin divided by the number
// of frequencies it received (a radially *averaged* spectrum: a ring's plain sum grows with its
// circumference and, on 8-bit texture maps, peaks at the Nyquist ring on quantisation noise).
// omega_max: for 1 <= omega <= S/2, the centre of the highest hump (the spectrum smoothed over
// +-5% in omega) and there the highest raw bin, refined by the energy centroid of it and its
// two neighbours (exact for a single frequency on an axis; within 1/omega off the axes).
//
// S = max(W, H). Frequencies are counted in cycles per S pixels so that integer bins of a
// square map are the paper's "cycles per image"; for a non-square map the bins are still
// uniform in cycles per pixel (width 1/S), and r = S / (2 omega_max) = 1 / (2 f_peak) with
// f_peak in cycles per pixel: r does not depend on S, only the bin resolution does. A height
// sin(2 pi f x / W) gives r = W / (2 f); along y, r = H / (2 f).
//
// Measured on the ambientCG maps in ../shared/data (1024^2 JPGs): see tests/texture_test.cpp
// (TextureReal*) and docs/ARCHITECTURE.md for the table.
// Roughness: abstraction/measures.h.
Roughness measure_roughness(const Image& normal_map);

// ---------------------------------------------------------------------------------------------
// The material's intensity image, from which orientations and feature lines are taken.

/// Rec. 709 luminance of a (linear RGB) diffuse map; a one-channel map passes through.
Image intensity_from_diffuse(const Image& diffuse_map);
/// With no diffuse map: the height field the normal map is the gradient of (slopes
/// dh/dx = -nx/nz and, Y being up, dh/dy_rows = +ny/nz, with nz clamped to >= 0.05; integrated
/// in the Fourier domain, Frankot & Chellappa 1988), scaled to [0, 1] (all 0 for a flat map).
/// Height shows bumps and grooves without favouring any light direction, which a shaded image
/// would.
Image intensity_from_normals(const Image& normal_map);

// ---------------------------------------------------------------------------------------------
// Dominant orientations (§4.3, Fig. 7 top).

// Method: orientation image -> gradient-magnitude-weighted histogram (linear split between
// the two nearest bin centres, normalised to sum 1) -> circular Gaussian smoothing -> circular
// white top-hat (histogram minus its opening by a flat element) -> local maxima above
// threshold, refined to sub-bin accuracy; maxima within half an element of a stronger one are
// dropped -> stroke directions (peak + pi/2) mod pi, peaks theta and theta + pi (within a
// quarter element) merged into one orientation, unpaired peaks kept.
//
// Defaults, measured (top-hat maximum in units of 1/bins; threshold 0.9):
//   real diffuse maps, 1024^2: Bark014 1.16 (grooves: gradient peaks near 0 and pi, one
//   orientation near pi/2), Metal055A 1.38 (vertical brushing); Rock058 0.46, Bricks102 0.45,
//   Metal049A 0.68: none. Via intensity_from_normals: Bark014 2.14, Bricks102 1.19 (mortar
//   courses, orientation near 0); Rock058 0.58, Metal055A 0.43; Metal049A 1.87, at 50 degrees,
//   but its normal map is flat up to 8-bit noise, which the [0, 1] scaling blows up.
//   fbm_noise (value noise, base frequency 2..32, 256^2 and 512^2, 6 seeds each): at most 0.59.
//   Its lattice puts narrow spikes at the axes (the interpolant's derivative vanishes on the
//   lattice lines): up to 3.1 unsmoothed with a 60-degree element; the 12-degree smoothing
//   removes them. dome_bumps: at most 0.08. Tileable stripes: 6.0 (smoothing spreads a delta).
//   The bark's peaks are broad (the histogram goes from 0.5 to 1.85 times uniform over 90
//   degrees), hence the wide element: with 60 degrees it rises only 0.76 unsmoothed (0.61 with
//   8 degrees of smoothing), less than the value noise.
// OrientationOptions: scene/analysis_settings.h (the scene's `analysis`); Orientations:
// abstraction/measures.h.


/// The orientation image: gradient direction in [0, 2 pi) per pixel (channel "A"; 0 where the
/// gradient vanishes) and gradient magnitude (channel "M", intensity per pixel); wrap-around
/// Scharr derivatives (the rotation-accurate 3x3 Sobel; maps are tileable).
Image orientation_image(const Image& intensity);
Orientations measure_orientations(const Image& intensity, const OrientationOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Feature lines (§4.3, Fig. 8).

// FeatureLineOptions: scene/analysis_settings.h (the scene's `analysis`).

/// intensity -> binary at (min+max)/2 (robust extremes, see range_percentile; pixels above it are set) -> Canny -> edge pixels thinned
/// to one-pixel 8-connected curves and traced into chains (junctions end chains; cycles give
/// closed lines) -> chains shorter than min_length_px dropped -> smoothed -> simplified.
/// Points are edge-pixel centres: Canny marks one side of a binary step, so a line lies up to
/// half a pixel off the true boundary. Image borders are not wrapped. A constant image gives
/// no lines.
std::vector<Polyline> extract_feature_lines(const Image& intensity, const FeatureLineOptions& options = {});

}  // namespace inkmat
