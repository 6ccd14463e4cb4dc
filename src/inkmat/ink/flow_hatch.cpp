// Flow hatching (flow_hatch.h): the measured tone table, evenly spaced streamlines per family,
// staggered and tapered ends, the prototypes' wiggle, and the tone correction.
#include <inkmat/ink/flow_hatch.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>

#include <inkmat/core/error.h>
#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/smooth.h>
#include <inkmat/core/vec.h>
#include <inkmat/ink/point_grid.h>
#include <inkmat/core/blur.h>
#include <inkmat/core/raster.h>

namespace inkmat {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// The tone table.

constexpr int kLevels = 48;

// The coverage of one family of the real pen's lines at coverage c (spacing pen / c), measured:
// parallel lines rasterised (exact area, rasterize_strokes) on a swatch and averaged over a
// whole number of periods across them (fractional rows weighted), so that nothing but the pen's
// own footprint and the lines' overlap (spacings under a pen) is measured.
double measured_family_coverage(double pen, double c) {
  if (!(c > 0)) return 0;
  const double s = pen / c;
  const int periods = std::max(2, static_cast<int>(std::ceil(48 / s)));
  const double span = periods * s;
  const int margin = static_cast<int>(std::ceil(pen)) + 2;
  const int W = 16, H = static_cast<int>(std::ceil(span)) + 2 * margin;
  std::vector<Polyline> lines;
  for (double y = margin - s; y <= H + s; y += s) lines.push_back({{Vec2{-4.0 * pen, y}, Vec2{W + 4.0 * pen, y}}, false});
  const Image cov = rasterize_strokes(lines, pen, W, H);
  double sum = 0;
  const double y0 = margin, y1 = margin + span;
  for (int y = static_cast<int>(std::floor(y0)); y < static_cast<int>(std::ceil(y1)); ++y) {
    const double weight = std::min(y1, y + 1.0) - std::max(y0, static_cast<double>(y));
    double row = 0;
    for (int x = 0; x < W; ++x) row += static_cast<double>(cov.at(x, y));
    sum += weight * row / W;
  }
  return sum / span;
}

double combined(const std::array<double, 3>& c) { return 1 - (1 - c[0]) * (1 - c[1]) * (1 - c[2]); }

}  // namespace

std::array<double, 3> family_coverages_model(double coverage, int families, double min_spacing_pens) {
  std::array<double, 3> c{0, 0, 0};
  const double C = std::isfinite(coverage) ? std::clamp(coverage, 0.0, 1.0) : 0.0;
  families = std::clamp(families, 1, 3);
  const double lim = std::clamp(1 / min_spacing_pens, 1e-3, 1.0);
  double left = 1;  // paper not yet covered by the families before k
  for (int k = 0; k < families; ++k) {
    const double reach = 1 - left * (1 - lim);  // coverage with family k at its limit
    if (C <= reach || k == families - 1) {
      if (C <= reach) {
        c[static_cast<std::size_t>(k)] = std::max(0.0, 1 - (1 - C) / left);
        return c;
      }
      c[static_cast<std::size_t>(k)] = lim;
      break;
    }
    c[static_cast<std::size_t>(k)] = lim;
    left *= 1 - lim;
  }
  // Past the last family's limit the first family darkens on towards black, the others stay at
  // theirs: the first runs along the field (iso-tones, the grain), so its lines need not end
  // as the tone deepens, where crossing lines would have to (every change of a family's
  // spacing along its lines ends lines).
  double others = 1;
  for (int k = 1; k < families; ++k) others *= 1 - c[static_cast<std::size_t>(k)];
  c[0] = std::clamp(1 - (1 - C) / others, 0.0, 1.0);
  return c;
}

