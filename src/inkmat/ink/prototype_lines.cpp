// Paper §5.1: prototype lines from feature lines (prototype_lines.h).
#include <inkmat/ink/prototype_lines.h>

#include <algorithm>
#include <cmath>

namespace inkmat {

namespace {

// Resampled at `spacing` along the arc (closed lines come back to their start).
std::vector<Vec2> resample(const Polyline& line, double scale, double spacing) {
  std::vector<Vec2> pts;
  for (const Vec2& p : line.points) pts.push_back(p * scale);
  if (line.closed && !pts.empty()) pts.push_back(pts.front());
  std::vector<Vec2> out;
  if (pts.empty()) return out;
  out.push_back(pts[0]);
  double carry = 0;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec2 a = pts[i - 1], b = pts[i];
    const double len = length(b - a);
    if (len <= 0) continue;
    double t = spacing - carry;
    while (t <= len) {
      out.push_back(a + (b - a) * (t / len));
      t += spacing;
    }
    carry = len - (t - spacing);
  }
  if (length(out.back() - pts.back()) > 1e-9 && !line.closed) out.push_back(pts.back());
  return out;
}

// Gaussian smoothing of positions along the line, sigma in samples; ends are kept.
std::vector<Vec2> smooth(const std::vector<Vec2>& pts, double sigma, bool closed) {
  if (sigma < 0.3 || pts.size() < 3) return pts;
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
  for (int i = -r; i <= r; ++i) k[static_cast<std::size_t>(i + r)] = std::exp(-0.5 * i * i / (sigma * sigma));
  const int n = static_cast<int>(pts.size());
  std::vector<Vec2> out(pts.size());
  for (int i = 0; i < n; ++i) {
    Vec2 sum{0, 0};
    double wsum = 0;
    for (int j = -r; j <= r; ++j) {
      int q = i + j;
      if (closed) q = ((q % n) + n) % n;
      else if (q < 0 || q >= n) continue;
      const double w = k[static_cast<std::size_t>(j + r)];
      sum += pts[static_cast<std::size_t>(q)] * w;
      wsum += w;
    }
    out[static_cast<std::size_t>(i)] = sum * (1.0 / wsum);
  }
  if (!closed) {
    out.front() = pts.front();
    out.back() = pts.back();
  }
  return out;
}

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
    std::vector<Vec2> p = smooth(resample(f, scale, step), sigma_px / step, f.closed);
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
