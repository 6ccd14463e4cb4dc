#pragma once
// Tone depiction by stipples (paper §5.3): a density-adaptive blue-noise set of dots whose ink
// reproduces a target ink coverage.
//
//   input:  target coverage image (ink darkness = 1 - tone, in [0, 1], one channel, pixels of
//           the drawing), the dot diameter in pixels (the pen width), a seed
//   output: dot centres in pixel coordinates ((0,0) the top-left corner of pixel (0,0), y down)
//
// Coverage counts area, not dots: overlapping dots add no ink. The number of dots follows from
// the target and the dot size (unless given), so that the drawn coverage matches the target.
#include <cstdint>
#include <optional>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct StippleOptions {
  double dot_diameter_px = 2.0;
  /// Exact number of dots; empty = derived from the target's ink and the dot size.
  std::optional<int> count;
  std::uint64_t seed = 1;
  bool operator==(const StippleOptions&) const = default;
};

/// Deterministic for a given seed (independent of the thread count). Pixels with coverage 0
/// never get a dot.
std::vector<Vec2> place_stipples(const Image& coverage, const StippleOptions& options);
/// The same, freeing the coverage once it is read (before the relaxation's grids are made).
std::vector<Vec2> place_stipples(Image&& coverage, const StippleOptions& options);

/// Nominal ink x = (number density) x (dot area) that relaxed stipples need for coverage c
/// (overlaps make x > c at high coverage); the engine's calibrated table, inverted.
double stipple_ink_for_coverage(double coverage);
/// Sum over pixels of stipple_ink_for_coverage(target): the total dot area (count x pi d²/4)
/// that reproduces the target.
double stipple_total_ink_area(const Image& coverage);
/// The dot diameter with which `count` dots reproduce the target's ink.
double stipple_diameter_for_count(const Image& coverage, int count);

}  // namespace inkmat