HatchToneTable::HatchToneTable(double pen_px, int families, double cross_angle_rad, double min_spacing_pens)
    : pen_(pen_px), families_(std::clamp(families, 1, 3)) {
  angles_ = {0.0, cross_angle_rad, 0.5 * kPi + 0.5 * cross_angle_rad};
  const double lim = std::clamp(1 / min_spacing_pens, 1e-3, 1.0);
  double left = 1;
  thresholds_ = {0.0, 1.0, 1.0};
  for (int k = 1; k < families_; ++k) {
    left *= 1 - lim;
    thresholds_[static_cast<std::size_t>(k)] = 1 - left;
  }
  levels_.resize(kLevels + 1);
  for (int j = 0; j <= kLevels; ++j) {
    Level& L = levels_[static_cast<std::size_t>(j)];
    L.target = static_cast<double>(j) / kLevels;
    L.coverage = family_coverages_model(L.target, families_, min_spacing_pens);
    L.measured = combined(L.coverage);
  }
  // Measure each level's families on swatches of the real pen and scale them by what they
  // missed (or overshot), so that their combination reproduces the level: crossing families
  // at independent positions cover 1 - prod(1 - m_k).
  parallel_for(levels_.size(), 4, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t j = b; j < e; ++j) {
      Level& L = levels_[j];
      if (!(L.target > 0) || !(pen_ > 0)) continue;
      for (int it = 0; it < 3; ++it) {
        std::array<double, 3> m{0, 0, 0};
        for (std::size_t k = 0; k < 3; ++k) m[k] = measured_family_coverage(pen_, L.coverage[k]);
        L.measured = combined(m);
        if (std::abs(L.measured - L.target) < 1e-3 || L.target >= 0.999) break;
        for (std::size_t k = 0; k < 3; ++k)
          if (m[k] > 0) L.coverage[k] = std::clamp(L.coverage[k] * (L.target / L.measured), 0.0, 1.0);
      }
    }
  });
}

std::array<double, 3> HatchToneTable::coverages(double coverage) const {
  const double C = std::isfinite(coverage) ? std::clamp(coverage, 0.0, 1.0) : 0.0;
  const double g = C * kLevels;
  const int j = std::min(kLevels - 1, static_cast<int>(g));
  const double f = g - j;
  const Level &a = levels_[static_cast<std::size_t>(j)], &b = levels_[static_cast<std::size_t>(j + 1)];
  std::array<double, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) {
    // Below its threshold a family is not drawn; interpolate from 0 at the threshold itself.
    if (static_cast<int>(k) >= families_ || C <= thresholds_[k]) continue;
    const double ca = a.target <= thresholds_[k] ? 0.0 : a.coverage[k];
    c[k] = (1 - f) * ca + f * b.coverage[k];
  }
  return c;
}

