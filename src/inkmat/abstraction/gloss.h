#pragma once
// Gloss parameters of paper §4.2: specular contrast and specular sharpness.
//
//   input:  the material's Lafortune BRDF, its normal map (tangent space, procedural.h layout;
//           none = flat) and the mean luminance of its diffuse map (1 without one)
//   output: SpecularContrast, SpecularSharpness (with the spectra the figures plot)
#include <string>
#include <vector>

#include <inkmat/abstraction/measures.h>
#include <inkmat/core/image.h>
#include <inkmat/material/lafortune.h>
#include <inkmat/scene/analysis_settings.h>

namespace inkmat {

/// Pellacini et al. 2000's contrast c = cbrt(rho_s + rho_d/2) - cbrt(rho_d/2), on luminance.
double pellacini_contrast(double rho_s, double rho_d);
SpecularContrast specular_contrast(const LafortuneBrdf& brdf, double diffuse_map_mean_luminance = 1.0);

/// The largest directional albedo of the lobes (luminance of LafortuneBrdf::lobe_albedo) over
/// the incidence angle, and where it is reached. Paper §4.2 takes rho_s as Ward's specular
/// energy, which hardly depends on incidence; a Lafortune lobe's does: a mirror-axis lobe
/// (|cxy| = cz) is strongest at normal incidence, but most MERL fits (Ngan et al. 2005) have
/// cz < |cxy|, and the ngan normalisation leaves them (cz/|cxy|)^n of their strength there
/// (gray-plastic: 4e-5), rising towards grazing. The peak is the albedo at normal incidence for
/// a mirror-axis lobe, and what such a lobe does reflect at its best otherwise.
/// Grid of 33 angles over [0, pi/2] (0 and pi/2 included), then a golden-section search
/// around the best. A BRDF without lobes gives {0, 0}.
struct LobeAlbedoPeak {
  double albedo = 0;
  double incidence_rad = 0;  // angle of the view (incidence) to the normal
};
LobeAlbedoPeak peak_lobe_albedo(const LafortuneBrdf& brdf);

// SpecularContrast and SpecularSharpness: abstraction/measures.h.
// NormalDistribution and SharpnessOptions: scene/analysis_settings.h (the scene's `analysis`).
std::string to_string(NormalDistribution d);
/// Throws std::invalid_argument for anything but "normals" or "mirrored".
NormalDistribution normal_distribution_from_string(const std::string& s);


/// The lobe mixture rho(t) = sum_k w_k (n_k+1)/(2 pi) max(0,t)^n_k: each Lafortune lobe becomes
/// a cosine power around its axis (the paper's assumption that rho depends only on the angle to
/// the mirror direction), weighted by its albedo at normal incidence (luminance): the view
/// along the normal that the convolution assumes (unlike the contrast's peak). Only the weights'
/// ratios matter, so a single lobe's sharpness depends on n alone, however weak it is there.
std::vector<double> lobe_zonal_coefficients(const LafortuneBrdf& brdf, int band_limit);

/// `normal_map` may be null (flat). Normals are read as stored (unit, +z out of the surface).
SpecularSharpness specular_sharpness(const LafortuneBrdf& brdf, const Image* normal_map,
                                     const SharpnessOptions& options = {});

}  // namespace inkmat
