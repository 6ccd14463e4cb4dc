#pragma once
// The scene's `analysis` section (docs/SCENE.md): every parameter of the abstraction stage
// (paper §4), with its defaults, and the field table that reads, checks, writes and documents
// it. The option structs live here, in the scene stage, so that the scene reader validates the
// section at load time — a bad scene fails before anything is rendered — without including the
// abstraction stage (which comes after it); abstraction/gloss.h and abstraction/texture.h take
// them from here.
#include <inkmat/core/settings_table.h>
#include <inkmat/core/vec.h>

namespace inkmat {

/// Which distribution is convolved with the lobe. The paper convolves the distribution of
/// *normals* (§4.2, Eq. 2) and we follow it by default so that figures compare with its numbers;
/// `mirrored` takes the mirror directions of the view along +z instead, which turn twice as
/// fast as the normals and so spread the highlight as a renderer would.
enum class NormalDistribution { normals, mirrored };

/// Specular sharpness (§4.2, abstraction/gloss.h).
struct SharpnessOptions {
  double energy_fraction = 0.99;   // the paper's 99% cutoff
  NormalDistribution distribution = NormalDistribution::normals;
  /// Band limit L is the smallest band whose neglected energy of the flat lobe is at most
  /// `truncation_tolerance` x the lobe's band-0 energy — a bound on the truncation error for any
  /// normal distribution, since no distribution adds energy to a band — capped at `band_cap`.
  /// For one lobe L ~ sqrt(n ln(n / tolerance)): n = 10 -> 9, 180 -> 46, 1000 -> 117, 7700 (the
  /// sharpest MERL fits) -> 349; the default cap of 512 binds from n = 15874 on.
  double truncation_tolerance = 1e-3;
  int band_cap = 512;
  bool operator==(const SharpnessOptions&) const = default;
};

/// Dominant orientations (§4.3, abstraction/texture.h).
struct OrientationOptions {
  int bins = 360;                          // histogram bins over [0, 2 pi)
  double tophat_width_rad = 5 * kPi / 6;   // structuring element of the circular white top-hat
  /// A top-hat peak counts when it rises above its surroundings by at least this many times the
  /// uniform bin value 1/bins (the histogram sums to 1).
  double peak_threshold = 0.9;
  /// Circular Gaussian smoothing (sigma) of the histogram before the top-hat; 0 = none. Removes
  /// sampling spikes one or two bins wide (lattice noise, JPEG blocks), keeps material peaks.
  double smoothing_rad = kPi / 15;
  bool operator==(const OrientationOptions&) const = default;
};

/// Feature lines (§4.3, Fig. 8, abstraction/texture.h).
struct FeatureLineOptions {
  /// Gaussian smoothing of the traced edges: sigma along the line, the line being first
  /// resampled at about 1 px spacing. Closed lines wrap; open lines keep their endpoints.
  double smoothing_px = 2.0;
  double simplify_px = 0.25;       // Douglas–Peucker tolerance after smoothing
  int min_length_px = 8;           // shorter edge chains are dropped
  /// The "min" and "max" of the (min+max)/2 threshold are taken at this percentile from each
  /// end (0 = the paper's plain extremes). 1% changes nothing on maps without outliers and
  /// keeps a few bright specks — measured on ambientCG Bark014 — from setting the threshold.
  double range_percentile = 1.0;
  bool operator==(const FeatureLineOptions&) const = default;
};

/// Every parameter of the abstraction stage; defaults are the option structs' own, the scene's
/// `analysis` section overrides them.
struct AnalysisParameters {
  SharpnessOptions sharpness;
  OrientationOptions orientation;
  FeatureLineOptions feature_lines;
  bool operator==(const AnalysisParameters&) const = default;
};

/// The `analysis` section's keys (flat; angles in degrees in JSON, radians inside).
const SettingsTable<AnalysisParameters>& analysis_table();

}  // namespace inkmat
