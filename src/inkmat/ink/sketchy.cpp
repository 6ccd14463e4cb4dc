// Iso-lines (marching squares) and loose-and-sketchy strokes (sketchy.h).
#include <inkmat/ink/sketchy.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>


#include <inkmat/core/blur.h>
#include <inkmat/core/hash.h>

namespace inkmat {

namespace {

// Value at pixel (x, y) with a border outside the image that lies below every level, so that
// curves touching the border close.
double value(const Image& m, int x, int y) {
  if (x < 0 || y < 0 || x >= m.width() || y >= m.height()) return -1e300;
  return m.at(x, y);
}

struct Segment {
  long long a, b;  // edge ids
};

// Crossing point on an edge id. Horizontal edge (x, y)-(x+1, y): id 2 k; vertical (x, y)-(x, y+1): 2 k + 1,
// k = (y + 1) * (W + 2) + (x + 1) on the padded grid.
struct Grid {
  int w, h;
  long long id(int x, int y, bool vertical) const {
    return 2 * (static_cast<long long>(y + 1) * (w + 2) + (x + 1)) + (vertical ? 1 : 0);
  }
};

}  // namespace

std::vector<Polyline> iso_lines(const Image& map, double level, double min_length_px) {
  const int w = map.width(), h = map.height();
  if (w == 0 || h == 0) return {};
  const Grid grid{w, h};
  std::unordered_map<long long, Vec2> point;
  std::vector<Segment> segments;
  const auto crossing = [&](int x0, int y0, int x1, int y1) {
    const bool vertical = x0 == x1;
    const long long id = grid.id(std::min(x0, x1), std::min(y0, y1), vertical);
    if (!point.count(id)) {
      const double v0 = value(map, x0, y0), v1 = value(map, x1, y1);
      double t = 0.5;
      // Against the outside border the curve runs along the image edge, halfway between the
      // last pixel centre and the padding.
      if (v0 > -1e299 && v1 > -1e299 && v1 != v0) t = std::clamp((level - v0) / (v1 - v0), 0.0, 1.0);
      point[id] = {x0 + 0.5 + t * (x1 - x0), y0 + 0.5 + t * (y1 - y0)};
    }
    return id;
  };
  // Cells between the centres of pixels (x, y) .. (x+1, y+1), over the padded grid.
  for (int y = -1; y < h; ++y)
    for (int x = -1; x < w; ++x) {
      const bool a = value(map, x, y) > level, b = value(map, x + 1, y) > level;
      const bool c = value(map, x + 1, y + 1) > level, d = value(map, x, y + 1) > level;
      const int code = (a ? 1 : 0) | (b ? 2 : 0) | (c ? 4 : 0) | (d ? 8 : 0);
      if (code == 0 || code == 15) continue;
      const auto top = [&] { return crossing(x, y, x + 1, y); };
      const auto right = [&] { return crossing(x + 1, y, x + 1, y + 1); };
      const auto bottom = [&] { return crossing(x, y + 1, x + 1, y + 1); };
      const auto left = [&] { return crossing(x, y, x, y + 1); };
      switch (code) {
        case 1: case 14: segments.push_back({left(), top()}); break;
        case 2: case 13: segments.push_back({top(), right()}); break;
        case 3: case 12: segments.push_back({left(), right()}); break;
        case 4: case 11: segments.push_back({right(), bottom()}); break;
        case 6: case 9: segments.push_back({top(), bottom()}); break;
        case 7: case 8: segments.push_back({left(), bottom()}); break;
        case 5: segments.push_back({left(), top()}); segments.push_back({right(), bottom()}); break;   // saddles:
        case 10: segments.push_back({top(), right()}); segments.push_back({left(), bottom()}); break;  // split apart
        default: break;
      }
    }
  // Link segments through their shared crossings (each crossing joins at most two segments).
  std::unordered_map<long long, std::vector<std::size_t>> at;
  for (std::size_t i = 0; i < segments.size(); ++i) {
    at[segments[i].a].push_back(i);
    at[segments[i].b].push_back(i);
  }
  std::vector<bool> used(segments.size(), false);
  std::vector<Polyline> lines;
  const auto walk = [&](std::size_t s, long long from, std::vector<long long>& ids) {
    long long cur = from;
    while (true) {
      used[s] = true;
      const long long next = segments[s].a == cur ? segments[s].b : segments[s].a;
      ids.push_back(next);
      std::size_t found = segments.size();
      for (std::size_t t : at[next])
        if (!used[t]) { found = t; break; }
      if (found == segments.size()) return;
      s = found;
      cur = next;
    }
  };
  // Open chains first (ends with one segment), then cycles; in segment order: deterministic.
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t i = 0; i < segments.size(); ++i) {
      if (used[i]) continue;
      long long start = segments[i].a;
      if (pass == 0) {
        if (at[segments[i].a].size() == 1) start = segments[i].a;
        else if (at[segments[i].b].size() == 1) start = segments[i].b;
        else continue;
      }
      std::vector<long long> ids{start};
      walk(i, start, ids);
      Polyline l;
      l.closed = ids.size() > 2 && ids.front() == ids.back();
      if (l.closed) ids.pop_back();
      for (long long id : ids) l.points.push_back(point[id]);
      if (polyline_length(l) >= min_length_px) lines.push_back(std::move(l));
    }
  return lines;
}

