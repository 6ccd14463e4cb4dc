#pragma once
// The one line type of inkmat: a feature line of a texture (abstraction), a prototype or a
// hatching line (ink) and a pen stroke of a drawing (output) are all Polylines.
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

struct Polyline {
  /// Pixel coordinates of the image it lies on, (0,0) top-left corner, y down; pixel (x, y)
  /// has its centre at (x + 0.5, y + 0.5). A closed line does not repeat its first point.
  std::vector<Vec2> points;
  bool closed = false;
  bool operator==(const Polyline&) const = default;
};

/// Arc length of the points in order; a closed line adds its closing segment.
double polyline_length(const std::vector<Vec2>& points, bool closed = false);
inline double polyline_length(const Polyline& line) { return polyline_length(line.points, line.closed); }

/// How resample_polyline picks its number of segments n from the arc length L.
enum class Spacing {
  nearest,  // n = round(L / spacing): spacing as close to the asked one as an even split allows
  at_most,  // n = ceil(L / spacing): no step longer than the asked one
};
/// The points at n + 1 (open) or n (closed: no repeated start) equal arc-length steps along the
/// line, n >= 1; the first point is the line's first, an open line's last is its last.
std::vector<Vec2> resample_polyline(const std::vector<Vec2>& points, bool closed, double spacing,
                                    Spacing rule = Spacing::nearest);

/// The line with every segment split into ceil(length / max_step) equal parts: its own
/// vertices are kept (corners stay sharp), no step is longer than max_step.
std::vector<Vec2> subdivide_polyline(const std::vector<Vec2>& points, double max_step);

/// Gaussian smoothing of the vertex positions along the line, sigma in samples (truncated at
/// 3 sigma). The end rule: closed lines wrap; open lines are extended by point reflection
/// through their ends, which keeps the ends in place and straight lines straight.
std::vector<Vec2> smooth_polyline(const std::vector<Vec2>& points, bool closed, double sigma_samples);

/// Douglas–Peucker simplification within `tolerance` px (OpenCV's approxPolyDP).
std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& points, bool closed, double tolerance);

}  // namespace inkmat