std::array<double, 3> HatchToneTable::spacings(double coverage) const {
  const std::array<double, 3> c = coverages(coverage);
  std::array<double, 3> s{kInf, kInf, kInf};
  for (std::size_t k = 0; k < 3; ++k)
    if (c[k] > 0) s[k] = pen_ / c[k];
  return s;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Streamlines of one family.

struct Entry {
  float x, y, arc;
  std::uint32_t line;
};

// The traced points of one family.
class PointGrid {
 public:
  static constexpr double kCell = 6;
  PointGrid(int w, int h) : grid_(w, h, kCell) {}

  std::size_t add(const Entry& e) { return grid_.add({e.x, e.y}, e); }
  void pop(std::size_t c) { grid_.pop(c); }
  /// Whether a point lies within r of q, other than the points of `line` within `arc_gap` of
  /// `arc` along it.
  bool any_within(const Vec2& q, double r, std::uint32_t line, double arc, double arc_gap) const {
    const double r2 = r * r;
    return grid_.search(q, r, [&] { return r2; }, [&](const std::vector<Entry>& cell) {
      for (const Entry& e : cell) {
        const double ex = static_cast<double>(e.x) - q.x, ey = static_cast<double>(e.y) - q.y;
        if (ex * ex + ey * ey >= r2) continue;
        if (e.line == line && std::abs(static_cast<double>(e.arc) - arc) < arc_gap) continue;
        return true;
      }
      return false;
    });
  }

 private:
  BlockPointGrid<Entry> grid_;
};

struct Traced {
  std::vector<Vec2> points;      // the spine, seed in the middle
  bool interior_start = false, interior_end = false;
};

// Below this coverage a family's lines stop getting sparser: they are laid out at its spacing
// and thinned by priority instead (hatch_flow), so that the family fades in and out gradually.
// Family 0 fades into paper white from 12 pens; the others into the family before them from 8.
double family_fade_coverage(int family) { return family == 0 ? 1.0 / 12 : 1.0 / 8; }

// The chain of prototype deviations (lateral offset per px of arc, chord along the line).
std::vector<std::vector<double>> prepare_wiggles(const std::vector<Polyline>& prototypes) {
  std::vector<std::vector<double>> out;
  for (const Polyline& p : prototypes) {
    if (p.closed || p.points.size() < 2) continue;
    const Vec2 a = p.points.front(), chord = p.points.back() - a;
    const double L = length(chord);
    if (!(L >= 4) || !std::isfinite(L)) continue;
    const Vec2 e{chord.x / L, chord.y / L};
    // Lateral offset sampled every px along the chord (points projected; monotone enough for
    // the nearly straight tone prototypes).
    std::vector<double> du(static_cast<std::size_t>(std::ceil(L)) + 1, 0.0);
    std::vector<double> wsum(du.size(), 0.0);
    for (const Vec2& q : p.points) {
      const Vec2 d = q - a;
      const double along = d.x * e.x + d.y * e.y, across = -d.x * e.y + d.y * e.x;
      const int i = static_cast<int>(std::lround(along));
      if (i < 0 || i >= static_cast<int>(du.size())) continue;
      du[static_cast<std::size_t>(i)] += across;
      wsum[static_cast<std::size_t>(i)] += 1;
    }
    // Fill the samples no point fell on by linear interpolation.
    int last = -1;
    for (int i = 0; i < static_cast<int>(du.size()); ++i) {
      if (wsum[static_cast<std::size_t>(i)] > 0) {
        du[static_cast<std::size_t>(i)] /= wsum[static_cast<std::size_t>(i)];
        if (last >= 0)
          for (int k = last + 1; k < i; ++k)
            du[static_cast<std::size_t>(k)] = du[static_cast<std::size_t>(last)] + (du[static_cast<std::size_t>(i)] - du[static_cast<std::size_t>(last)]) * (k - last) / (i - last);
        last = i;
      }
    }
    du.front() = 0, du.back() = 0;
    out.push_back(std::move(du));
  }
  return out;
}

// The coverage under a point: the pixel containing it (clamped to the image), in [0, 1], 0
// where not finite.
double coverage_at(const Image& cov, const Vec2& p) {
  const int x = std::clamp(static_cast<int>(p.x), 0, cov.width() - 1), y = std::clamp(static_cast<int>(p.y), 0, cov.height() - 1);
  const double c = cov.at(x, y);
  return std::isfinite(c) ? std::clamp(c, 0.0, 1.0) : 0.0;
}

class FamilyTracer {
 public:
  FamilyTracer(const Image& cov, const Image& mask, const DirectionField& field, const HatchToneTable& table,
               const FlowHatchOptions& o, int family)
      : cov_(&cov), mask_(mask), field_(field), table_(table), o_(o), k_(family),
        angle_(table.family_angle(family)), W_(cov.width()), H_(cov.height()), grid_(W_, H_),
        state_(mix64(o.seed ^ mix64(0x666c6f77ULL + static_cast<std::uint64_t>(family)))) {
    const double white = o.white_spacing_px > 0 ? o.white_spacing_px : std::max(W_, H_);
    min_coverage_ = std::max(o.pen_width_px / white, 2e-3);
    fade_coverage_ = family_fade_coverage(family);
    step_ = std::clamp(std::isfinite(o.step_px) ? o.step_px : 1.0, 0.25, 4.0);
  }

  /// Traces lines where there is room, seeding first beside the lines already in `out` (a
  /// second run, with a corrected coverage, fills what the first left short).
  void run(std::vector<Traced>& out);
  void set_coverage(const Image& cov) { cov_ = &cov; }
  int seeds_tried = 0;

 private:
  double next() {
    state_ = mix64(state_);
    return unit_double(state_);
  }
  bool on_object(const Vec2& p) const {
    if (!(p.x >= 0 && p.y >= 0 && p.x < W_ && p.y < H_)) return false;
    return mask_.empty() || mask_.at(static_cast<int>(p.x), static_cast<int>(p.y)) >= 0.5f;
  }
  // This family's coverage at p.
  double family_coverage(const Vec2& p) const { return table_.coverages(coverage_at(*cov_, p))[static_cast<std::size_t>(k_)]; }
  Vec2 dir(const Vec2& p, const Vec2& prefer) const {
    return k_ == 0 ? field_.at(p, angle_, prefer) : field_.at_coarse(p, angle_, prefer);
  }
  // The layout's spacing: the family's, capped at its fade spacing (the priorities thin the
  // lines out below it, hatch_flow).
  double spacing(double c) const { return o_.pen_width_px / std::max(c, fade_coverage_); }

  bool seed_ok(const Vec2& s) const {
    if (!on_object(s)) return false;
    const double c = family_coverage(s);
    if (!(c > min_coverage_)) return false;
    return !grid_.any_within(s, 0.98 * spacing(c), std::numeric_limits<std::uint32_t>::max(), 0, 0);
  }
  // Traces one way from the seed; returns whether it ended inside the object.
  bool trace_half(const Vec2& seed, Vec2 heading, double sign, std::uint32_t id, std::vector<Vec2>& pts,
                  std::vector<std::size_t>& added);
  void trace_from(const Vec2& seed, std::vector<Traced>& out, std::deque<std::size_t>& queue);

  const Image* cov_;
  const Image& mask_;
  const DirectionField& field_;
  const HatchToneTable& table_;
  const FlowHatchOptions& o_;
  int k_;
  double angle_;
  int W_, H_;
  PointGrid grid_;
  std::uint64_t state_;
  double min_coverage_ = 0, fade_coverage_ = 0, step_ = 1;
};

bool FamilyTracer::trace_half(const Vec2& seed, Vec2 heading, double sign, std::uint32_t id,
                              std::vector<Vec2>& pts, std::vector<std::size_t>& added) {
  const double rho = o_.separation_ratio;
  const int max_steps = 4 * (W_ + H_);
  Vec2 p = seed;
  double arc = 0;
  for (int n = 0; n < max_steps; ++n) {
    const Vec2 d1 = dir(p, heading);
    const Vec2 mid = p + d1 * (0.5 * step_);
    const Vec2 d2 = dir(mid, d1);
    const Vec2 q = p + d2 * step_;
    if (!on_object(q)) return false;
    // A sharp turn is a singular point of the field: stop there (cos 30 degrees).
    if (d2.x * heading.x + d2.y * heading.y < 0.866) return true;
    const double c = family_coverage(q);
    if (!(c > min_coverage_)) return true;
    const double sep = spacing(c);
    arc += step_;
    const double signed_arc = sign * arc;
    if (grid_.any_within(q, rho * sep, id, signed_arc, 3 * sep)) return true;
    added.push_back(grid_.add({static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(signed_arc), id}));
    pts.push_back(q);
    p = q;
    heading = d2;
  }
  return true;
}

void FamilyTracer::trace_from(const Vec2& seed, std::vector<Traced>& out, std::deque<std::size_t>& queue) {
  ++seeds_tried;
  const std::uint32_t id = static_cast<std::uint32_t>(out.size());
  std::vector<std::size_t> added;
  added.push_back(grid_.add({static_cast<float>(seed.x), static_cast<float>(seed.y), 0.0f, id}));
  const Vec2 d0 = dir(seed, {0, 0});
  std::vector<Vec2> fwd, bwd;
  const bool end_in = trace_half(seed, d0, 1, id, fwd, added);
  const bool start_in = trace_half(seed, Vec2{-d0.x, -d0.y}, -1, id, bwd, added);
  const double len = step_ * static_cast<double>(fwd.size() + bwd.size());
  if (len < std::max(4 * o_.pen_width_px, spacing(family_coverage(seed)))) {
    for (auto it = added.rbegin(); it != added.rend(); ++it) grid_.pop(*it);
    return;
  }
  Traced t;
  t.points.reserve(fwd.size() + bwd.size() + 1);
  for (auto it = bwd.rbegin(); it != bwd.rend(); ++it) t.points.push_back(*it);
  t.points.push_back(seed);
  t.points.insert(t.points.end(), fwd.begin(), fwd.end());
  t.interior_start = start_in;
  t.interior_end = end_in;
  out.push_back(std::move(t));
  queue.push_back(out.size() - 1);
}

void FamilyTracer::run(std::vector<Traced>& out) {
  std::deque<std::size_t> queue;
  for (std::size_t i = 0; i < out.size(); ++i) queue.push_back(i);
  // The fill seeds: a grid every ~2 pens, shuffled.
  const double g = std::max(2.0, 2 * o_.pen_width_px);
  std::vector<Vec2> fill;
  for (double y = 0.5 * g; y < H_; y += g)
    for (double x = 0.5 * g; x < W_; x += g)
      if (on_object({x, y})) fill.push_back({x, y});
  for (std::size_t i = fill.size(); i > 1; --i) std::swap(fill[i - 1], fill[static_cast<std::size_t>(next() * static_cast<double>(i))]);
  std::size_t next_fill = 0;
  while (true) {
    while (!queue.empty()) {
      const std::size_t li = queue.front();
      queue.pop_front();
      // Seeds one local spacing to either side, every half spacing along the line.
      const std::vector<Vec2> pts = out[li].points;  // copy: out grows while seeding
      double since = kInf;
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const double c = family_coverage(pts[i]);
        if (!(c > min_coverage_)) continue;
        const double sep = spacing(c);
        since += step_;
        if (since < 0.5 * sep) continue;
        since = 0;
        const Vec2 t = pts[i + 1] - pts[i];
        const double tl = length(t);
        if (!(tl > 0)) continue;
        const Vec2 n{-t.y / tl, t.x / tl};
        for (double side : {1.0, -1.0}) {
          // The spacing at the midpoint between the line and its neighbour: read at the line
          // alone, a tone gradient across the lines would leave every next line one step short.
          const double mid = spacing(family_coverage(pts[i] + n * (0.5 * side * sep)));
          const Vec2 s = pts[i] + n * (side * (std::isfinite(mid) ? mid : sep));
          if (seed_ok(s)) trace_from(s, out, queue);
        }
      }
    }
    while (next_fill < fill.size() && !seed_ok(fill[next_fill])) ++next_fill;
    if (next_fill >= fill.size()) break;
    trace_from(fill[next_fill++], out, queue);
  }
}

