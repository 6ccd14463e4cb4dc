// Hatching (hatch.h). The sweep runs in a frame (u across the lines, v along them): u = x,
// v = y for vertical lines, swapped for horizontal ones; images are always read at (x, y).
#include <inkmat/ink/hatch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/smooth.h>
#include <inkmat/ink/point_grid.h>
#include <inkmat/core/blur.h>
#include <inkmat/core/raster.h>
#include <inkmat/ink/warp.h>

namespace inkmat {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double clamp_tone(double tone) { return std::isnan(tone) ? 1.0 : std::clamp(tone, 0.0, 1.0); }

// A prototype in frame offsets: it starts at (0, 0) and its chord ends at (0, length).
struct Prototype {
  std::vector<Vec2> points;  // (du, dv), about 1 px apart along the line
  double length = 0;         // chord, along v
};

// Rotates each usable prototype so that its chord runs along +v and resamples it at <= 1 px.
// Closed lines, lines with a chord under 4 px and curls (chord < half the arc) have no
// direction to align and are skipped.
std::vector<Prototype> prepare_prototypes(const std::vector<Polyline>& lines, bool vertical) {
  std::vector<Prototype> out;
  for (const Polyline& line : lines) {
    if (line.closed || line.points.size() < 2) continue;
    bool finite = true;
    for (const Vec2& p : line.points) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
    if (!finite) continue;
    const Vec2 a = line.points.front(), chord = line.points.back() - a;
    const double L = length(chord), arc = polyline_length(line);
    if (!(L >= 4) || L < 0.5 * arc) continue;
    const double ex = chord.x / L, ey = chord.y / L;
    // Rotation taking the chord to +v: (dx, dy) -> (ey dx - ex dy, ex dx + ey dy).
    auto rotate = [&](const Vec2& p) {
      const Vec2 d = p - a;
      return Vec2{ey * d.x - ex * d.y, ex * d.x + ey * d.y};
    };
    Prototype proto;
    proto.length = L;
    const std::vector<Vec2> even = resample_polyline(line.points, false, 1.0, Spacing::at_most);
    proto.points.push_back({0, 0});
    for (std::size_t k = 1; k + 1 < even.size(); ++k) proto.points.push_back(rotate(even[k]));
    proto.points.push_back({0, L});  // exactly on the chord's end, so chained copies join
    // Horizontal hatching: the rotation taking the chord to +x, read in the frame (u = y).
    if (!vertical)
      for (Vec2& q : proto.points) q.x = -q.x;
    out.push_back(std::move(proto));
  }
  return out;
}

// The pre-warp points of every candidate line, relative to its column: (du, v). Straight
// lines: du = 0 at rows k + phase. With prototypes: one chain of them laid end to end along v
// (random choice and start offset from the seed), the same for every column, so that
// neighbouring lines are translates of each other and can be packed at the minimum distance
// along their whole length (independent chains per column leave gaps wherever their wiggles
// diverge: measured 50-80% too sparse on flat tones). The joins of the chain are smoothed
// (sigma 2 px of du) so that chained prototypes do not kink.
struct Chain {
  std::vector<Vec2> points;                // (du, v)
  std::vector<double> max_v, min_v_after;  // running max of v up to k, min of v from k on
};

std::vector<Vec2> chain_points(const std::vector<Prototype>& protos, double v_lo, double v_hi, std::uint64_t seed) {
  std::uint64_t state = mix64(seed ^ 0x68617463686cULL);
  auto next = [&]() {
    state = mix64(state);
    return unit_double(state);
  };
  std::vector<Vec2> out;
  if (protos.empty()) {
    const double phase = next();
    for (double v = std::floor(v_lo - 1) + phase; v <= v_hi + 1; v += 1) out.push_back({0, v});
    return out;
  }
  auto pick = [&]() -> const Prototype& {
    return protos[std::min(protos.size() - 1, static_cast<std::size_t>(next() * static_cast<double>(protos.size())))];
  };
  const Prototype* p = &pick();
  double v0 = v_lo - 1 - next() * p->length;
  while (v0 <= v_hi + 1) {
    for (std::size_t k = out.empty() ? 0 : 1; k < p->points.size(); ++k) out.push_back({p->points[k].x, v0 + p->points[k].y});
    v0 += p->length;
    p = &pick();
  }
  // Smooth du (Gaussian, sigma 2 points ~ 2 px; ends clamped).
  std::vector<double> du(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) du[i] = out[i].x;
  du = gaussian_smooth_clamped(du, 2.0, 6);
  for (std::size_t i = 0; i < out.size(); ++i) out[i].x = du[i];
  return out;
}

// Accepted points with the line they belong to, bucketed in square cells.
struct Mark {
  Vec2 p;
  std::uint32_t line = 0;
};

class PointGrid {
 public:
  static constexpr double kCell = 4;
  PointGrid(int width, int height) : grid_(width, height, kCell) {}

