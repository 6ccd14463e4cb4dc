// The `analysis` section's field table (analysis_settings.h, docs/SCENE.md).
#include <inkmat/scene/analysis_settings.h>

namespace inkmat {

const SettingsTable<AnalysisParameters>& analysis_table() {
  using P = AnalysisParameters;
  using S = SharpnessOptions;
  using O = OrientationOptions;
  using F = FeatureLineOptions;
  static const SettingsTable<P> table = [] {
    const FieldScale degrees{kPi, 180};
    SettingsTable<P> t;
    t.number("sharpness_energy_fraction", member(&P::sharpness, &S::energy_fraction), NumberRange{0, 1, true, true},
             "the cumulative SH energy that defines the specular sharpness (the paper's 99% cutoff)");
    t.enumeration("sharpness_distribution", member(&P::sharpness, &S::distribution),
                  {{NormalDistribution::normals, "normals"}, {NormalDistribution::mirrored, "mirrored"}},
                  "convolve the lobe with the distribution of the normal map's normals (the paper) or of the mirror "
                  "directions of a view along the normal (which turn twice as fast)");
    t.number("sharpness_truncation_tolerance", member(&P::sharpness, &S::truncation_tolerance),
             NumberRange{0, 0.1, true, false},
             "picks the SH band limit: the flat lobe's energy above it is at most this fraction of its band-0 energy");
    t.integer("sharpness_band_cap", member(&P::sharpness, &S::band_cap), 8, 2048,
              "the highest band limit allowed (lobes with n above about 17 000 hit it)");
    t.integer("orientation_bins", member(&P::orientation, &O::bins), 36, 3600,
              "bins of the gradient-direction histogram over [0, 2π)");
    t.number("orientation_tophat_width_deg", member(&P::orientation, &O::tophat_width_rad),
             NumberRange{1, 180, false, true},
             "width of the circular white top-hat's structuring element (wide: a wood's fibres spread their gradients "
             "over about 90°)",
             "degrees", degrees);
    t.number("orientation_peak_threshold", member(&P::orientation, &O::peak_threshold), NumberRange::positive(),
             "a top-hat peak counts when it rises this many times the uniform bin value (1/bins) above its surroundings");
    t.number("orientation_smoothing_deg", member(&P::orientation, &O::smoothing_rad), NumberRange::closed(0, 90),
             "circular Gaussian smoothing (σ) of the histogram before the top-hat; removes one- or two-bin spikes of "
             "lattice noise and JPEG blocks",
             "degrees", degrees);
    t.number("feature_line_smoothing_px", member(&P::feature_lines, &F::smoothing_px), NumberRange::closed(0, 100),
             "Gaussian smoothing of the traced feature lines (σ along the line)", "texture px");
    t.number("feature_line_simplify_px", member(&P::feature_lines, &F::simplify_px), NumberRange::closed(0, 10),
             "Douglas–Peucker tolerance after smoothing", "texture px");
    t.integer("feature_line_min_length_px", member(&P::feature_lines, &F::min_length_px), 0, 100000,
              "shorter edge chains are dropped", "texture px");
    t.number("feature_line_range_percentile", member(&P::feature_lines, &F::range_percentile),
             NumberRange{0, 50, false, true},
             "the \"min\" and \"max\" of the paper's (min+max)/2 threshold are taken this many percent in from each "
             "end, so that a few specks do not set it; `0` = the plain extremes");
    return t;
  }();
  return table;
}

}  // namespace inkmat