// Evens out a family's spacing: Jobard-Lefer packs lines between separation_ratio and one
// spacing apart, so bands of a few lines sit too close or too far, which a viewer (and a blur
// of a few pens) sees as bands of tone. Each point moves across its line towards the middle of
// its two neighbours (the nearest points of other lines on either side, within 1.5 spacings
// and half a spacing along), two thirds of the way, the moves smoothed along the line (sigma
// 10 px), a few times. Lines keep their number and length; only gaps even out. Measured on the
// 1024² shaded sphere (one pass before each correction, three at the end): staircase energy
// 0.82 -> 0.57, MAE 0.029 -> 0.026, P95 0.073 -> 0.061. (Two and four passes: 0.54, for about
// twice the time.)
void relax_spacing(std::vector<Traced>& lines, const std::function<double(const Vec2&)>& spacing, int W, int H,
                   int iterations) {
  struct Ref {
    Vec2 p;
    std::uint32_t line;
  };
  for (int it = 0; it < iterations; ++it) {
    BlockPointGrid<Ref> grid(W, H, 6);
    for (std::size_t l = 0; l < lines.size(); ++l)
      for (const Vec2& p : lines[l].points) grid.add(p, {p, static_cast<std::uint32_t>(l)});
    std::vector<std::vector<double>> shift(lines.size());
    parallel_for(lines.size(), 16, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t l = b; l < e; ++l) {
        const std::vector<Vec2>& pts = lines[l].points;
        std::vector<double>& sh = shift[l];
        sh.assign(pts.size(), 0.0);
        if (pts.size() < 3) continue;
        // Every kStride-th point is measured, the moves between them interpolated (they are
        // smoothed over more than that anyway).
        constexpr std::size_t kStride = 4;
        std::vector<std::size_t> measured;
        for (std::size_t i = 0; i < pts.size(); i += kStride) measured.push_back(i);
        if (measured.back() != pts.size() - 1) measured.push_back(pts.size() - 1);
        for (std::size_t i : measured) {
          const Vec2 t = pts[std::min(i + 1, pts.size() - 1)] - pts[i > 0 ? i - 1 : 0];
          const double tl = length(t);
          if (!(tl > 0)) continue;
          const Vec2 tu{t.x / tl, t.y / tl}, n{-tu.y, tu.x};
          const double s = spacing(pts[i]);
          if (!std::isfinite(s) || !(s > 0)) continue;
          const double reach = 1.5 * s;
          double plus = kInf, minus = kInf;
          grid.search(pts[i], reach, [&] { return reach * reach; }, [&](const std::vector<Ref>& cell) {
            for (const Ref& r : cell) {
              if (r.line == l) continue;
              const Vec2 d = r.p - pts[i];
              const double across = d.x * n.x + d.y * n.y, along = d.x * tu.x + d.y * tu.y;
              if (std::abs(along) > 0.5 * s) continue;
              if (across > 0) plus = std::min(plus, across);
              else minus = std::min(minus, -across);
            }
            return false;
          });
          if (plus < reach && minus < reach) sh[i] = (plus - minus) / 3;
        }
        for (std::size_t m = 0; m + 1 < measured.size(); ++m)
          for (std::size_t i = measured[m] + 1; i < measured[m + 1]; ++i) {
            const double f = static_cast<double>(i - measured[m]) / static_cast<double>(measured[m + 1] - measured[m]);
            sh[i] = (1 - f) * sh[measured[m]] + f * sh[measured[m + 1]];
          }
        // Smooth the moves along the line (sigma 10 points: a neighbour's end or a gap between
        // two neighbours must not kink it), then apply them (below).
        sh = gaussian_smooth_clamped(sh, 10.0, 24);
      }
    });
    for (std::size_t l = 0; l < lines.size(); ++l) {
      std::vector<Vec2>& pts = lines[l].points;
      std::vector<Vec2> moved = pts;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec2 t = pts[std::min(i + 1, pts.size() - 1)] - pts[i > 0 ? i - 1 : 0];
        const double tl = length(t);
        if (!(tl > 0)) continue;
        moved[i] = pts[i] + Vec2{-t.y / tl, t.x / tl} * shift[l][i];
      }
      pts = std::move(moved);
    }
  }
}

