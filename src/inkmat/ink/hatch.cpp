// Hatching (hatch.h). The sweep runs in a frame (u across the lines, v along them): u = x,
// v = y for vertical lines, swapped for horizontal ones; images are always read at (x, y).
#include <inkmat/ink/hatch.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>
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
    const int n = std::max(1, static_cast<int>(std::ceil(arc)));
    const double step = arc / n;
    proto.points.push_back({0, 0});
    std::size_t seg = 0;
    double seg_start = 0;  // arc length at line.points[seg]
    for (int k = 1; k < n; ++k) {
      const double s = k * step;
      double seg_len = length(line.points[seg + 1] - line.points[seg]);
      while (seg + 2 < line.points.size() && seg_start + seg_len < s) {
        seg_start += seg_len;
        ++seg;
        seg_len = length(line.points[seg + 1] - line.points[seg]);
      }
      const double f = seg_len > 0 ? std::clamp((s - seg_start) / seg_len, 0.0, 1.0) : 0.0;
      proto.points.push_back(rotate(line.points[seg] + (line.points[seg + 1] - line.points[seg]) * f));
    }
    proto.points.push_back({0, L});  // exactly on the chord's end, so chained copies join
    (void)vertical;
    out.push_back(std::move(proto));
  }
  return out;
}

// Accepted points with the line they belong to, bucketed in square cells.
struct Mark {
  Vec2 p;
  std::uint32_t line;
};

class PointGrid {
 public:
  static constexpr double kCell = 4;
  PointGrid(int width, int height)
      : gw_(std::max(1, static_cast<int>(std::ceil(width / kCell)))),
        gh_(std::max(1, static_cast<int>(std::ceil(height / kCell)))),
        cells_(static_cast<std::size_t>(gw_) * static_cast<std::size_t>(gh_)) {}

  void add(const Mark& m) { cells_[cell_of(m.p)].push_back(m); }

  /// Whether a point of a line other than `line` lies closer than r to q; the first one found
  /// goes to *hit.
  bool any_within(const Vec2& q, double r, std::uint32_t line, Mark* hit) const {
    const double r2 = r * r;
    const int cx0 = clampx(static_cast<int>(std::floor((q.x - r) / kCell)));
    const int cx1 = clampx(static_cast<int>(std::floor((q.x + r) / kCell)));
    const int cy0 = clampy(static_cast<int>(std::floor((q.y - r) / kCell)));
    const int cy1 = clampy(static_cast<int>(std::floor((q.y + r) / kCell)));
    for (int cy = cy0; cy <= cy1; ++cy) {
      const double dy = std::max({0.0, cy * kCell - q.y, q.y - (cy + 1) * kCell});
      for (int cx = cx0; cx <= cx1; ++cx) {
        const std::vector<Mark>& cell = cells_[static_cast<std::size_t>(cy) * gw_ + cx];
        if (cell.empty()) continue;
        const double dx = std::max({0.0, cx * kCell - q.x, q.x - (cx + 1) * kCell});
        if (dx * dx + dy * dy >= r2) continue;
        for (const Mark& m : cell) {
          const double ex = m.p.x - q.x, ey = m.p.y - q.y;
          if (ex * ex + ey * ey < r2 && m.line != line) {
            *hit = m;
            return true;
          }
        }
      }
    }
    return false;
  }

 private:
  int clampx(int c) const { return std::clamp(c, 0, gw_ - 1); }
  int clampy(int c) const { return std::clamp(c, 0, gh_ - 1); }
  std::size_t cell_of(const Vec2& p) const {
    return static_cast<std::size_t>(clampy(static_cast<int>(std::floor(p.y / kCell)))) * gw_ +
           clampx(static_cast<int>(std::floor(p.x / kCell)));
  }
  int gw_, gh_;
  std::vector<std::vector<Mark>> cells_;
};

struct Hatcher {
  Hatcher(const HatchOptions& o, int width, int height)
      : opt(o), vertical(o.direction == HatchOptions::Direction::vertical), W(width), H(height),
        Wu(vertical ? width : height), Hv(vertical ? height : width), grid(width, height) {}