  void add(const Mark& m) { grid_.add(m.p, m); }

  /// Whether a point of a line other than `line` lies closer than r to q; the first one found
  /// goes to *hit. Otherwise *clear gets the distance from q to the nearest point of any line
  /// (`line` included: its points are other lines' for the next candidates), or `reach` (>= r)
  /// if there is none that close. Empty blocks of cells are skipped whole (light tones search
  /// wide).
  bool any_within(const Vec2& q, double r, double reach, std::uint32_t line, Mark* hit, double* clear) const {
    const double r2 = r * r;
    double best2 = reach * reach;
    const bool found = grid_.search(q, reach, [&] { return std::max(best2, r2); }, [&](const std::vector<Mark>& cell) {
      for (const Mark& m : cell) {
        const double ex = m.p.x - q.x, ey = m.p.y - q.y, e2 = ex * ex + ey * ey;
        if (e2 < r2 && m.line != line) {
          *hit = m;
          return true;
        }
        best2 = std::min(best2, e2);
      }
      return false;
    });
    if (!found) *clear = std::sqrt(best2);
    return found;
  }

 private:
  BlockPointGrid<Mark> grid_;
};

// The sweep (see hatch.h). Per row v of the frame it keeps what the last test there found, so
// that most candidates are settled without searching: the mark that rejected the row's point
// (tested first next time), the column before which the row need not be tested again, and
// since when it has been free.
class Sweep {
 public:
  Sweep(const HatchOptions& o, int width, int height)
      : vertical_(o.direction == HatchOptions::Direction::vertical), W_(width), H_(height),
        Hv_(vertical_ ? height : width), grid_(width, height),
        cache_(static_cast<std::size_t>(Hv_)), skip_until_(static_cast<std::size_t>(Hv_), -kInf),
        free_since_(static_cast<std::size_t>(Hv_), kInf), free_(static_cast<std::size_t>(Hv_)) {}

  bool vertical() const { return vertical_; }
  std::vector<double> omega;  // per pixel: omega_dist of its tone; +inf: no line there
  std::vector<Vec2> disp;     // per pixel: the warp's displacement (0 off the object)
  double min_piece = 0;
  double run_spacings = 8;             // see end_run
  double max_omega = 0, max_disp = 0;  // over the image

  /// Candidate `line` at column U: the chain's points U + du, v for v in [v_lo, v_hi].
  void candidate(const Chain& chain, double U, std::uint32_t line, double v_lo, double v_hi);

  std::vector<Polyline> pieces;
  std::vector<int> piece_line;

 private:
  struct RunPoint {
    Vec2 q;
    int row;
  };
  struct FreeMemo {  // a row's last free test: the point and its distance to other lines
    Vec2 q;
    double clear = 0;
  };
  static constexpr double kSpare = 1;  // px searched beyond omega, so that a free test lasts

  Vec2 to_xy(double u, double v) const { return vertical_ ? Vec2{u, v} : Vec2{v, u}; }
  std::size_t pixel(const Vec2& p, bool* ok) const {
    *ok = p.x >= 0 && p.y >= 0 && p.x < W_ && p.y < H_;
    if (!*ok) return 0;
    return static_cast<std::size_t>(std::min(H_ - 1, static_cast<int>(p.y))) * W_ + std::min(W_ - 1, static_cast<int>(p.x));
  }
  double omega_at(const Vec2& q) const {
    bool ok;
    const std::size_t i = pixel(q, &ok);
    return ok ? omega[i] : kInf;
  }
  void clip() {  // the line leaves the object (or the image, or is torn by the warp) here
    end_run(true);
    have_prev_ = false;
  }
  void end_run(bool clipped);
  void consider(const Vec2& q, double om, int row);
  void feed(double u, double v);