// The drawn line: the spine offset by the prototypes' wiggle (a chain of them along the line,
// its amplitude at most wiggle_fraction x the local spacing).
std::vector<Vec2> wiggle(const std::vector<Vec2>& spine, const std::vector<std::vector<double>>& wiggles,
                         const std::function<double(const Vec2&)>& spacing, double fraction, std::uint64_t seed) {
  if (wiggles.empty() || spine.size() < 3 || !(fraction > 0)) return spine;
  std::uint64_t state = mix64(seed);
  auto next = [&] {
    state = mix64(state);
    return unit_double(state);
  };
  std::vector<double> du;
  du.reserve(spine.size());
  double amp = 0;
  while (du.size() < spine.size()) {
    const std::vector<double>& w = wiggles[std::min(wiggles.size() - 1, static_cast<std::size_t>(next() * static_cast<double>(wiggles.size())))];
    const std::size_t start = du.empty() ? static_cast<std::size_t>(next() * static_cast<double>(w.size() - 1)) : 1;
    for (std::size_t i = start; i < w.size() && du.size() < spine.size(); ++i) du.push_back(w[i]);
  }
  // Smooth the joins (sigma 2 px), as the aligned layout does.
  const std::vector<double> sm = gaussian_smooth_clamped(du, 2.0, 6);
  for (double v : sm) amp = std::max(amp, std::abs(v));
  if (!(amp > 0)) return spine;
  std::vector<Vec2> out(spine.size());
  for (std::size_t i = 0; i < spine.size(); ++i) {
    const Vec2 t = spine[std::min(i + 1, spine.size() - 1)] - spine[i > 0 ? i - 1 : 0];
    const double tl = length(t);
    const Vec2 nrm = tl > 0 ? Vec2{-t.y / tl, t.x / tl} : Vec2{0, 0};
    const double cap = fraction * spacing(spine[i]);
    const double scale = std::min(1.0, cap / amp);
    out[i] = spine[i] + nrm * (sm[i] * scale);
  }
  return out;
}