  const HatchOptions& opt;
  bool vertical;
  int W, H;    // image
  int Wu, Hv;  // frame: extent across (u) and along (v) the lines
  std::vector<double> omega;         // per pixel: omega_dist of its tone, +inf = no line there
  std::vector<Vec2> disp;            // per pixel: the warp's displacement (0 off the object)
  std::vector<int> col_lo, col_hi;   // per frame column u: the rows v with mask > 0 (lo > hi: none)
  std::vector<Prototype> protos;
  double max_dev = 0;                // largest |du| of a prototype
  double min_piece = 0;
  PointGrid grid;
  int policy = 0;                    // EXPERIMENT: how candidates pick their chain

  Vec2 to_xy(double u, double v) const { return vertical ? Vec2{u, v} : Vec2{v, u}; }
  std::size_t pixel(int x, int y) const { return static_cast<std::size_t>(y) * W + x; }
  bool inside(const Vec2& p, int* x, int* y) const {
    if (!(p.x >= 0 && p.y >= 0 && p.x < W && p.y < H)) return false;
    *x = std::min(W - 1, static_cast<int>(p.x));
    *y = std::min(H - 1, static_cast<int>(p.y));
    return true;
  }
  // omega at a warped point, +inf off the object / image.
  double omega_at(const Vec2& q) const {
    int x, y;
    return inside(q, &x, &y) ? omega[pixel(x, y)] : kInf;
  }
  Vec2 warped(double u, double v) const {
    const Vec2 b = to_xy(u, v);
    int x, y;
    return inside(b, &x, &y) ? b + disp[pixel(x, y)] : b;
  }

  // One band's sweep state.
  struct Sweep {
    int v_lo = 0, v_hi = 0;        // the band: pre-warp rows [v_lo, v_hi)
    std::vector<Polyline> pieces;
    std::vector<std::uint32_t> piece_line;
    std::vector<Mark> cache;       // per row v: the last mark that rejected a point there
    std::vector<Vec2> run;
    double run_length = 0;
    std::uint32_t line = 0;        // the candidate being swept
    bool have_prev = false;        // a valid warped point precedes in the current candidate
    Vec2 prev;
  };

  void end_run(Sweep& s) {
    if (s.run.size() >= 2 && s.run_length >= min_piece) {
      for (const Vec2& p : s.run) grid.add({p, s.line});
      Polyline l;
      l.points = std::move(s.run);
      s.pieces.push_back(std::move(l));
      s.piece_line.push_back(s.line);
    }
    s.run.clear();
    s.run_length = 0;
  }

  // Tests a warped point on the object (spacing om there) and extends or ends the current run.
  void consider(Sweep& s, const Vec2& q, double om, int row) {
    Mark& c = s.cache[static_cast<std::size_t>(row)];
    const double ex = c.p.x - q.x, ey = c.p.y - q.y;
    const bool cached = c.line != s.line && ex * ex + ey * ey < om * om;
    if (cached || grid.any_within(q, om, s.line, &c)) {
      end_run(s);
      return;
    }
    if (!s.run.empty()) s.run_length += length(q - s.run.back());
    s.run.push_back(q);
  }

  // A pre-warp point of the current candidate, frame coordinates. Points outside the band end
  // the run; the last one before the band anchors the fill-in of a stretched first gap.
  void feed(Sweep& s, double u, double v, double pu, double pv, bool have_p) {
    const int row = static_cast<int>(std::floor(v));
    if (row < s.v_lo || row >= s.v_hi) {
      end_run(s);
      s.have_prev = false;
      return;
    }
    if (!s.have_prev && have_p && static_cast<int>(std::floor(pv)) < s.v_lo) {
      const Vec2 a = warped(pu, pv);
      if (omega_at(a) < kInf) {
        s.prev = a;
        s.have_prev = true;
      }
    }
    const Vec2 q = warped(u, v);
    const double om = omega_at(q);
    if (!(om < kInf)) {  // off the object, white, or thrown off the image
      end_run(s);
      s.have_prev = false;
      return;
    }
    if (s.have_prev) {
      const double d = length(q - s.prev);
      if (d > 3) {
        end_run(s);  // torn apart by a crease of the normals: do not bridge
      } else if (d > 1) {
        // The warp stretched the line: fill in points so that they stay <= 1 px apart.
        const int n = static_cast<int>(std::ceil(d));
        const Vec2 a = s.prev;
        for (int k = 1; k < n; ++k) {
          const Vec2 m = a + (q - a) * (static_cast<double>(k) / n);
          const double om_m = omega_at(m);
          if (om_m < kInf) consider(s, m, om_m, row);
          else end_run(s);
        }
      }
    }
    consider(s, q, om, row);
    s.prev = q;
    s.have_prev = true;
  }

