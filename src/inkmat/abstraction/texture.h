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

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

// ---------------------------------------------------------------------------------------------
// Roughness (§4.3): the scale of the most distinctive bumps, in normal-map pixels.

struct Roughness {
  /// r = S / (2 omega_max); empty for a flat map (no gradient energy at omega >= 1).
  std::optional<double> roughness_px;
  double omega_max = 0;  // sub-bin peak of the spectrum for omega >= 1, cycles per S pixels
  int side = 0;          // S: the side the frequency is counted along (max(width, height))
  /// Radially binned energy of the gradient of the normal map, bin omega = 0 .. omega_limit
  /// (cycles per S pixels); each frequency's energy is split linearly between its two bins.
  std::vector<double> spectrum;
  bool operator==(const Roughness&) const = default;
};
Roughness measure_roughness(const Image& normal_map);

// ---------------------------------------------------------------------------------------------
// The material's intensity image, from which orientations and feature lines are taken.

/// Luminance of a (linear RGB) diffuse map.
Image intensity_from_diffuse(const Image& diffuse_map);
/// With no diffuse map: the height field the normal map is the gradient of (slopes -nx/nz,
/// -ny/nz integrated in the Fourier domain, Frankot & Chellappa 1988), scaled to [0, 1]. Height
/// shows bumps and grooves without favouring any light direction, which a shaded image would.
Image intensity_from_normals(const Image& normal_map);

// ---------------------------------------------------------------------------------------------
// Dominant orientations (§4.3, Fig. 7 top).

struct OrientationOptions {
  int bins = 360;                       // histogram bins over [0, 2 pi)
  double tophat_width_rad = kPi / 3;    // structuring element of the circular white top-hat
  /// A top-hat peak counts when it rises above its surroundings by at least this many times the
  /// uniform bin value 1/bins (the histogram sums to 1).
  double peak_threshold = 1.0;
  bool operator==(const OrientationOptions&) const = default;
};

struct Orientations {
  std::vector<double> histogram;  // gradient-magnitude-weighted, sums to 1 (0s for a flat image)
  std::vector<double> tophat;     // histogram minus its circular opening
  std::vector<double> gradient_peaks_rad;      // peaks of the top-hat above threshold, [0, 2 pi)
  std::vector<double> dominant_orientations_rad;  // stroke directions, [0, pi), peaks paired
  bool operator==(const Orientations&) const = default;
};

/// The orientation image: gradient direction in [0, 2 pi) per pixel (channel "A") and gradient
/// magnitude (channel "M"); wrap-around Sobel derivatives (maps are tileable).
Image orientation_image(const Image& intensity);
Orientations measure_orientations(const Image& intensity, const OrientationOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Feature lines (§4.3, Fig. 8).

struct Polyline {
  std::vector<Vec2> points;  // pixel coordinates of the texture, (0,0) top-left corner, y down
  bool closed = false;
  bool operator==(const Polyline&) const = default;
};
double polyline_length(const Polyline& line);

struct FeatureLineOptions {
  double smoothing_px = 2.0;       // Gaussian smoothing of the traced edges (sigma, along the line)
  double simplify_px = 0.25;       // Douglas–Peucker tolerance after smoothing
  int min_length_px = 8;           // shorter edge chains are dropped
  bool operator==(const FeatureLineOptions&) const = default;
};

/// intensity -> binary at (min+max)/2 -> Canny -> edge chains traced into polylines ->
/// smoothed and simplified. A constant image gives no lines.
std::vector<Polyline> extract_feature_lines(const Image& intensity, const FeatureLineOptions& options = {});

}  // namespace inkmat
