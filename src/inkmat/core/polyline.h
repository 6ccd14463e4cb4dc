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

}  // namespace inkmat