// Cuts a line's interior ends into the taper's dashes: over the last `taper` px the stroke is
// on for a share of each period that falls from 1 to 1/4 towards the tip.
void taper_line(const std::vector<Vec2>& pts, bool taper_start, bool taper_end, double taper, double period,
                std::vector<std::vector<Vec2>>& pieces) {
  std::vector<double> arc(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) arc[i] = arc[i - 1] + length(pts[i] - pts[i - 1]);
  const double L = arc.empty() ? 0 : arc.back();
  auto on = [&](double s) {
    // Distance into the taper from its inner edge, for whichever end is nearer.
    auto duty_ok = [&](double from_tip) {
      if (from_tip >= taper) return true;
      const double into = taper - from_tip;  // 0 at the taper's inner edge
      const double t = into / taper;          // 0 .. 1 at the tip
      const double phase = std::fmod(into, period) / period;
      return phase < 1 - 0.75 * t;
    };
    return (!taper_start || duty_ok(s)) && (!taper_end || duty_ok(L - s));
  };
  std::vector<Vec2> cur;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (on(arc[i])) {
      cur.push_back(pts[i]);
    } else {
      if (cur.size() >= 2) pieces.push_back(cur);
      cur.clear();
    }
  }
  if (cur.size() >= 2) pieces.push_back(cur);
}

}  // namespace

