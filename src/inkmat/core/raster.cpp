// Union-of-discs and round-capped-stroke rasterisation: 8x8 supersampling with a 64-bit sample
// mask per pixel, so overlaps count once.
#include <inkmat/core/raster.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

// Rows are rasterised in bands of kBand, in parallel; each item (a dot, a segment) is listed
// in every band its rows [ya, yb] touch, so that a band's OR of sample masks is order-free.
constexpr int kBand = 32;
template <typename RowSpan>  // bool(std::size_t i, int& ya, int& yb): false to skip item i
std::vector<std::vector<std::uint32_t>> items_by_band(std::size_t count, int height, RowSpan row_span) {
  std::vector<std::vector<std::uint32_t>> by_band(static_cast<std::size_t>((height + kBand - 1) / kBand));
  for (std::size_t i = 0; i < count; ++i) {
    int ya = 0, yb = -1;
    if (!row_span(i, ya, yb)) continue;
    ya = std::max(0, ya), yb = std::min(height - 1, yb);
    for (int b = ya / kBand; b <= yb / kBand && ya <= yb; ++b) by_band[static_cast<std::size_t>(b)].push_back(static_cast<std::uint32_t>(i));
  }
  return by_band;
}

}  // namespace

Image rasterize_dots(const std::vector<Vec2>& centres, double diameter_px, int width, int height) {
  Image out = Image::gray(std::max(0, width), std::max(0, height));
  if (out.empty() || centres.empty() || !(diameter_px > 0)) return out;
  const double r = 0.5 * diameter_px, r2 = r * r;
  constexpr int S = 8;
  const int band = kBand;
  const int bands = (height + band - 1) / band;
  const auto by_band = items_by_band(centres.size(), height, [&](std::size_t i, int& ya, int& yb) {
    const Vec2 c = centres[i];
    if (!std::isfinite(c.x) || !std::isfinite(c.y) || c.x + r < 0 || c.x - r > width) return false;
    ya = static_cast<int>(std::floor(c.y - r)), yb = static_cast<int>(std::floor(c.y + r));
    return true;
  });
  parallel_for(static_cast<std::size_t>(bands), 1, [&](std::size_t b0, std::size_t b1, int) {
    std::vector<std::uint64_t> mask;
    for (std::size_t b = b0; b < b1; ++b) {
      const int y0 = static_cast<int>(b) * band, y1 = std::min(height, y0 + band);
      mask.assign(static_cast<std::size_t>(y1 - y0) * width, 0);
      for (std::uint32_t i : by_band[b]) {
        const Vec2 c = centres[i];
        const int ya = std::max(y0, static_cast<int>(std::floor(c.y - r)));
        const int yb = std::min(y1 - 1, static_cast<int>(std::floor(c.y + r)));
        for (int y = ya; y <= yb; ++y) {
          for (int sy = 0; sy < S; ++sy) {
            const double yy = y + (sy + 0.5) / S - c.y;
            const double h2 = r2 - yy * yy;
            if (h2 < 0) continue;
            const double hw = std::sqrt(h2);
            // Subsample columns with centre in [c.x - hw, c.x + hw]: index j = x*S + sx, centre (j + 0.5)/S.
            const long ja = std::max(0L, static_cast<long>(std::ceil((c.x - hw) * S - 0.5)));
            const long jb = std::min(static_cast<long>(width) * S - 1, static_cast<long>(std::floor((c.x + hw) * S - 0.5)));
            if (ja > jb) continue;
            std::uint64_t* row = mask.data() + static_cast<std::size_t>(y - y0) * width;
            const int shift = sy * S;
            for (long x = ja / S; x <= jb / S; ++x) {
              const long lo = std::max(ja, x * S) - x * S, hi = std::min(jb, x * S + S - 1) - x * S;
              const std::uint64_t bits = ((hi - lo + 1 >= 8) ? 0xFFull : (((1ull << (hi - lo + 1)) - 1) << lo));
              row[x] |= bits << shift;
            }
          }
        }
      }
      float* dst = out.plane(0) + static_cast<std::size_t>(y0) * width;
      for (std::size_t k = 0; k < mask.size(); ++k) dst[k] = static_cast<float>(std::popcount(mask[k])) / 64.0f;
    }
  });
  return out;
}

