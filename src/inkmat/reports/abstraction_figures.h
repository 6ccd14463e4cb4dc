#pragma once
// Pictures of an Abstraction that a person reads like the paper's figures (`inkmat analyze`).
//
//   input:  an Abstraction (abstraction/abstraction.h)
//   output: PNG files in a folder:
//     fig4_tone_specular.png   tone map, textured and untextured specular maps (Fig. 4)
//     fig6_sh_band_energy.png  SH band energy of the normal distribution before and after the
//                              convolution with the lobe, cumulative energy, 99% cutoff (Fig. 6)
//     fig7_orientations.png    intensity, orientation image, histogram + top-hat with the
//                              detected peaks (Fig. 7 top)
//     fig7_roughness.png       intensity and the gradient spectrum with omega_max and r (Fig. 7 bottom)
//     fig8_feature_lines.png   feature lines over the intensity map (Fig. 8)
//   and the single maps tone.png, specular_textured.png, specular_untextured.png.
#include <string>
#include <vector>

#include <inkmat/abstraction/abstraction.h>

namespace inkmat {

/// Writes every picture into `dir` (created if needed; each file atomically) and returns the
/// paths written, in the order above.
std::vector<std::string> write_abstraction_figures(const Abstraction& a, const std::string& dir);

}  // namespace inkmat