namespace {

// The drawn lines of traced spines (see hatch_flow): wiggle, priority, object, taper.
FlowHatchResult finish_lines(const std::vector<std::vector<Traced>>& traced, const HatchToneTable& table,
                             const Image& coverage, const Image& mask, const std::vector<std::vector<double>>& wiggles,
                             const FlowHatchOptions& options) {
  FlowHatchResult result;
  const int W = coverage.width(), H = coverage.height(), F = static_cast<int>(traced.size());
  const double pen = options.pen_width_px;
  const double taper = std::isfinite(options.taper_px) ? std::max(0.0, options.taper_px) : 0.0;
  const double period = std::max(1.5 * pen, taper / 4);
  const double stagger = std::isfinite(options.stagger) ? std::clamp(options.stagger, 0.0, 1.0) : 0.0;
  std::array<double, 3> phase{};
  for (std::size_t k = 0; k < 3; ++k) phase[k] = unit_double(mix64(options.seed ^ (0x7072696fULL + k)));
  int line_id = 0;
  for (int k = 0; k < F; ++k) {
    for (std::size_t li = 0; li < traced[static_cast<std::size_t>(k)].size(); ++li, ++line_id) {
      const Traced& t = traced[static_cast<std::size_t>(k)][li];
      auto spacing = [&](const Vec2& p) {
        return std::min(table.spacings(coverage_at(coverage, p))[static_cast<std::size_t>(k)], pen / family_fade_coverage(k));
      };
      const std::vector<Vec2> drawn =
          wiggle(t.points, wiggles, spacing, options.wiggle_fraction, options.seed ^ mix64(static_cast<std::uint64_t>(line_id) + 77));
      // The line's priority: a golden-ratio sequence over the family's lines (neighbours, traced
      // one after another, get well-spread values), spread over the fade by `stagger` (0: every
      // line ends where its family's coverage is half its fade coverage).
      const double u = std::fmod(phase[static_cast<std::size_t>(k)] + 0.6180339887498949 * static_cast<double>(li), 1.0);
      const double priority = 0.5 + stagger * (u - 0.5);
      const double fade = family_fade_coverage(k);
      auto family_coverage = [&](const Vec2& p) { return table.coverages(coverage_at(coverage, p))[static_cast<std::size_t>(k)]; };
      // Runs of points on the object where the line's priority lets it be; an end made by the
      // priority (or by the tracing inside the object) is interior and tapers, one made by the
      // object's edge is not.
      struct Run {
        std::vector<Vec2> pts;
        bool start_in = false, end_in = false;
      };
      std::vector<Run> runs(1);
      runs.back().start_in = t.interior_start;
      for (const Vec2& p : drawn) {
        const bool on = p.x >= 0 && p.y >= 0 && p.x < W && p.y < H &&
                        (mask.empty() || mask.at(static_cast<int>(p.x), static_cast<int>(p.y)) >= 0.5f);
        const bool wanted = on && family_coverage(p) >= fade * priority;
        if (wanted) {
          runs.back().pts.push_back(p);
          continue;
        }
        if (!runs.back().pts.empty()) {
          runs.back().end_in = on;
          runs.emplace_back();
        }
        runs.back().start_in = on;
      }
      runs.back().end_in = t.interior_end;
      std::vector<std::vector<Vec2>> pieces;
      for (Run& run : runs) {
        if (run.pts.size() < 2 || polyline_length({run.pts, false}) < 3 * pen) continue;
        result.interior_ends += (run.start_in ? 1 : 0) + (run.end_in ? 1 : 0);
        if (taper > 0 && (run.start_in || run.end_in)) taper_line(run.pts, run.start_in, run.end_in, taper, period, pieces);
        else pieces.push_back(std::move(run.pts));
      }
      for (auto& p : pieces) {
        Polyline l;
        l.points = std::move(p);
        result.lines.push_back(std::move(l));
        result.family.push_back(k);
        result.line.push_back(line_id);
      }
    }
  }
  return result;
}

}  // namespace

