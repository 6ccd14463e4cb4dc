#pragma once
// Highlight demarcation and object contour in the loose-and-sketchy style (paper §5.3, after
// Curtis 1998): a curve is drawn as a few strokes, each a jittered copy that over- or
// undershoots its ends, so the line reads as drawn by hand.
//
//   input:  a view-sized scalar map (the specular map, or the mask), a level, style numbers,
//           a seed
//   output: polylines in view pixels (pixel (x, y) has its centre at (x + 0.5, y + 0.5))
#include <cstdint>
#include <vector>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/image.h>

namespace inkmat {

/// Iso-curves of `map` at `level` — they run orthogonal to the map's gradient — traced at
/// sub-pixel precision (marching squares, linear interpolation on cell edges), joined into
/// polylines; closed curves are closed. Curves shorter than `min_length_px` are dropped.
std::vector<Polyline> iso_lines(const Image& map, double level, double min_length_px = 0);

/// The object's silhouette: the iso-line at 1/2 of the mask blurred with sigma = 1 px. The
/// G-buffer's mask is one sample per pixel, and its staircase would otherwise come out as
/// 45-degree chamfers (a disc's outline 5.5% too long, measured).
std::vector<Polyline> object_contour(const Image& mask, double min_length_px = 0);

/// The silhouette and the occluding contours inside it (a mesh that passes in front of
/// itself, paper Fig. 15): where two neighbouring pixels' camera-space normals differ by more
/// than `crease_deg` and the nearer-grazing one faces away from the camera (n_z below 1/2), the
/// surface folds out of sight there, and both pixels are cut out of the mask before its
/// outline is traced. A smooth surface's neighbours differ by far less except in the last
/// pixel at the silhouette, which is the outline anyway. The cut is two pixels wide, so it is
/// outlined on both sides: the occluding contour comes out as a double, heavier line.
std::vector<Polyline> object_and_occluding_contours(const Image& mask, const Image& normals, double min_length_px = 0,
                                                    double crease_deg = 50);

struct SketchyOptions {
  int strokes = 3;                 // strokes per curve
  double jitter_px = 2.0;          // amplitude of the smooth sideways wobble of each stroke
  double wobble_period_px = 40;    // wavelength of that wobble along the curve
  double overshoot_px = 10;        // ends extend or fall short by up to this much
  double max_stroke_px = 250;      // a long curve is drawn as overlapping pieces of at most this
  bool operator==(const SketchyOptions&) const = default;
};

/// The loose-and-sketchy rendering of curves. Deterministic for a seed.
std::vector<Polyline> sketchy_strokes(const std::vector<Polyline>& curves, const SketchyOptions& options,
                                      std::uint64_t seed);

}  // namespace inkmat