  bool vertical_;
  int W_, H_, Hv_;
  PointGrid grid_;
  std::vector<Mark> cache_;
  std::vector<double> skip_until_, free_since_;
  std::vector<FreeMemo> free_;
  // The candidate being swept.
  double U_ = 0;
  std::uint32_t line_ = 0;
  std::vector<RunPoint> run_;
  double run_length_ = 0, run_omega_ = 0;
  bool run_clipped_start_ = false;
  bool have_prev_ = false;
  Vec2 prev_;
};

// A run ends: it becomes a piece of its line when long enough. A run cut short by a rejection
// may grow at the next columns, so it must be run_spacings spacings long, unless one of its rows
// has waited kPatience spacings already (a gap between other lines' ends that will not grow
// much more); a run the object or the white clips at both ends needs only min_piece. Waiting
// for long runs turns the staircases that a tone changing along the lines makes (short pieces
// one step apart, each a spacing above the last) into long lines, and lets a chain of
// prototypes wait until it fits along its whole length. Measured: on the shaded sphere (no
// warp), ink 0.79 -> 0.87 of the target; on flat tones with the tests' wiggly prototypes, the
// spacing 15-25% -> 2-8% over omega_dist.
constexpr double kPatience = 2.0;

void Sweep::end_run(bool clipped) {
  if (run_.empty()) {
    run_clipped_start_ = clipped;
    return;
  }
  const double om = run_omega_ / static_cast<double>(run_.size());
  double need = min_piece;
  if (!(run_clipped_start_ && clipped)) {
    double waited = 0;  // by the run's longest-waiting row
    for (const RunPoint& r : run_) waited = std::max(waited, U_ - free_since_[static_cast<std::size_t>(r.row)]);
    if (waited < kPatience * om) need = std::max(need, run_spacings * om);
  }
  if (run_.size() >= 2 && run_length_ >= need) {
    Polyline l;
    l.points.reserve(run_.size());
    for (const RunPoint& r : run_) {
      grid_.add({r.q, line_});
      l.points.push_back(r.q);
      const std::size_t row = static_cast<std::size_t>(r.row);
      free_since_[row] = kInf;
      skip_until_[row] = U_ + 0.5 * om;  // the next lines start at least a spacing away
    }
    pieces.push_back(std::move(l));
    piece_line.push_back(static_cast<int>(line_));
    // Forget the free tests this piece may come within the spare of (their point lies within
    // `clear` of its bounding box). Rows are pre-warp; a point strays from its row by the warp
    // and, filled in along a stretched segment, by up to 3 px more.
    int lo = Hv_, hi = -1;
    Vec2 b0{kInf, kInf}, b1{-kInf, -kInf};
    for (const RunPoint& r : run_) {
      lo = std::min(lo, r.row);
      hi = std::max(hi, r.row);
      b0 = {std::min(b0.x, r.q.x), std::min(b0.y, r.q.y)};
      b1 = {std::max(b1.x, r.q.x), std::max(b1.y, r.q.y)};
    }
    const int reach = static_cast<int>(std::ceil(1.5 * max_omega + kSpare + 2 * (max_disp + 4)));
    for (int row = std::max(0, lo - reach); row <= std::min(Hv_ - 1, hi + reach); ++row) {
      FreeMemo& f = free_[static_cast<std::size_t>(row)];
      const double dx = std::max({0.0, b0.x - f.q.x, f.q.x - b1.x}), dy = std::max({0.0, b0.y - f.q.y, f.q.y - b1.y});
      if (dx * dx + dy * dy < f.clear * f.clear) f = {};
    }
  }
  run_.clear();
  run_length_ = run_omega_ = 0;
  run_clipped_start_ = clipped;
}

void Sweep::consider(const Vec2& q, double om, int row) {
  const std::size_t r = static_cast<std::size_t>(row);
  Mark& c = cache_[r];
  const double ex = c.p.x - q.x, ey = c.p.y - q.y;
  bool rejected = c.line != line_ && ex * ex + ey * ey < om * om;
  if (!rejected) {
    // Free at the last test with `clear` to spare, and nothing accepted near since: the point
    // moved less than the spare, so it is still free (triangle inequality).
    const FreeMemo& f = free_[r];
    if (!(f.clear > 0 && length(q - f.q) + om <= f.clear)) {
      double clear = 0;
      rejected = grid_.any_within(q, om, om + std::max(kSpare, 0.5 * om), line_, &c, &clear);
      free_[r] = rejected ? FreeMemo{} : FreeMemo{q, clear};
    }
  }
  if (rejected) {
    // The sweep moves this row's point right; it stays within omega of c until it has moved
    // `gap` further (if the warp, the tone and c were fixed). Skip part of that; the rest is
    // tested again, since they are not.
    const double qu = vertical_ ? q.x : q.y, qv = vertical_ ? q.y : q.x;
    const double cu = vertical_ ? c.p.x : c.p.y, cv = vertical_ ? c.p.y : c.p.x;
    const double gap = cu + std::sqrt(std::max(0.0, om * om - (qv - cv) * (qv - cv))) - qu;
    if (gap > 0) skip_until_[r] = std::max(skip_until_[r], U_ + 0.5 * gap);
    free_since_[r] = kInf;
    end_run(false);
    return;
  }
  if (free_since_[r] == kInf) free_since_[r] = U_;
  if (!run_.empty()) run_length_ += length(q - run_.back().q);
  run_.push_back({q, row});
  run_omega_ += om;
}

void Sweep::feed(double u, double v) {
  const int row = static_cast<int>(std::floor(v));
  if (row < 0 || row >= Hv_) return clip();
  if (U_ < skip_until_[static_cast<std::size_t>(row)]) {  // known to be rejected
    if (run_.empty()) run_clipped_start_ = false;
    else end_run(false);
    have_prev_ = false;
    return;
  }
  const Vec2 b = to_xy(u, v);
  bool ok;
  const std::size_t i = pixel(b, &ok);
  const Vec2 q = ok ? b + disp[i] : b;
  const double om = omega_at(q);
  if (!(om < kInf)) return clip();  // off the object, white, or thrown off the image
  if (have_prev_) {
    const double d = length(q - prev_);
    if (d > 3) {
      end_run(true);  // torn apart by a crease of the normals: do not bridge
    } else if (d > 2) {
      // The warp stretched the line: fill in points so that they stay <= 2 px apart.
      const int n = static_cast<int>(std::ceil(d));
      const Vec2 a = prev_;
      for (int k = 1; k < n; ++k) {
        const Vec2 m = a + (q - a) * (static_cast<double>(k) / n);
        const double om_m = omega_at(m);
        if (om_m < kInf) consider(m, om_m, row);
        else end_run(true);
      }
    }
  }
  consider(q, om, row);
  prev_ = q;
  have_prev_ = true;
}

void Sweep::candidate(const Chain& chain, double U, std::uint32_t line, double v_lo, double v_hi) {
  U_ = U;
  line_ = line;
  have_prev_ = false;
  run_clipped_start_ = true;
  // From the first point that can reach v_lo to the last that can (a chain may turn back).
  const std::size_t first = static_cast<std::size_t>(
      std::lower_bound(chain.max_v.begin(), chain.max_v.end(), v_lo) - chain.max_v.begin());
  for (std::size_t k = first; k < chain.points.size() && chain.min_v_after[k] <= v_hi; ++k) {
    const Vec2& p = chain.points[k];
    if (p.y < v_lo || p.y > v_hi) {
      clip();
      continue;
    }
    feed(U + p.x, p.y);
  }
  clip();
}

}  // namespace

