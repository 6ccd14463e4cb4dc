#pragma once
// Tone depiction by hatching lines (paper §5.3, the "lines" variant): parallel lines, all
// vertical or all horizontal, whose spacing reproduces a target tone.
//
//   input:  the target tone image (1 - ink coverage, [0, 1], one channel), the view's
//           camera-space unit normals (3 channels X, Y, Z: x right, y up, z towards the camera)
//           and object mask (1 on the object), all of the same size; prototype lines (§5.1,
//           drawing pixels, any position and direction); HatchOptions
//   output: polylines in drawing pixels ((0,0) the top-left corner of pixel (0,0), y down),
//           points about 1 px apart, in the order they were accepted
//
// Paper: lines "are selected from the prototype lines, and aligned identically (either
// vertically or horizontally). Once placed, a line is warped according to its underlying
// normals (§5.2). The line is then clipped to the object and removed if a minimal,
// tone-dependent distance between lines is violated (omega_dist = 0.04 x resolution x
// normalised tone)."
//
// Decision — the normalised tone. A pen of width p drawing parallel lines at spacing s covers
// p / s of the paper, so a spacing linear in the tone (the paper's law read literally) cannot
// reproduce tone. We keep omega_dist = f R tau (f = spacing_fraction = 0.04, R = the drawing's
// larger side) and define the normalised tone as the tone mapped through the pen's coverage
// law,
//     tau(t) = p / (f R (1 - t)),     so     omega_dist(t) = p / (1 - t):
// t -> 0 gives touching lines (black), t -> 1 infinitely far ones (white). tau exceeds 1 only
// for tones lighter than 1 - p / (f R), where the paper's range [0, 0.04] ends; we continue
// the same law there so that white stays white. Tones lighter than 1 - p / R (a spacing wider
// than the drawing) count as paper white: no line is drawn there.
//
// Method (hatch.cpp): prototypes are rotated so that their chord runs along the hatching
// direction and resampled at 1 px. Candidate lines are swept across the object at
// `sweep_step_px`; each is a chain of prototypes laid end to end over the mask's extent,
// warped (warp.h, omega_warp = warp_px), clipped to the mask (mask >= 1/2) and tested point
// by point, in order: a point is rejected when a point of an already accepted line lies closer
// than omega_dist(t), t the tone of the pixel under the tested point. The surviving runs of
// at least min_piece_px become lines. Hence, exactly: no point of a line is closer than
// omega_dist(its tone) to a point of any line accepted before it (hatch_min_distance_ok is
// that check). Lines are accepted in sweep order, so each lies about omega_dist from the one
// before: the realised spacing (object area / total line length) is omega_dist within a few
// per cent for straight and gently curved prototypes (tests/hatch_test.cpp).
//
// Deterministic for a seed, independent of the thread count: the object is cut into strips
// across the sweep (their width a function of the inputs only) processed in two interleaved
// passes, even strips in parallel then odd ones, when the strips of one pass cannot interact.
#include <cstdint>
#include <vector>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/image.h>

namespace inkmat {

struct HatchOptions {
  enum class Direction { vertical, horizontal };
  Direction direction = Direction::vertical;
  double pen_width_px = 2;
  double resolution_px = 1024;     // R: the drawing's larger side
  double spacing_fraction = 0.04;  // f (paper: 0.04)
  double warp_px = 0;              // omega_warp of warp_point (0 = no warp)
  double min_piece_px = 0;         // clipped pieces shorter than this are dropped (0 = 3 x pen)
  /// Distance between successive candidate lines. The realised spacing overshoots omega_dist
  /// by up to one step (half a step on average): 1/8 px keeps that under 3% at the darkest
  /// tone of a 2 px pen.
  double sweep_step_px = 0.125;
  std::uint64_t seed = 1;
  bool operator==(const HatchOptions&) const = default;
};

/// tau(t) = p / (f R (1 - t)) for t in [0, 1) (t is clamped); +inf at t >= 1.
double hatch_normalized_tone(double tone, const HatchOptions& options);
/// omega_dist = f R tau = p / (1 - t); +inf at t >= 1.
double hatch_spacing_px(double tone, const HatchOptions& options);

/// The hatching of `tone` (see the file comment). `normals` may be empty (no warp), `mask`
/// empty (the whole image); `prototypes` empty means straight lines. Never throws on empty,
/// tiny or non-finite input; mismatched image sizes are a broken invariant (INKMAT_CHECK).
std::vector<Polyline> hatch_tone_lines(const Image& tone, const Image& normals, const Image& mask,
                                       const std::vector<Polyline>& prototypes, const HatchOptions& options,
                                       std::vector<int>* line_of_piece = nullptr);

/// The tone under a point as hatch_tone_lines reads it (the pixel containing it, clamped to
/// [0, 1]; 1 outside the image or where not finite).
double hatch_tone_at(const Image& tone, const Vec2& p);

}  // namespace inkmat