  // Candidate `line` at column U: a chain of prototypes (or a straight line) over the mask's
  // extent, the same in every band; only its points in the sweep's band are fed.
  void candidate(Sweep& s, double U, std::uint32_t line, std::uint64_t key) {
    const int c0 = std::max(0, static_cast<int>(std::floor(U - max_dev)));
    const int c1 = std::min(Wu - 1, static_cast<int>(std::floor(U + max_dev)));
    int lo = Hv, hi = -1;
    for (int c = c0; c <= c1; ++c) {
      lo = std::min(lo, col_lo[static_cast<std::size_t>(c)]);
      hi = std::max(hi, col_hi[static_cast<std::size_t>(c)]);
    }
    lo = std::max(lo, s.v_lo - 1);
    hi = std::min(hi, s.v_hi);
    if (lo > hi) return;
    std::uint64_t state = mix64(opt.seed ^ mix64(key + 0x68617463ULL));
    auto next = [&]() {
      state = mix64(state);
      return unit_double(state);
    };
    s.line = line;
    s.have_prev = false;
    const double v_end = hi + 1.0;
    if (protos.empty()) {
      // Rows at a random phase; the chain starts above the whole object so that every band
      // sees the same points.
      const double phase = next();
      const double first = std::floor(lo - 1 - phase) + phase;
      for (double v = first; v <= v_end; v += 1) feed(s, U, v, U, v - 1, v > first);
    } else {
      auto pick = [&]() -> const Prototype& {
        return protos[std::min(protos.size() - 1, static_cast<std::size_t>(next() * static_cast<double>(protos.size())))];
      };
      // The chain starts at the column's top (all bands alike) and is skipped down to the band.
      int top = Hv;
      for (int c = c0; c <= c1; ++c) top = std::min(top, col_lo[static_cast<std::size_t>(c)]);
      const Prototype* p = &pick();
      double v0 = top - next() * p->length;
      bool first = true;
      double pu = 0, pv = 0;
      bool have_p = false;
      while (v0 <= v_end) {
        if (v0 + p->length >= lo - 1) {
          for (std::size_t k = first ? 0 : 1; k < p->points.size(); ++k) {
            const double u = U + p->points[k].x, v = v0 + p->points[k].y;
            feed(s, u, v, pu, pv, have_p);
            pu = u;
            pv = v;
            have_p = true;
          }
        }
        first = false;
        v0 += p->length;
        p = &pick();
      }
    }
    end_run(s);
  }
};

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
  const double step = std::isfinite(options.sweep_step_px) ? std::max(options.sweep_step_px, 1.0 / 64) : 0.125;
  Hatcher h(options, W, H);
  const bool vertical = h.vertical;
  if (const char* e = std::getenv("INKMAT_HATCH_POLICY")) h.policy = std::atoi(e);
  h.min_piece = options.min_piece_px > 0 ? options.min_piece_px : 3 * pen;
  if (const char* e = std::getenv("INKMAT_HATCH_MINPIECE")) h.min_piece = std::atof(e);
  // Spacings wider than the drawing are paper white (one line would already be too dark).
  const double white = options.resolution_px > 0 && std::isfinite(options.resolution_px)
                           ? std::max(options.resolution_px, 1.0) : static_cast<double>(std::max(W, H));
  const bool warp = !normals.empty() && options.warp_px != 0 && std::isfinite(options.warp_px);
  auto on_object = [&](int x, int y) { return mask.empty() || mask.at(x, y) >= 0.5f; };
  auto touched = [&](int x, int y) { return mask.empty() || mask.at(x, y) > 0.0f; };

  h.omega.assign(static_cast<std::size_t>(W) * H, kInf);
  h.disp.assign(static_cast<std::size_t>(W) * H, Vec2{});
  double max_disp = 0, max_omega = 0;
  std::vector<double> row_disp(static_cast<std::size_t>(H), 0.0), row_omega(static_cast<std::size_t>(H), 0.0);
  const Image no_mask = mask.empty() ? Image::gray(W, H, 1.0f) : Image();
  const Image& m = mask.empty() ? no_mask : mask;
  parallel_for_rows(H, 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t i = h.pixel(x, y);
        if (on_object(x, y)) {
          const double om = hatch_spacing_px(static_cast<double>(tone.at(x, y)), options);
          if (om <= white) {
            h.omega[i] = om;
            row_omega[static_cast<std::size_t>(y)] = std::max(row_omega[static_cast<std::size_t>(y)], om);
          }
        }
        if (warp && touched(x, y)) {
          const Vec2 c{x + 0.5, y + 0.5};
          const Vec2 d = warp_point(c, normals, m, options.warp_px) - c;
          if (std::isfinite(d.x) && std::isfinite(d.y)) {
            h.disp[i] = d;
            row_disp[static_cast<std::size_t>(y)] = std::max(row_disp[static_cast<std::size_t>(y)], std::max(std::abs(d.x), std::abs(d.y)));
          }
        }
      }
  });
  for (int y = 0; y < H; ++y) {
    max_disp = std::max(max_disp, row_disp[static_cast<std::size_t>(y)]);
    max_omega = std::max(max_omega, row_omega[static_cast<std::size_t>(y)]);
  }
  if (!(max_omega > 0)) return {};  // nothing to draw

  h.col_lo.assign(static_cast<std::size_t>(h.Wu), h.Hv);
  h.col_hi.assign(static_cast<std::size_t>(h.Wu), -1);
  int u_min = h.Wu, u_max = -1;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (!touched(x, y)) continue;
      const int u = vertical ? x : y, v = vertical ? y : x;
      h.col_lo[static_cast<std::size_t>(u)] = std::min(h.col_lo[static_cast<std::size_t>(u)], v);
      h.col_hi[static_cast<std::size_t>(u)] = std::max(h.col_hi[static_cast<std::size_t>(u)], v);
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
    }
  if (u_min > u_max) return {};

  h.protos = prepare_prototypes(prototypes, vertical);
  for (const Prototype& p : h.protos)
    for (const Vec2& q : p.points) h.max_dev = std::max(h.max_dev, std::abs(q.x));

  // Candidates U_j = u0 + j step over every column a (deviated) prototype can reach.
  const double u0 = std::floor(u_min - h.max_dev) + 0.5 * step;
  const std::size_t count = static_cast<std::size_t>(std::max(0.0, std::ceil((u_max + 1 + h.max_dev - u0) / step)));

  // Bands of rows (pre-warp v), their height a function of the inputs only. Two bands of one
  // pass are a band apart; they cannot interact (nor share a grid cell) when that band is
  // taller than twice what a point can stray from its row plus the largest spacing.
  const double band_px = std::max(128.0, 2 * (max_disp + 1) + max_omega + 2 * PointGrid::kCell + 2);
  const int band_rows = static_cast<int>(std::ceil(band_px));
  const int bands = (h.Hv + band_rows - 1) / band_rows;
  std::vector<Hatcher::Sweep> sweeps(static_cast<std::size_t>(bands));
  for (int pass = 0; pass < 2; ++pass) {
    const std::size_t n = static_cast<std::size_t>(bands + 1 - pass) / 2;
    parallel_for(n, 1, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t k = b; k < e; ++k) {
        const int band = 2 * static_cast<int>(k) + pass;
        Hatcher::Sweep& s = sweeps[static_cast<std::size_t>(band)];
        s.v_lo = band * band_rows;
        s.v_hi = std::min(h.Hv, s.v_lo + band_rows);
        s.cache.assign(static_cast<std::size_t>(h.Hv), Mark{{kInf, kInf}, 0});
        for (std::size_t j = 0; j < count; ++j) {
          std::uint64_t key = j;
          if (h.policy == 2) key = 0;  // one chain for all
          h.candidate(s, u0 + static_cast<double>(j) * step, static_cast<std::uint32_t>(j), key);
        }
        s.cache = {};
      }
    });
  }
  std::vector<Polyline> out;
  if (line_of_piece) line_of_piece->clear();
  for (int pass = 0; pass < 2; ++pass)
    for (int k = pass; k < bands; k += 2) {
      Hatcher::Sweep& s = sweeps[static_cast<std::size_t>(k)];
      for (std::size_t i = 0; i < s.pieces.size(); ++i) {
        out.push_back(std::move(s.pieces[i]));
        if (line_of_piece) line_of_piece->push_back(static_cast<int>(s.piece_line[i]));
      }
    }
  return out;
}

}  // namespace inkmat
