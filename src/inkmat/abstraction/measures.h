#pragma once
// The measures of paper §4.2 and §4.3 that an Abstraction holds: data types only, so a reader
// of the abstraction (the ink engine) compiles against neither the BRDF nor the measuring code.
// abstraction/gloss.h and abstraction/texture.h compute them; the field meanings are here.
#include <optional>
#include <vector>

namespace inkmat {

/// Specular contrast (§4.2): Pellacini et al. 2000's c = cbrt(rho_s + rho_d/2) - cbrt(rho_d/2),
/// on luminance (abstraction/gloss.h measures it).
struct SpecularContrast {
  double rho_d = 0;     // diffuse albedo: luminance(rho_d) x mean diffuse-map luminance
  double rho_s = 0;     // the lobes' peak directional albedo over incidence (peak_lobe_albedo)
  double contrast = 0;
  bool operator==(const SpecularContrast&) const = default;
};

/// Specular sharpness (§4.2): the band of the normal distribution convolved with the lobe
/// (abstraction/gloss.h). A BRDF without lobes (or whose lobes reflect nothing) gives the
/// default object: zeros and empty spectra.
struct SpecularSharpness {
  double sharpness = 0;       // interpolated 99% band of (P (x) rho); 0 without lobes
  double lobe_cutoff = 0;     // the same for a flat normal map: the lobe's own cutoff
  int band_limit = 0;         // L used
  bool band_capped = false;   // true when L hit band_cap (sharp lobes then read as capped)
  double truncation_bound = 0;  // sum_{l>L} rho_l^2 / rho_0^2 (flat lobe): bounds (neglected energy) /
                                // (total energy) of P (x) rho for every distribution P
  std::vector<double> normal_band_energy;     // sum_m P_lm^2, l = 0..L (before convolution)
  std::vector<double> lobe_zonal;             // rho_l of the lobe mixture, l = 0..L
  std::vector<double> convolved_band_energy;  // sum_m (P (x) rho)_lm^2, l = 0..L
  bool operator==(const SpecularSharpness&) const = default;
};

/// Roughness (§4.3): the scale of the most distinctive bumps (abstraction/texture.h's method).
struct Roughness {
  /// r = S / (2 omega_max); empty for a flat map (no gradient energy at omega >= 1).
  std::optional<double> roughness_px;
  double omega_max = 0;  // sub-bin peak of the spectrum for omega >= 1, cycles per S pixels
  int side = 0;          // S: the side the frequency is counted along (max(width, height))
  /// Radially averaged energy of the gradient of the normal map, bin omega = 0 .. omega_limit
  /// (cycles per S pixels); each frequency's energy is split linearly between its two bins.
  /// omega_limit = floor(S sqrt(0.5^2 + 0.5^2)) + 1: the spectrum's corner is kept (it holds
  /// real energy of diagonal detail), plus the bin its upper share falls into.
  std::vector<double> spectrum;
  bool operator==(const Roughness&) const = default;
};

/// Dominant orientations (§4.3, Fig. 7 top; abstraction/texture.h's method).
struct Orientations {
  std::vector<double> histogram;  // gradient-magnitude-weighted, smoothed, sums to 1 (0s for a flat image)
  std::vector<double> tophat;     // histogram minus its circular opening
  std::vector<double> gradient_peaks_rad;      // peaks of the top-hat above threshold, [0, 2 pi)
  std::vector<double> dominant_orientations_rad;  // stroke directions, [0, pi), peaks paired
  bool operator==(const Orientations&) const = default;
};

}  // namespace inkmat
