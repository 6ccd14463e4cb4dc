#include <inkmat/core/polyline.h>

namespace inkmat {

double polyline_length(const std::vector<Vec2>& points, bool closed) {
  double len = 0;
  for (std::size_t i = 1; i < points.size(); ++i) len += length(points[i] - points[i - 1]);
  if (closed && points.size() > 1) len += length(points.front() - points.back());
  return len;
}

}  // namespace inkmat
