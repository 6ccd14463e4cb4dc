#include <inkmat/core/polyline.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace inkmat {

double polyline_length(const std::vector<Vec2>& points, bool closed) {
  double len = 0;
  for (std::size_t i = 1; i < points.size(); ++i) len += length(points[i] - points[i - 1]);
  if (closed && points.size() > 1) len += length(points.front() - points.back());
  return len;
}

std::vector<Vec2> resample_polyline(const std::vector<Vec2>& points, bool closed, double spacing, Spacing rule) {
  if (points.size() < 2 || !(spacing > 0)) return points;
  std::vector<Vec2> p = points;
  if (closed) p.push_back(points.front());
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + length(p[i] - p[i - 1]);
  const double total = s.back();
  const double steps = total / spacing;
  const int segments = std::max(1, static_cast<int>(rule == Spacing::nearest ? std::lround(steps) : std::ceil(steps)));
  const int count = closed ? segments : segments + 1;
  std::vector<Vec2> out;
  out.reserve(static_cast<std::size_t>(count));
  std::size_t j = 0;
  for (int i = 0; i < count; ++i) {
    const double target = total * i / segments;
    while (j + 2 < p.size() && s[j + 1] < target) ++j;
    const double seg = s[j + 1] - s[j];
    const double t = seg > 0 ? std::clamp((target - s[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + (p[j + 1] - p[j]) * t);
  }
  if (!closed) out.back() = p.back();
  return out;
}

std::vector<Vec2> subdivide_polyline(const std::vector<Vec2>& points, double max_step) {
  std::vector<Vec2> out;
  if (points.empty()) return out;
  out.push_back(points.front());
  for (std::size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i - 1], b = points[i];
    const double len = std::hypot(b.x - a.x, b.y - a.y);
    const int n = std::max(1, static_cast<int>(std::ceil(len / max_step)));
    for (int k = 1; k <= n; ++k) {
      const double t = static_cast<double>(k) / n;
      out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
    }
  }
  return out;
}

std::vector<Vec2> smooth_polyline(const std::vector<Vec2>& p, bool closed, double sigma) {
  const int n = static_cast<int>(p.size());
  if (sigma <= 0 || n < 3) return p;
  int radius = static_cast<int>(std::ceil(3 * sigma));
  if (!closed) radius = std::min(radius, n - 1);
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double ksum = 0;
  for (int d = -radius; d <= radius; ++d) {
    const double v = std::exp(-0.5 * d * d / (sigma * sigma));
    kernel[static_cast<std::size_t>(d + radius)] = v;
    ksum += v;
  }
  auto at = [&](int i) -> Vec2 {
    if (closed) return p[static_cast<std::size_t>(((i % n) + n) % n)];
    if (i < 0) return p[0] * 2.0 - p[static_cast<std::size_t>(-i)];
    if (i >= n) return p[static_cast<std::size_t>(n - 1)] * 2.0 - p[static_cast<std::size_t>(2 * (n - 1) - i)];
    return p[static_cast<std::size_t>(i)];
  };
  std::vector<Vec2> out(p.size());
  for (int i = 0; i < n; ++i) {
    Vec2 acc{0, 0};
    for (int d = -radius; d <= radius; ++d) acc += at(i + d) * kernel[static_cast<std::size_t>(d + radius)];
    out[static_cast<std::size_t>(i)] = acc * (1.0 / ksum);
  }
  return out;
}

std::vector<Vec2> simplify_polyline(const std::vector<Vec2>& points, bool closed, double tolerance) {
  if (!(tolerance > 0) || points.size() <= 2) return points;
  std::vector<cv::Point2f> in;  // approxPolyDP takes int or float points
  in.reserve(points.size());
  for (const Vec2& p : points) in.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  std::vector<cv::Point2f> simplified;
  cv::approxPolyDP(in, simplified, tolerance, closed);
  std::vector<Vec2> out;
  out.reserve(simplified.size());
  for (const auto& q : simplified) out.push_back({static_cast<double>(q.x), static_cast<double>(q.y)});
  return out;
}

}  // namespace inkmat