std::vector<Polyline> object_contour(const Image& mask, double min_length_px) {
  if (mask.empty()) return {};
  // Nothing outside the frame: an object cut by the frame is closed along it.
  Image soft = Image::gray(mask.width(), mask.height());
  gaussian_blur_plane(mask.plane(0), soft.plane(0), soft.width(), soft.height(), 1.0, {BlurBorder::zero});
  return iso_lines(soft, 0.5, min_length_px);
}

std::vector<Polyline> object_and_occluding_contours(const Image& mask, const Image& normals, double min_length_px,
                                                    double crease_deg) {
  if (mask.empty() || normals.width() != mask.width() || normals.height() != mask.height() || normals.channels() < 3)
    return object_contour(mask, min_length_px);
  const int w = mask.width(), h = mask.height();
  const double cos_crease = std::cos(crease_deg * 3.14159265358979323846 / 180);
  Image cut = mask;
  const auto normal = [&](int x, int y) { return Vec3{normals.at(x, y, 0), normals.at(x, y, 1), normals.at(x, y, 2)}; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (mask.at(x, y) < 0.5f) continue;
      const Vec3 n = normal(x, y);
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}}) {
        const int qx = x + dx, qy = y + dy;
        if (qx >= w || qy >= h || mask.at(qx, qy) < 0.5f) continue;
        const Vec3 m = normal(qx, qy);
        if (dot(n, m) < cos_crease && std::min(n.z, m.z) < 0.5) {
          cut.at(x, y) = 0;
          cut.at(qx, qy) = 0;
        }
      }
    }
  }
  return object_contour(cut, min_length_px);
}

namespace {

struct Arc {
  std::vector<Vec2> p;
  std::vector<double> s;  // cumulative length
  bool closed = false;
  double total() const { return s.empty() ? 0 : s.back(); }
  // Position and unit tangent at arc length t (extrapolated beyond the ends of open curves,
  // wrapped around closed ones).
  std::pair<Vec2, Vec2> at(double t) const {
    const double L = total();
    if (closed && L > 0) t = std::fmod(std::fmod(t, L) + L, L);
    std::size_t i = static_cast<std::size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin());
    i = std::clamp<std::size_t>(i, 1, p.size() - 1);
    const Vec2 d = p[i] - p[i - 1];
    const double len = std::max(1e-12, s[i] - s[i - 1]);
    const Vec2 tangent = d * (1.0 / len);
    return {p[i - 1] + tangent * (t - s[i - 1]), tangent};
  }
};

Arc make_arc(const Polyline& l) {
  Arc a;
  a.closed = l.closed;
  a.p = l.points;
  if (l.closed && !a.p.empty()) a.p.push_back(a.p.front());
  a.s.assign(a.p.size(), 0.0);
  for (std::size_t i = 1; i < a.p.size(); ++i) a.s[i] = a.s[i - 1] + length(a.p[i] - a.p[i - 1]);
  return a;
}

}  // namespace

std::vector<Polyline> sketchy_strokes(const std::vector<Polyline>& curves, const SketchyOptions& o, std::uint64_t seed) {
  std::vector<Polyline> out;
  std::uint64_t counter = 0;
  const auto rnd = [&] { return unit_double(mix64(seed * 0x9E3779B97F4A7C15ULL + ++counter)); };  // [0, 1)
  for (const Polyline& c : curves) {
    if (c.points.size() < 2) continue;
    const Arc arc = make_arc(c);
    const double L = arc.total();
    if (!(L > 0)) continue;
    // Long curves are drawn in overlapping pieces, as a hand would lift the pen.
    const int pieces = std::max(1, static_cast<int>(std::ceil(L / o.max_stroke_px)));
    const double piece = L / pieces;
    for (int k = 0; k < pieces; ++k)
      for (int s = 0; s < o.strokes; ++s) {
        const double phase = 2 * kPi * rnd(), phase2 = 2 * kPi * rnd();
        const double amplitude = o.jitter_px * (0.5 + 0.5 * rnd());
        const double offset = c.closed ? piece * (rnd() - 0.5) * 0.5 : 0.0;  // where a closed stroke starts
        const double t0 = k * piece + offset - o.overshoot_px * (2 * rnd() - 1) + (k > 0 ? -0.1 * piece : 0.0);
        const double t1 = (k + 1) * piece + offset + o.overshoot_px * (2 * rnd() - 1) + (k + 1 < pieces ? 0.1 * piece : 0.0);
        if (t1 <= t0) continue;
        Polyline stroke;
        const int n = std::max(2, static_cast<int>(std::ceil((t1 - t0) / 2.0)) + 1);  // a point every ~2 px
        for (int i = 0; i < n; ++i) {
          const double t = t0 + (t1 - t0) * i / (n - 1);
          const auto [pos, tangent] = arc.at(t);
          const Vec2 normal{-tangent.y, tangent.x};
          const double u = 2 * kPi * t / o.wobble_period_px;
          const double side = amplitude * (std::sin(u + phase) + 0.35 * std::sin(2.3 * u + phase2)) / 1.35;
          stroke.points.push_back(pos + normal * side);
        }
        out.push_back(std::move(stroke));
      }
  }
  return out;
}

}  // namespace inkmat
