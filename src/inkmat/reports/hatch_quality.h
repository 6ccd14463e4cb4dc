#pragma once
// Measures of a hatched drawing against its target (issue 11's acceptance figures; the tests,
// `inkmat eval` and docs/BENCHMARKS.md share them). Every measure rasterises the lines with the
// real pen (rasterize_strokes, exact area) and compares blurred coverage with the target, the
// way a viewer standing back sees the drawing.
//
//   input:  tone strokes (drawing px), the target ink coverage (1 − tone on the object, 0 off
//           it), the object's mask (>= 0.5 on the object), the pen width in px; for the
//           direction measures a unit direction field (2 channels, x right, y down, sign free)
//   output: numbers (HatchToneQuality, orientation peaks, angles)
//
// Conventions: G(.) is gaussian_blur (quality.h, border reflect). The object is mask >= 0.5
// (channel 0; an empty mask: the whole image); pixels outside the image count as off it, so
// "distance to the mask's edge" of a pixel is the distance from its centre to the nearest
// off-object pixel centre (or the image border) less half a pixel, 0 off the object. A point
// (a line end, a segment's midpoint) reads the pixel under it (no interpolation); outside the
// image it reads nothing. Quantiles interpolate linearly between order statistics. Lines are
// taken like rasterize_strokes takes them: a segment joins consecutive finite points (and, for
// a closed line of more than two points, the last to the first); non-finite points are
// skipped. Empty or unusable input (no target, pen <= 0, a mask of another size than the
// target, no object pixel) gives zeros, never an exception.
#include <vector>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/image.h>

namespace inkmat {

struct HatchToneQuality {
  /// |G(drawn) − G(target)| over the object at sigma = 2.5 pens: mean and 95th percentile.
  /// drawn = rasterize_strokes(lines, pen); non-finite target values read 0.
  double mae = 0, p95 = 0;
  /// Staircase measure at sigma = 4 pens (the line pattern itself is blurred away):
  /// sum |grad G(drawn − target)|² / sum |grad G(target)|², over the object's interior (pixels
  /// at least 4 sigma from the mask's edge, so that the silhouette's own step does not count;
  /// when no pixel is that far in, those at least 1 sigma in). Gradients by central
  /// differences. 0 when the denominator is 0 (a flat target: the ratio is then undefined).
  double staircase_energy_ratio = 0;
  /// Interior line ends (ends farther than 2 pens from the mask's edge) binned by the target
  /// tone under them into bands 0.02 wide; per band, (share of ends) / (share of the area
  /// where ends are counted: the object's pixels farther than 2 pens from its edge; a tone
  /// found only along the edge can hold no end). The worst band among those holding at least
  /// 1% of that area; 0 with no
  /// interior end. The ends of an open line are its first and last finite points (a one-point
  /// line: two ends at that point); closed lines have none. Tone = 1 − target coverage of the
  /// pixel under the end (unblurred), clamped to [0, 1], 50 bands, tone 1 in the last one.
  double worst_end_band_ratio = 0;
  int interior_ends = 0;
  /// Blobs: the fraction of the object whose coverage blurred at sigma = 2 pens exceeds 0.95
  /// where the target (blurred alike) is not darker than 0.95 coverage (share of all object
  /// pixels).
  double blob_fraction = 0;
  double ink_ratio = 0;  // sum drawn / sum target coverage over the object, unblurred (0 if no target ink)
};

/// The measures above. `lines` are the tone layer's strokes; an empty mask means the whole image.
HatchToneQuality measure_hatch_tone(const std::vector<Polyline>& lines, const Image& target_coverage, const Image& mask,
                                    double pen_px);

/// Orientation peaks of line segments whose midpoints lie where `region` >= 0.5 (an empty
/// region: everywhere): a length-weighted histogram of segment directions modulo pi (1 degree
/// bins, circularly smoothed over 5 degrees), and the directions of its local maxima holding at
/// least `min_share` of the total weight within +-10 degrees, strongest first, in radians
/// [0, pi), measured in the drawing's x right / y down frame.
/// Details: bin centres at whole degrees, each segment's length split linearly between the two
/// nearest; smoothing by the binomial kernel 1 4 6 4 1 / 16 (5 bins); a local maximum rises
/// above its left neighbour and is not below its right one; its share is the unsmoothed weight
/// of the 21 bins centred on it; "strongest" = largest share; a maximum within 10 degrees of a
/// stronger one is dropped; each direction is refined by a parabola through the maximum and
/// its two neighbours. No segment in the region: no peaks.
std::vector<double> line_orientation_peaks(const std::vector<Polyline>& lines, const Image& region,
                                           double min_share = 0.15);

/// Median angle (radians, [0, pi/2]) between each segment of `lines` and the direction field at
/// its midpoint (axial: a line and its reverse are the same), weighted by segment length,
/// over segments whose midpoints lie on the field's support (non-zero vector).
/// The field is read at the pixel under the midpoint; the weighted median is the smallest angle
/// at which the cumulative length reaches half the total. 0 with no such segment, or a field
/// of fewer than 2 channels.
double median_angle_to_field(const std::vector<Polyline>& lines, const Image& direction_field);

/// Neighbouring lines' agreement: for sample points every `step_px` along each line, the
/// nearest point of another line within `reach_px`, and the angle between the two lines' local
/// directions there (axial). Returns the given quantile (e.g. 0.5, 0.9) of those angles, radians.
/// Samples at arc length 0, step, 2 step, ... along each line (and its last point when a step
/// lands on it); "nearest point" = nearest point on the other lines' segments (the same line's
/// are ignored), found through a uniform grid of cells. A line's local direction at a point is
/// that of the segment it lies on; at a vertex, the chord between the vertex's neighbours.
/// 0 when there is no pair, or reach_px / step_px is not a positive finite number.
double neighbour_line_angle(const std::vector<Polyline>& lines, double reach_px, double step_px, double quantile);

}  // namespace inkmat
