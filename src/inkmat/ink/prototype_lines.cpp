// Paper §5.1: prototype lines from feature lines (prototype_lines.h).
#include <inkmat/ink/prototype_lines.h>

#include <algorithm>
#include <cmath>

namespace inkmat {

namespace {

double arc_length(const std::vector<Vec2>& p, std::size_t a, std::size_t b) {
  double s = 0;
  for (std::size_t i = a + 1; i <= b; ++i) s += length(p[i] - p[i - 1]);
  return s;
}

// Absolute turning summed over a window of +-half samples around each vertex.
std::vector<double> window_turning(const std::vector<Vec2>& p, int half) {
  const std::size_t n = p.size();
  std::vector<double> turn(n, 0.0), out(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 a = p[i] - p[i - 1], b = p[i + 1] - p[i];
    turn[i] = std::abs(std::atan2(a.x * b.y - a.y * b.x, dot(a, b)));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= static_cast<std::size_t>(half) ? i - static_cast<std::size_t>(half) : 0;
    const std::size_t hi = std::min(n - 1, i + static_cast<std::size_t>(half));
    for (std::size_t j = lo; j <= hi; ++j) out[i] += turn[j];
  }
  return out;
}

Polyline piece(const std::vector<Vec2>& p, std::size_t a, std::size_t b) {
  Polyline l;
  l.points.assign(p.begin() + static_cast<std::ptrdiff_t>(a), p.begin() + static_cast<std::ptrdiff_t>(b) + 1);
  return l;
}

// Recursive split at the sharpest turn above the threshold (low-curvature segments).
void split_at_corners(const std::vector<Vec2>& p, const std::vector<double>& turning, std::size_t a, std::size_t b,
                      double threshold, int guard, std::vector<Polyline>& out) {
  std::size_t best = a;
  double best_turn = -1;
  for (std::size_t i = a + 1; i < b; ++i)
    if (turning[i] > best_turn) { best_turn = turning[i]; best = i; }
  if (best_turn <= threshold || guard <= 0 || b - a < 4) {
    out.push_back(piece(p, a, b));
    return;
  }
  split_at_corners(p, turning, a, best, threshold, guard - 1, out);
  split_at_corners(p, turning, best, b, threshold, guard - 1, out);
}

double angle_distance_mod_pi(double a, double b) {
  double d = std::fmod(std::abs(a - b), kPi);
  return std::min(d, kPi - d);
}

}  // namespace

double chord_orientation(const Polyline& line) {
  if (line.points.size() < 2) return 0;
  const Vec2 d = line.points.back() - line.points.front();
  if (length(d) <= 0) return 0;
  double a = std::atan2(-d.y, d.x);  // y down -> counter-clockwise with y up
  a = std::fmod(a + kPi, kPi);
  return a >= kPi ? 0 : a;
}

std::vector<Polyline> prototype_lines(const std::vector<Polyline>& feature_lines,
                                      const std::vector<double>& dominant, double roughness_px,
                                      double resolution_px, double scale, const PrototypeOptions& o) {
  const double min_length = o.length_fraction * resolution_px;
  const double sigma_px = 0.5 * std::max(0.0, roughness_px) * scale;  // drawing px
  // The turning window is at most omega_length / 4, and when it is capped the sampling step
  // shrinks with it (the window keeps its number of samples): the selection then scales with
  // the drawing, a 256 px drawing picking the segments a 512 px one does, at half size. A fixed
  // 6 px window at 1 px samples spans twice as much of each shape at 256 px, and split a weave's
  // thread outlines (a pitch is about 2 omega_length) into pieces shorter than omega_length.
  const double step = o.turn_window_px > 0 ? std::min(1.0, 0.25 * min_length / o.turn_window_px) : 1.0;
  const int half = std::max(1, static_cast<int>(std::lround(0.5 * o.turn_window_px)));
  std::vector<Polyline> segments;
  for (const Polyline& f : feature_lines) {
    std::vector<Vec2> scaled;
    scaled.reserve(f.points.size());
    for (const Vec2& q : f.points) scaled.push_back(q * scale);
    std::vector<Vec2> p = resample_polyline(scaled, f.closed, step);
    if (sigma_px / step >= 0.3) p = smooth_polyline(p, f.closed, sigma_px / step);
    if (f.closed && !p.empty()) p.push_back(p.front());  // the turning and the cuts run once round
    if (p.size() < 3 || arc_length(p, 0, p.size() - 1) < min_length) continue;
    const std::vector<double> turning = window_turning(p, half);
    if (!dominant.empty()) {
      split_at_corners(p, turning, 0, p.size() - 1, o.split_turn_rad, 64, segments);
    } else {
      // Cut out straight runs (at least half of omega_length); the pieces between them bend.
      const std::size_t n = p.size();
      std::vector<bool> cut(n, false);
      for (std::size_t i = 0; i < n;) {
        if (turning[i] >= o.straight_turn_rad) { ++i; continue; }
        std::size_t j = i;
        while (j + 1 < n && turning[j + 1] < o.straight_turn_rad) ++j;
        if (arc_length(p, i, j) >= 0.5 * min_length)
          for (std::size_t k = i; k <= j; ++k) cut[k] = true;
        i = j + 1;
      }
      for (std::size_t i = 0; i < n;) {
        if (cut[i]) { ++i; continue; }
        std::size_t j = i;
        while (j + 1 < n && !cut[j + 1]) ++j;
        if (j > i) segments.push_back(piece(p, i, j));
        i = j + 1;
      }
    }
  }
  std::vector<Polyline> kept;
  std::vector<std::pair<double, std::size_t>> alignment;  // for the fallback
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Polyline& s = segments[i];
    if (polyline_length(s) < min_length) continue;
    if (dominant.empty()) {
      kept.push_back(s);
      continue;
    }
    // Low curvature overall too (a circle has no corner to split at, and no orientation).
    const double chord = length(s.points.back() - s.points.front());
    if (chord < o.min_straightness * polyline_length(s)) continue;
    double best = kPi;
    for (double d : dominant) best = std::min(best, angle_distance_mod_pi(chord_orientation(s), d));
    if (best <= o.angle_tolerance_rad) kept.push_back(s);
    alignment.emplace_back(best, i);
  }
  if (!dominant.empty() && kept.empty() && !alignment.empty()) {
    std::stable_sort(alignment.begin(), alignment.end());
    for (std::size_t k = 0; k < alignment.size() && k < static_cast<std::size_t>(o.fallback_count); ++k)
      kept.push_back(segments[alignment[k].second]);
  }
  return kept;
}

}  // namespace inkmat