// Relaxation passes (relax_spacing) before each correction's measurement and at the end. The
// passes before a correction move lines the tracers' grids still hold where they were traced:
// lines added then keep their distance from those positions, a pixel or two off.
constexpr int kRelaxBeforeCorrection = 1;
constexpr int kRelaxFinal = 3;

FlowHatchResult hatch_flow(const Image& coverage, const Image& mask, const DirectionField& field,
                           const std::vector<Polyline>& prototypes, const FlowHatchOptions& options) {
  return hatch_flow_reproducing_tone(coverage, mask, field, prototypes, options, 0);
}

FlowHatchResult hatch_flow_reproducing_tone(const Image& coverage, const Image& mask, const DirectionField& field,
                                            const std::vector<Polyline>& prototypes, const FlowHatchOptions& options,
                                            int corrections) {
  const int W = coverage.width(), H = coverage.height();
  if (coverage.empty() || field.empty()) return {};
  INKMAT_CHECK(mask.empty() || (mask.width() == W && mask.height() == H),
               "mask " << mask.width() << "x" << mask.height() << " vs coverage " << W << "x" << H);
  const double pen = options.pen_width_px;
  if (!(pen > 0) || !std::isfinite(pen)) return {};
  const HatchToneTable table(pen, options.families, options.cross_angle_rad, options.min_spacing_pens);
  const int F = table.families();
  std::vector<FamilyTracer> tracers;
  for (int k = 0; k < F; ++k) tracers.emplace_back(coverage, mask, field, table, options, k);
  std::vector<std::vector<Traced>> traced(static_cast<std::size_t>(F));
  const std::vector<std::vector<double>> wiggles = prepare_wiggles(prototypes);
  auto trace = [&] {
    parallel_for(static_cast<std::size_t>(F), 1, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t k = b; k < e; ++k) tracers[k].run(traced[k]);
    });
  };
  trace();
  // The correction: where the drawing is short of the target (the packing leaves gaps where
  // lines converge; line ends), the coverage is raised by the blurred ratio and the tracers run
  // again beside the lines they have, filling the gaps that the smaller spacing now admits.
  // Lines are only added: a retrace from scratch would put its gaps elsewhere.
  Image fed = coverage;
  auto on = [&](std::size_t i) { return mask.empty() || mask.data()[i] >= 0.5f; };
  auto relax = [&](int iterations) {
    for (int k = 0; k < F; ++k) {
      // Not where the family fades (spacing at its fade cap): priorities thin the lines there,
      // and evening out what they will cut only bends the survivors.
      auto spacing = [&](const Vec2& p) {
        const double sk = table.spacings(coverage_at(fed, p))[static_cast<std::size_t>(k)];
        return sk < pen / family_fade_coverage(k) ? sk : kInf;
      };
      relax_spacing(traced[static_cast<std::size_t>(k)], spacing, W, H, iterations);
    }
  };
  for (int c = 0; c < corrections; ++c) {
    relax(kRelaxBeforeCorrection);
    const FlowHatchResult drawn_lines = finish_lines(traced, table, fed, mask, wiggles, options);
    if (drawn_lines.lines.empty()) break;
    const double sigma = 3 * pen;
    Image target = Image::gray(W, H);
    for (std::size_t i = 0; i < target.pixel_count(); ++i)
      if (on(i)) target.data()[i] = std::clamp(coverage.data()[i], 0.0f, 1.0f);
    const Image drawn = gaussian_blur(rasterize_strokes(drawn_lines.lines, pen, W, H), sigma);
    target = gaussian_blur(target, sigma);
    for (std::size_t i = 0; i < fed.pixel_count(); ++i) {
      const double want = target.data()[i], got = drawn.data()[i];
      if (!on(i) || want < 1e-3) continue;
      const double ratio = got > 1e-3 ? std::clamp(want / got, 0.8, 1.4) : 1.4;
      // Never raised into near-black where the target is not: dense lines there merge into blobs.
      const double cap = std::max(static_cast<double>(coverage.data()[i]), 0.93);
      fed.data()[i] = static_cast<float>(std::clamp(static_cast<double>(fed.data()[i]) * ratio, 0.0, cap));
    }
    for (FamilyTracer& t : tracers) t.set_coverage(fed);
    trace();
  }
  relax(kRelaxFinal);
  FlowHatchResult result = finish_lines(traced, table, fed, mask, wiggles, options);
  for (const FamilyTracer& t : tracers) result.seeds_tried += t.seeds_tried;
  return result;
}

}  // namespace inkmat
