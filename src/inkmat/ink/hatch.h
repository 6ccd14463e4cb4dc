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
// Method (hatch.cpp). Candidate lines are swept across the object, one every sweep_step_px
// (left to right; top to bottom for horizontal lines). A candidate is a straight line, or a
// chain of the prototypes rotated so that their chords run along the hatching direction and
// laid end to end (random choice and start offset from the seed) — the same chain for every
// candidate, so that neighbouring lines are translates and pack along their whole length.
// Each point is warped (warp.h, omega_warp = warp_px), clipped to the object (mask >= 1/2,
// tone lighter than the white limit) and tested in order: it is rejected when a point of
// another, already accepted line lies closer than omega_dist(t), t = hatch_tone_at the tested
// point. The surviving runs become pieces of the candidate's line when long enough: at least
// min_piece_px, and several spacings while they may still grow (see hatch.cpp). The pieces of
// one candidate are one line (clipped), so they may lie closer to each other than omega_dist.
//
// Guarantee, exactly: no point of a line lies closer than omega_dist(its tone) to a point of
// another line accepted before it (pieces come out in acceptance order; line_of_piece names
// their lines). On flat tones the realised spacing (area / line length) is omega_dist within
// 1% for straight lines and within 10% for gently wiggly prototypes (tests/hatch_test.cpp).
//
// Tone fidelity: spacing >= omega_dist(t) means that no row of the drawing carries more ink
// than the target, so every imperfection of the packing shows as missing ink. Where the tone
// changes along the lines, straight pieces cannot follow the spacing (their spacing is set by
// the lightest row they cross, and each line end leaves a gap). On the 1024² shaded sphere
// (pen 2-3.4 px, blur 2 x spacing) the ink is 0.82-0.87 of the target and the MAE over the
// disc 0.067-0.087 (0.044-0.06 over the whole image), short of the goal (MAE <= 0.05
// over the disc), which would take a minimum distance below omega_dist where the tone changes
// along the lines.
//
// Deterministic for a seed and independent of the thread count (the sweep is sequential; the
// per-pixel precomputation is parallel).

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
  /// by up to one step: 1/32 px keeps that under 1.6% at the darkest tone of a 2 px pen (1/8
  /// px left the darkest tones of the sphere 5% short of ink).
  double sweep_step_px = 1.0 / 32;
  std::uint64_t seed = 1;
  bool operator==(const HatchOptions&) const = default;
};

/// tau(t) = p / (f R (1 - t)) for t in [0, 1) (t is clamped); +inf at t >= 1.
double hatch_normalized_tone(double tone, const HatchOptions& options);
/// omega_dist = f R tau = p / (1 - t); +inf at t >= 1.
double hatch_spacing_px(double tone, const HatchOptions& options);

/// The hatching of `tone` (see the file comment): pieces of lines, in acceptance order.
/// `normals` may be empty (no warp), `mask` empty (the whole image); `prototypes` empty means
/// straight lines (closed ones, those shorter than 4 px and curls are not used).
/// `line_of_piece` (optional) gets, per piece, the index of the line it was clipped from.
/// Never throws on empty, tiny or non-finite input; mismatched image sizes are a broken
/// invariant (INKMAT_CHECK, std::logic_error).
std::vector<Polyline> hatch_tone_lines(const Image& tone, const Image& normals, const Image& mask,
                                       const std::vector<Polyline>& prototypes, const HatchOptions& options,
                                       std::vector<int>* line_of_piece = nullptr);

/// Hatching that reproduces the tone: the sweep above, then `corrections` times the tone it is
/// fed is corrected by what the last drawing missed, t' = 1 − (1 − t') · B(target) / B(drawn)
/// (B: a Gaussian blur at twice the lines' mean spacing, area / length; the ratio clamped to
/// [0.8, 1.5]), and swept again. The minimum-distance rule is exact for the corrected tone,
/// which differs from `tone` only where line ends and tone gradients leave the packing short
/// (on flat tones the sweep's spacing is within 0.3% of omega_dist and the ratio is 1).
/// Measured on the shaded sphere at 1024² (pen 3.4 px, warp 0.25 R): ink 0.83 -> 0.985 of the
/// target, MAE 0.060 -> 0.025 with one correction.
/// `corrected_tone` (optional) gets the tone the last sweep was fed.
std::vector<Polyline> hatch_reproducing_tone(const Image& tone, const Image& normals, const Image& mask,
                                             const std::vector<Polyline>& prototypes, const HatchOptions& options,
                                             int corrections = 1, Image* corrected_tone = nullptr);

/// The tone under a point as hatch_tone_lines reads it (the pixel containing it, clamped to
/// [0, 1]; 1 outside the image or where not finite).
double hatch_tone_at(const Image& tone, const Vec2& p);

}  // namespace inkmat