namespace {

// The x-interval [*lo, *hi] where the horizontal line at height yy meets the capsule of radius
// r around segment ab (a convex set, so one interval: the union of the two end discs' and the
// rectangle's); false when they do not meet.
bool capsule_row(const Vec2& a, const Vec2& b, double r, double yy, double* lo, double* hi) {
  double l = std::numeric_limits<double>::infinity(), h = -l;
  for (const Vec2& c : {a, b}) {
    const double dy = yy - c.y, s2 = r * r - dy * dy;
    if (s2 < 0) continue;
    const double s = std::sqrt(s2);
    l = std::min(l, c.x - s);
    h = std::max(h, c.x + s);
  }
  const Vec2 ab = b - a;
  const double len = length(ab);
  if (len > 0) {
    const double dx = ab.x / len, dy = ab.y / len, ey = yy - a.y;
    // Along the segment: 0 <= (x - a.x) dx + ey dy <= len.
    double rl = -std::numeric_limits<double>::infinity(), rr = -rl;
    bool empty = false;
    auto clip = [&](double coef, double offset, double lower, double upper) {  // lower <= coef x' + offset <= upper
      if (coef == 0) {
        empty = empty || offset < lower || offset > upper;
        return;
      }
      double p = (lower - offset) / coef, q = (upper - offset) / coef;
      if (p > q) std::swap(p, q);
      rl = std::max(rl, p);
      rr = std::min(rr, q);
    };
    clip(dx, ey * dy, 0, len);
    clip(-dy, ey * dx, -r, r);  // across: |-(x - a.x) dy + ey dx| <= r
    if (!empty && rl <= rr) {
      l = std::min(l, a.x + rl);
      h = std::max(h, a.x + rr);
    }
  }
  if (!(l <= h)) return false;
  *lo = l;
  *hi = h;
  return true;
}

}  // namespace

Image rasterize_strokes(const std::vector<Polyline>& lines, double width_px, int width, int height) {
  Image out = Image::gray(std::max(0, width), std::max(0, height));
  if (out.empty() || lines.empty() || !(width_px > 0) || !std::isfinite(width_px)) return out;
  const double r = 0.5 * width_px;
  constexpr int S = 8;
  struct Segment {
    Vec2 a, b;
  };
  std::vector<Segment> segments;
  auto finite = [](const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  for (const Polyline& line : lines) {
    const std::vector<Vec2>& p = line.points;
    if (p.size() == 1 && finite(p[0])) segments.push_back({p[0], p[0]});
    for (std::size_t i = 0; i + 1 < p.size(); ++i)
      if (finite(p[i]) && finite(p[i + 1])) segments.push_back({p[i], p[i + 1]});
    if (line.closed && p.size() > 2 && finite(p.back()) && finite(p.front())) segments.push_back({p.back(), p.front()});
  }
  const int band = kBand;
  const int bands = (height + band - 1) / band;
  const auto by_band = items_by_band(segments.size(), height, [&](std::size_t i, int& ya, int& yb) {
    const Segment& sg = segments[i];
    const double ylo = std::min(sg.a.y, sg.b.y) - r, yhi = std::max(sg.a.y, sg.b.y) + r;
    const double xlo = std::min(sg.a.x, sg.b.x) - r, xhi = std::max(sg.a.x, sg.b.x) + r;
    if (yhi < 0 || ylo > height || xhi < 0 || xlo > width) return false;
    ya = static_cast<int>(std::floor(ylo)), yb = static_cast<int>(std::floor(yhi));
    return true;
  });
  parallel_for(static_cast<std::size_t>(bands), 1, [&](std::size_t b0, std::size_t b1, int) {
    std::vector<std::uint64_t> mask;
    for (std::size_t b = b0; b < b1; ++b) {
      const int y0 = static_cast<int>(b) * band, y1 = std::min(height, y0 + band);
      mask.assign(static_cast<std::size_t>(y1 - y0) * width, 0);
      for (std::uint32_t i : by_band[b]) {
        const Segment& s = segments[i];
        const int ya = std::max(y0, static_cast<int>(std::floor(std::min(s.a.y, s.b.y) - r)));
        const int yb = std::min(y1 - 1, static_cast<int>(std::floor(std::max(s.a.y, s.b.y) + r)));
        for (int y = ya; y <= yb; ++y) {
          std::uint64_t* row = mask.data() + static_cast<std::size_t>(y - y0) * width;
          for (int sy = 0; sy < S; ++sy) {
            double lo, hi;
            if (!capsule_row(s.a, s.b, r, y + (sy + 0.5) / S, &lo, &hi)) continue;
            // Subsample columns j = x S + sx with centre (j + 0.5) / S in [lo, hi): half-open, so
            // that a stroke whose edges fall on subsample centres is not one sample too wide.
            lo = std::max(lo, -1.0);
            hi = std::min(hi, width + 1.0);
            const long ja = std::max(0L, static_cast<long>(std::ceil(lo * S - 0.5)));
            const long jb = std::min(static_cast<long>(width) * S - 1, static_cast<long>(std::ceil(hi * S - 0.5)) - 1);
            if (ja > jb) continue;
            const int shift = sy * S;
            for (long x = ja / S; x <= jb / S; ++x) {
              const long l = std::max(ja, x * S) - x * S, h = std::min(jb, x * S + S - 1) - x * S;
              const std::uint64_t bits = (h - l + 1 >= 8) ? 0xFFull : (((1ull << (h - l + 1)) - 1) << l);
              row[x] |= bits << shift;
            }
          }
        }
      }
      float* dst = out.plane(0) + static_cast<std::size_t>(y0) * width;
      for (std::size_t k = 0; k < mask.size(); ++k) dst[k] = static_cast<float>(std::popcount(mask[k])) / 64.0f;
    }
  });
  return out;
}

}  // namespace inkmat