double hatch_normalized_tone(double tone, const HatchOptions& options) {
  const double t = clamp_tone(tone);
  if (t >= 1) return kInf;
  return options.pen_width_px / (options.spacing_fraction * options.resolution_px * (1 - t));
}

double hatch_spacing_px(double tone, const HatchOptions& options) {
  const double t = clamp_tone(tone);
  if (t >= 1) return kInf;
  return options.pen_width_px / (1 - t);
}

double hatch_tone_at(const Image& tone, const Vec2& p) {
  if (!(p.x >= 0 && p.y >= 0 && p.x < tone.width() && p.y < tone.height())) return 1.0;
  const int x = std::min(tone.width() - 1, static_cast<int>(p.x)), y = std::min(tone.height() - 1, static_cast<int>(p.y));
  return clamp_tone(static_cast<double>(tone.at(x, y)));
}

std::vector<Polyline> hatch_tone_lines(const Image& tone, const Image& normals, const Image& mask,
                                       const std::vector<Polyline>& prototypes, const HatchOptions& options,
                                       std::vector<int>* line_of_piece) {
  if (line_of_piece) line_of_piece->clear();
  const int W = tone.width(), H = tone.height();
  if (tone.empty()) return {};
  INKMAT_CHECK(mask.empty() || (mask.width() == W && mask.height() == H),
               "mask " << mask.width() << "x" << mask.height() << " vs tone " << W << "x" << H);
  INKMAT_CHECK(normals.empty() || (normals.width() == W && normals.height() == H && normals.channels() >= 3),
               "normals " << normals.width() << "x" << normals.height() << "x" << normals.channels() << " vs tone " << W
                          << "x" << H);
  const double pen = options.pen_width_px;
  if (!(pen > 0) || !std::isfinite(pen)) return {};
  const double step = std::isfinite(options.sweep_step_px) ? std::max(options.sweep_step_px, 1.0 / 256) : 1.0 / 32;
  Sweep sweep(options, W, H);
  const bool vertical = sweep.vertical();
  sweep.min_piece = options.min_piece_px > 0 ? options.min_piece_px : 3 * pen;
  // Spacings wider than the drawing are paper white (one line would already be too dark).
  const double white = options.resolution_px > 0 && std::isfinite(options.resolution_px)
                           ? std::max(options.resolution_px, 1.0) : static_cast<double>(std::max(W, H));
  const bool warp = !normals.empty() && options.warp_px != 0 && std::isfinite(options.warp_px);
  const Image no_mask = mask.empty() ? Image::gray(W, H, 1.0f) : Image();
  const Image& m = mask.empty() ? no_mask : mask;

  // Per pixel: the spacing (where a line may be) and the warp's displacement (where the
  // pre-warp point lies; warp_point moves points where mask > 0, as §5.2 lays marks out).
  sweep.omega.assign(static_cast<std::size_t>(W) * H, kInf);
  sweep.disp.assign(static_cast<std::size_t>(W) * H, Vec2{});
  parallel_for_rows(H, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * W + x;
        if (m.at(x, y) >= 0.5f) {
          const double om = hatch_spacing_px(static_cast<double>(tone.at(x, y)), options);
          if (om <= white) sweep.omega[i] = om;
        }
        if (warp && m.at(x, y) > 0) {
          const Vec2 c{x + 0.5, y + 0.5};
          const Vec2 d = warp_point(c, normals, m, options.warp_px) - c;
          if (std::isfinite(d.x) && std::isfinite(d.y)) sweep.disp[i] = d;
        }
      }
  });

  for (std::size_t i = 0; i < sweep.omega.size(); ++i) {
    if (sweep.omega[i] < kInf) sweep.max_omega = std::max(sweep.max_omega, sweep.omega[i]);
    sweep.max_disp = std::max({sweep.max_disp, std::abs(sweep.disp[i].x), std::abs(sweep.disp[i].y)});
  }
  if (!(sweep.max_omega > 0)) return {};  // nothing to draw

  // The columns (frame u) and rows (v) that pre-warp points can occupy: where mask > 0.
  const int Wu = vertical ? W : H;
  std::vector<int> col_lo(static_cast<std::size_t>(Wu), vertical ? H : W), col_hi(static_cast<std::size_t>(Wu), -1);
  int u_min = Wu, u_max = -1, v_min = std::numeric_limits<int>::max(), v_max = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!(m.at(x, y) > 0)) continue;
      const int u = vertical ? x : y, v = vertical ? y : x;
      col_lo[static_cast<std::size_t>(u)] = std::min(col_lo[static_cast<std::size_t>(u)], v);
      col_hi[static_cast<std::size_t>(u)] = std::max(col_hi[static_cast<std::size_t>(u)], v);
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
    }
  if (u_min > u_max) return {};

  Chain chain;
  const std::vector<Prototype> protos = prepare_prototypes(prototypes, vertical);
  chain.points = chain_points(protos, v_min, v_max + 1.0, options.seed);
  // Straight lines need long runs only against the staircases of tone gradients (8 spacings
  // measured best on the sphere: 4 -> 0.85 ink, 8 -> 0.87, 16 -> 0.86); wiggly translates
  // also against their slopes, which only a longer wait lets fit (on flat tones, 8 -> 10-15%
  // over omega_dist, 16 -> 2-10%, 30 -> holes where a band of the chain never fits).
  sweep.run_spacings = protos.empty() ? 8 : 16;
  const std::size_t np = chain.points.size();
  chain.max_v.resize(np);
  chain.min_v_after.resize(np);
  double dev = 0;
  for (std::size_t k = 0; k < np; ++k) {
    dev = std::max(dev, std::abs(chain.points[k].x));
    chain.max_v[k] = std::max(k ? chain.max_v[k - 1] : -kInf, chain.points[k].y);
  }
  for (std::size_t k = np; k-- > 0;) chain.min_v_after[k] = std::min(k + 1 < np ? chain.min_v_after[k + 1] : kInf, chain.points[k].y);

  // Candidates at u0 + j step over every column a (deviated) chain point can reach; each
  // visits only the rows its columns' mask spans.
  const double u0 = std::floor(u_min - dev) + 0.5 * step;
  const std::size_t count = static_cast<std::size_t>(std::max(0.0, std::ceil((u_max + 1 + dev - u0) / step)));
  for (std::size_t j = 0; j < count; ++j) {
    const double U = u0 + static_cast<double>(j) * step;
    const int c0 = std::max(0, static_cast<int>(std::floor(U - dev))), c1 = std::min(Wu - 1, static_cast<int>(std::floor(U + dev)));
    int lo = std::numeric_limits<int>::max(), hi = -1;
    for (int c = c0; c <= c1; ++c) {
      lo = std::min(lo, col_lo[static_cast<std::size_t>(c)]);
      hi = std::max(hi, col_hi[static_cast<std::size_t>(c)]);
    }
    if (lo > hi) continue;
    sweep.candidate(chain, U, static_cast<std::uint32_t>(j), lo, hi + 1.0);
  }
  if (line_of_piece) *line_of_piece = std::move(sweep.piece_line);
  return std::move(sweep.pieces);
}

