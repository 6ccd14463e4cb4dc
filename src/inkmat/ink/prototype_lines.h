#pragma once
// Prototype lines of paper §5.1: the subset of the material's feature lines that will guide
// texture strokes and hatching.
//
//   input:  feature lines (material-texture pixels), dominant orientations (stroke directions,
//           radians, counter-clockwise from +x with y up, modulo pi), roughness (texture px),
//           the drawing's resolution (its larger side, px) and the material's on-screen scale
//           (drawing px per texture px)
//   output: prototype lines in drawing pixels, relative to the texture's origin (the caller
//           lays them out over the image, §5.2)
//
// Lines are resampled at 1 drawing px and smoothed (Gaussian, sigma = roughness / 2 in texture
// px, so that wiggles finer than the material's bump scale do not survive), then split:
//  * with dominant orientations: recursively at the sharpest turn while some turn over a
//    window of `turn_window_px` exceeds `split_turn_rad`; segments longer than
//    omega_length = 0.05 x resolution, nearly straight (chord >= min_straightness x length),
//    whose chord lies within omega_angle = 0.01 pi of a
//    dominant orientation are kept (when none does, the `fallback_count` best-aligned long
//    segments are, so that a drawing always has its texture);
//  * without: straight runs (turn below `straight_turn_rad` over the window, longer than
//    omega_length / 2) are cut out; the curved or sharp pieces longer than omega_length stay.
#include <vector>

#include <inkmat/abstraction/texture.h>

namespace inkmat {

struct PrototypeOptions {
  double length_fraction = 0.05;         // omega_length / resolution (paper)
  double angle_tolerance_rad = 0.01 * kPi;  // omega_angle (paper)
  double turn_window_px = 6;             // drawing px over which turning is summed (at most omega_length / 4)
  double split_turn_rad = 0.35;          // ~20 degrees within the window: a corner
  double straight_turn_rad = 0.08;       // ~5 degrees within the window: straight
  double min_straightness = 0.9;         // chord / arc length of a kept oriented segment
  int fallback_count = 12;
  bool operator==(const PrototypeOptions&) const = default;
};

std::vector<Polyline> prototype_lines(const std::vector<Polyline>& feature_lines,
                                      const std::vector<double>& dominant_orientations_rad, double roughness_px,
                                      double resolution_px, double screen_px_per_texture_px,
                                      const PrototypeOptions& options = {});

/// Chord direction of a polyline, modulo pi, counter-clockwise from +x with y up (points are
/// y down); 0 for a line shorter than a point.
double chord_orientation(const Polyline& line);

}  // namespace inkmat