std::vector<Polyline> hatch_reproducing_tone(const Image& tone, const Image& normals, const Image& mask,
                                             const std::vector<Polyline>& prototypes, const HatchOptions& options,
                                             int corrections, Image* corrected_tone) {
  std::vector<Polyline> lines = hatch_tone_lines(tone, normals, mask, prototypes, options);
  Image fed = tone;
  const int W = tone.width(), H = tone.height();
  const Image no_mask = mask.empty() ? Image::gray(W, H, 1.0f) : Image();
  const Image& m = mask.empty() ? no_mask : mask;
  for (int k = 0; k < corrections && !lines.empty(); ++k) {
    double area = 0, length = 0;
    for (float v : m.data()) area += v >= 0.5f ? 1.0 : 0.0;
    for (const Polyline& l : lines) length += polyline_length(l);
    if (!(length > 0)) break;
    const double sigma = 2 * area / length;
    Image target = Image::gray(W, H);
    for (std::size_t i = 0; i < target.pixel_count(); ++i)
      if (m.data()[i] >= 0.5f) target.data()[i] = static_cast<float>(1 - clamp_tone(tone.data()[i]));
    const Image drawn = gaussian_blur(rasterize_strokes(lines, options.pen_width_px, W, H), sigma);
    target = gaussian_blur(target, sigma);
    for (std::size_t i = 0; i < fed.pixel_count(); ++i) {
      const double want = target.data()[i], got = drawn.data()[i];
      if (m.data()[i] < 0.5f || want < 1e-3 || got < 1e-3) continue;
      const double coverage = (1 - clamp_tone(fed.data()[i])) * std::clamp(want / got, 0.8, 1.5);
      fed.data()[i] = static_cast<float>(std::clamp(1 - coverage, 0.0, 1.0));
    }
    lines = hatch_tone_lines(fed, normals, mask, prototypes, options);
  }
  if (corrected_tone) *corrected_tone = std::move(fed);
  return lines;
}

}  // namespace inkmat
