#include <inkmat/output/plot_paths.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A move must gain more than this (px), plus a relative part of the lengths it compares
// (kRelativeGain), to be made: rounding noise must not make moves cycle.
constexpr double kMinGain = 1e-9;
constexpr double kRelativeGain = 1e-12;
// Neighbour-list length of the local search: 8 finds nearly all improving moves of these
// geometric instances (6 to 14 change the travel by < 0.2%); longer lists only cost time.
constexpr int kNeighbours = 8;
// Candidate moves of the greedy matching per end: its nearest few.
constexpr int kMatchNeighbours = 6;
// Iterated local search (RouteImprover::kick_and_search): kicks per mark, the longest run a
// kick moves, and the generator's seed. Strokes get ten times the kicks of dots: a kick
// costs a third as much there and gains far more (hatch patches want their strokes flipped
// in step, which single moves do not find), and there are fewer of them.
constexpr double kKicksPerDot = 0.3;
constexpr double kKicksPerStroke = 3;
constexpr int kKickRun = 10;
constexpr std::uint64_t kKickSeed = 0x5eed;

double distance2(Vec2 a, Vec2 b) { return dot(a - b, a - b); }
bool is_finite(Vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }
bool all_finite(const std::vector<Vec2>& points) { return std::all_of(points.begin(), points.end(), is_finite); }

// ---- point grid ---------------------------------------------------------------------------------

// Points bucketed on a uniform grid of ~2 points per cell, for nearest-point queries that look
// at a few cells instead of every point: this makes the greedy order, merging and the
// neighbour lists near-linear. Points can be removed (greedy order and merging use each once).
class PointGrid {
 public:
  explicit PointGrid(std::vector<Vec2> points);

  void remove(int id);
  /// The nearest live point within max_distance of q, ties to the lowest id; -1 if none.
  int nearest(Vec2 q, double max_distance = kInf) const;
  /// Up to k (<= kNeighbours) nearest live points to q that skip(id) does not exclude, nearest
  /// first, ties to the lowest id; returns how many were written to out.
  template <class Skip>
  int k_nearest(Vec2 q, int k, const Skip& skip, int* out) const;

 private:
  int cell_x(double x) const { return clamp_index((x - origin_.x) / cell_, nx_); }
  int cell_y(double y) const { return clamp_index((y - origin_.y) / cell_, ny_); }
  static int clamp_index(double f, int n) { return static_cast<int>(std::clamp(std::floor(f), 0.0, n - 1.0)); }
  /// Calls visit(id, squared distance) for the live points by rings of cells around q, until
  /// no point beyond can be nearer than bound_d2 (which visit may shrink).
  template <class Visit>
  void search(Vec2 q, const double& bound_d2, const Visit& visit) const;

  std::vector<Vec2> points_;
  Vec2 origin_;
  double cell_ = 1;
  int nx_ = 1, ny_ = 1;
  std::vector<int> cell_begin_;  // CSR over cells: ids_[cell_begin_[c] ..] are cell c's
  std::vector<int> cell_live_;   // the first cell_live_[c] of them are live
  std::vector<int> ids_;
  std::vector<int> slot_;  // id -> index in ids_
  int live_total_ = 0;
};

// The 0.1%..99.9% range of one coordinate: a few far outliers must not stretch the cells until
// the other points share one. Outliers land in the border cells; queries stay exact, since
// clamping to a box never lengthens a distance.
std::pair<double, double> robust_range(const std::vector<Vec2>& points, double Vec2::*coord) {
  std::vector<double> v(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) v[i] = points[i].*coord;
  const std::size_t cut = v.size() / 1000;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(cut), v.end());
  const double lo = v[cut];
  std::nth_element(v.begin(), v.end() - 1 - static_cast<std::ptrdiff_t>(cut), v.end());
  return {lo, v[v.size() - 1 - cut]};
}

PointGrid::PointGrid(std::vector<Vec2> points) : points_(std::move(points)) {
  const int n = static_cast<int>(points_.size());
  live_total_ = n;
  if (n > 0) {
    const auto [x0, x1] = robust_range(points_, &Vec2::x);
    const auto [y0, y1] = robust_range(points_, &Vec2::y);
    origin_ = {x0, y0};
    const double w = x1 - x0, h = y1 - y0;
    const double cells = std::max(1.0, n / 2.0);
    // The larger of the two keeps the cell count near `cells` for thin boxes too.
    cell_ = std::max(std::sqrt(w * h / cells), std::max(w, h) / cells);
    if (!(cell_ > 0)) cell_ = 1;
    nx_ = static_cast<int>(w / cell_) + 1;
    ny_ = static_cast<int>(h / cell_) + 1;
  }
  const std::size_t cell_count = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  cell_begin_.assign(cell_count + 1, 0);
  std::vector<int> cell_of(points_.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 p = points_[static_cast<std::size_t>(i)];
    cell_of[static_cast<std::size_t>(i)] = cell_y(p.y) * nx_ + cell_x(p.x);
    ++cell_begin_[static_cast<std::size_t>(cell_of[static_cast<std::size_t>(i)]) + 1];
  }
  for (std::size_t c = 0; c < cell_count; ++c) cell_begin_[c + 1] += cell_begin_[c];
  cell_live_.resize(cell_count);
  for (std::size_t c = 0; c < cell_count; ++c) cell_live_[c] = cell_begin_[c + 1] - cell_begin_[c];
  ids_.resize(points_.size());
  slot_.resize(points_.size());
  std::vector<int> fill(cell_begin_.begin(), cell_begin_.end() - 1);
  for (int i = 0; i < n; ++i) {
    const int s = fill[static_cast<std::size_t>(cell_of[static_cast<std::size_t>(i)])]++;
    ids_[static_cast<std::size_t>(s)] = i;
    slot_[static_cast<std::size_t>(i)] = s;
  }
}

void PointGrid::remove(int id) {
  const Vec2 p = points_[static_cast<std::size_t>(id)];
  const std::size_t c = static_cast<std::size_t>(cell_y(p.y) * nx_ + cell_x(p.x));
  const int s = slot_[static_cast<std::size_t>(id)];
  const int last = cell_begin_[c] + cell_live_[c] - 1;
  if (s > last) return;  // already removed
  const int other = ids_[static_cast<std::size_t>(last)];
  std::swap(ids_[static_cast<std::size_t>(s)], ids_[static_cast<std::size_t>(last)]);
  slot_[static_cast<std::size_t>(other)] = s;
  slot_[static_cast<std::size_t>(id)] = last;
  --cell_live_[c];
  --live_total_;
}

template <class Visit>
void PointGrid::search(Vec2 q, const double& bound_d2, const Visit& visit) const {
  if (live_total_ == 0) return;
  const double x_end = origin_.x + nx_ * cell_, y_end = origin_.y + ny_ * cell_;
  const Vec2 qc{std::clamp(q.x, origin_.x, x_end), std::clamp(q.y, origin_.y, y_end)};
  const int cx = cell_x(qc.x), cy = cell_y(qc.y);
  auto visit_cell = [&](int x, int y) {
    const std::size_t c = static_cast<std::size_t>(y * nx_ + x);
    const int begin = cell_begin_[c], end = begin + cell_live_[c];
    for (int s = begin; s < end; ++s) {
      const int id = ids_[static_cast<std::size_t>(s)];
      visit(id, distance2(points_[static_cast<std::size_t>(id)], q));
    }
  };
  for (int r = 0;; ++r) {
    if (r > 0) {
      // Cells of ring r and beyond lie outside the square of rings < r: no point there is
      // nearer than the gap from q to that square's sides (sides at the grid's border have
      // nothing beyond).
      double gap = kInf;
      if (cx - r >= 0) gap = std::min(gap, qc.x - (origin_.x + (cx - r + 1) * cell_));
      if (cx + r < nx_) gap = std::min(gap, origin_.x + (cx + r) * cell_ - qc.x);
      if (cy - r >= 0) gap = std::min(gap, qc.y - (origin_.y + (cy - r + 1) * cell_));
      if (cy + r < ny_) gap = std::min(gap, origin_.y + (cy + r) * cell_ - qc.y);
      if (gap == kInf) return;
      gap = std::max(gap, 0.0);
      if (gap * gap > bound_d2) return;
    }
    const int x0 = std::max(cx - r, 0), x1 = std::min(cx + r, nx_ - 1);
    for (int y = std::max(cy - r, 0); y <= std::min(cy + r, ny_ - 1); ++y) {
      if (y == cy - r || y == cy + r) {
        for (int x = x0; x <= x1; ++x) visit_cell(x, y);
      } else {
        if (cx - r >= 0) visit_cell(cx - r, y);
        if (cx + r < nx_) visit_cell(cx + r, y);
      }
    }
  }
}

int PointGrid::nearest(Vec2 q, double max_distance) const {
  int best = -1;
  double best_d2 = max_distance * max_distance;
  search(q, best_d2, [&](int id, double d2) {
    if (d2 < best_d2 || (d2 == best_d2 && (best < 0 || id < best))) {
      best = id;
      best_d2 = d2;
    }
  });
  return best;
}

template <class Skip>
int PointGrid::k_nearest(Vec2 q, int k, const Skip& skip, int* out) const {
  double found_d2[kNeighbours];
  int count = 0;
  double bound_d2 = kInf;
  search(q, bound_d2, [&](int id, double d2) {
    if (skip(id)) return;
    if (count == k && (d2 > found_d2[k - 1] || (d2 == found_d2[k - 1] && id > out[k - 1]))) return;
    // Insertion into the sorted list, the last one dropping out when full.
    int i = count < k ? count++ : k - 1;
    while (i > 0 && (found_d2[i - 1] > d2 || (found_d2[i - 1] == d2 && out[i - 1] > id))) {
      found_d2[i] = found_d2[i - 1];
      out[i] = out[i - 1];
      --i;
    }
    found_d2[i] = d2;
    out[i] = id;
    if (count == k) bound_d2 = found_d2[k - 1];
  });
  return count;
}

// ---- the ordering problem -----------------------------------------------------------------------

// The marks of one phase (a layer's strokes, or its dots) as the route sees them: each has a
// first and a last point; the pen enters at one and leaves at the other. Dots and closed
// lines have both at one point and no direction.
struct Marks {
  std::vector<Vec2> ends;                 // [2i] mark i's first point, [2i + 1] its last
  std::vector<std::uint8_t> no_direction;  // mark i's ends coincide
  int size() const { return static_cast<int>(no_direction.size()); }
};

struct Route {
  std::vector<int> order;               // marks in plotting order
  std::vector<std::uint8_t> reversed;   // per mark: entered at its last point
};

// Where the pen may enter each mark: both ends of an open stroke, every vertex of a closed one.
struct EntryChoices {
  std::vector<Vec2> at;         // the entry point
  std::vector<Vec2> leaves_at;  // where the pen is after the mark, entered there
  std::vector<int> mark;        // whose entry it is; a mark's entries are consecutive
  std::vector<int> first_of;    // per mark + 1: CSR into the entries
};

// Greedy nearest-entry order (vpype's linesort): the construction the local search starts
// from. Returns the chosen entry of each mark, in plotting order.
std::vector<int> greedy_entries(const EntryChoices& entries, Vec2 start) {
  PointGrid grid(entries.at);
  std::vector<int> chosen;
  const int marks = static_cast<int>(entries.first_of.size()) - 1;
  chosen.reserve(static_cast<std::size_t>(marks));
  Vec2 pen = start;
  for (int step = 0; step < marks; ++step) {
    const int e = grid.nearest(pen);
    if (e < 0) break;  // cannot happen: every mark has an entry
    const int m = entries.mark[static_cast<std::size_t>(e)];
    const std::size_t mark = static_cast<std::size_t>(m);
    for (int j = entries.first_of[mark]; j < entries.first_of[mark + 1]; ++j) grid.remove(j);
    chosen.push_back(e);
    pen = entries.leaves_at[static_cast<std::size_t>(e)];
  }
  return chosen;
}

// ---- local search -------------------------------------------------------------------------------

// Local search on the route, driven by neighbour lists and a queue of marks to look at
// (don't-look bits): 2-opt, Or-opt and sequential 3-opt, then iterated local search. The
// greedy order leaves long jumps where it ran out of near marks, ~20% above the best route
// for stipples; these moves take most of that back.
//
// The route is kept as a cycle through the marks and a depot mark that stands for the pen's
// start: its last point is the start, its first point is "anywhere" (0 from every point), so
// the closing jump back to it is free and the cycle's cost is the open route's travel. Marks
// have two ends (endpoint 2i: first point, 2i + 1: last); a flipped mark is entered at its
// last point. Every move is a sequence of 2-opt moves on the array of marks (reversing a run
// reverses the order and flips every mark in it); the shorter side of the cycle is reversed.
class RouteImprover {
 public:
  /// Builds what does not depend on where the pen starts: the neighbour lists and the
  /// greedy matching's paths; a layer's dots are prepared so while its strokes are ordered.
  explicit RouteImprover(const Marks& marks);
  void set_start(Vec2 start);
  /// The greedy matching's paths chained from the start (see link_greedily).
  Route greedy_matching() const;
  /// Pen-up travel of a route through these marks.
  double travel(const Route& route) const;
  /// The route to start from.
  void set_route(const Route& route);
  /// The route set, improved by local search and then by `kicks` kicks.
  Route improve(long kicks);

 private:
  int next(int p) const { return p + 1 == size_ ? 0 : p + 1; }
  int prev(int p) const { return p == 0 ? size_ - 1 : p - 1; }
  std::size_t at(int i) const { return static_cast<std::size_t>(i); }
  bool is_exit(int e) const { return (e & 1) != flip_[at(e >> 1)]; }
  int entry_of(int mark) const { return 2 * mark + (flip_[at(mark)] ? 1 : 0); }
  int exit_of(int mark) const { return 2 * mark + (flip_[at(mark)] ? 0 : 1); }
  int position(int e) const { return pos_[at(e >> 1)]; }
  /// The endpoint joined to e by a pen-up move.
  int partner(int e) const {
    const int p = position(e);
    return is_exit(e) ? entry_of(order_[at(next(p))]) : exit_of(order_[at(prev(p))]);
  }
  double dist(int e, int f) const {
    if (e == free_end_ || f == free_end_) return 0;
    return length(ends_[at(e)] - ends_[at(f)]);
  }
  /// The endpoint of neighbour y's mark that plays the given role (for marks without a
  /// direction either end), -1 if y's end plays the other.
  int with_role(int y, bool exit) const {
    const int mark = y >> 1;
    if (no_direction_[at(mark)]) return exit ? exit_of(mark) : entry_of(mark);
    return is_exit(y) == exit ? y : -1;
  }
  const int* neighbours(int e) const { return &neighbours_[at((no_direction_[at(e >> 1)] ? e & ~1 : e) * kNeighbours)]; }
  int neighbour_count(int e) const { return neighbour_count_[at(no_direction_[at(e >> 1)] ? e & ~1 : e)]; }

  void build_neighbour_lists();
  void link_greedily();
  void reverse_run(int i, int j, int len);
  void reverse_positions(int i, int j);
  void two_opt_move(int a, int b, int c, int d);
  /// Each makes the best improving move it finds and returns its change of travel (< 0), or 0.
  double try_two_opt(int x);
  double try_or_opt(int mark);
  double try_three_opt(int t1);
  /// Position x lies on the run from position a forward to position b.
  bool on_run(int a, int x, int b) const { return (x - a + size_) % size_ <= (b - a + size_) % size_; }
  void touch(int e);
  /// Runs the queue empty; returns the change of travel.
  double search_queue();
  void kick_and_search(std::uint64_t& random);

  int marks_;      // real marks; mark marks_ is the depot
  int size_;       // marks_ + 1
  int free_end_;   // the depot's "anywhere" end
  std::vector<Vec2> ends_;
  std::vector<std::uint8_t> no_direction_;
  std::vector<int> order_, pos_;
  std::vector<std::uint8_t> flip_;
  std::vector<int> neighbours_, neighbour_count_;
  std::vector<int> linked_;  // greedy matching: the end joined to each end, -1 if none
  std::deque<int> queue_;
  std::vector<std::uint8_t> queued_;
  // A safety net: moves left before the search stops. Routes take a few per mark; only a
  // cycle of moves that do not really gain (a bug, or rounding) would reach it.
  long moves_left_ = 0;
  bool journal_on_ = false;
  std::vector<std::pair<int, int>> journal_;  // runs reversed since the last kick, to undo it
};

RouteImprover::RouteImprover(const Marks& marks)
    : marks_(marks.size()), size_(marks.size() + 1), free_end_(2 * marks.size()) {
  ends_ = marks.ends;
  ends_.push_back({0, 0});  // the free end: never read as a point
  ends_.push_back({0, 0});  // the start: see set_start
  no_direction_ = marks.no_direction;
  no_direction_.push_back(0);
  queued_.assign(at(size_), 0);
  build_neighbour_lists();
  link_greedily();
}

// The start's neighbour list, by brute force (once per route). Other ends' lists leave the
// start out, so that they can be built before it is known.
void RouteImprover::set_start(Vec2 start) {
  const int s = free_end_ + 1;
  ends_[at(s)] = start;
  int* row = &neighbours_[at(s * kNeighbours)];
  double found_d2[kNeighbours];
  int count = 0;
  for (int e = 0; e < free_end_; ++e) {
    if ((e & 1) && no_direction_[at(e >> 1)]) continue;
    const double d2 = distance2(ends_[at(e)], start);
    if (count == kNeighbours && d2 >= found_d2[kNeighbours - 1]) continue;
    int i = count < kNeighbours ? count++ : kNeighbours - 1;
    for (; i > 0 && found_d2[i - 1] > d2; --i) {
      found_d2[i] = found_d2[i - 1];
      row[i] = row[i - 1];
    }
    found_d2[i] = d2;
    row[i] = e;
  }
  neighbour_count_[at(s)] = count;
}

void RouteImprover::set_route(const Route& route) {
  flip_.assign(at(size_), 0);
  order_.assign(1, marks_);
  for (std::size_t k = 0; k < route.order.size(); ++k) {
    order_.push_back(route.order[k]);
    flip_[at(route.order[k])] = route.reversed[k];
  }
  pos_.resize(at(size_));
  for (int p = 0; p < size_; ++p) pos_[at(order_[at(p)])] = p;
}

double RouteImprover::travel(const Route& route) const {
  double total = 0;
  Vec2 pen = ends_[at(free_end_ + 1)];
  for (std::size_t k = 0; k < route.order.size(); ++k) {
    const int e = 2 * route.order[k] + (route.reversed[k] ? 1 : 0);
    total += length(ends_[at(e)] - pen);
    pen = ends_[at(e ^ 1)];
  }
  return total;
}

// Greedy matching (the "greedy edge" construction): take the pen-up moves between ends of
// different marks from the shortest up, each end used once and no cycle closed, then chain
// the resulting paths nearest end first from the start. Its routes are ~10% shorter than
// nearest-neighbour ones, which never look back at the marks they leave behind, and the
// local search ends lower from there.
void RouteImprover::link_greedily() {
  struct Candidate {
    double length;
    int a, b;  // neighbour-list rows: the ends, either end for marks without a direction
  };
  std::vector<Candidate> candidates;
  for (int e = 0; e < free_end_; ++e) {
    if ((e & 1) && no_direction_[at(e >> 1)]) continue;
    const int* list = neighbours(e);
    for (int k = 0, count = std::min(kMatchNeighbours, neighbour_count(e)); k < count; ++k)
      if (e < list[k]) candidates.push_back({dist(e, list[k]), e, list[k]});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& x, const Candidate& y) {
    return x.length < y.length || (x.length == y.length && (x.a < y.a || (x.a == y.a && x.b < y.b)));
  });
  std::vector<int>& linked = linked_;
  linked.assign(at(2 * size_), -1);
  std::vector<int> parent(at(size_));          // union-find over marks: paths so far
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int m) {
    while (parent[at(m)] != m) m = parent[at(m)] = parent[at(parent[at(m)])];
    return m;
  };
  auto free_end_of = [&](int row) {  // the row's end that has no move yet, or -1
    if (linked[at(row)] < 0) return row;
    if (no_direction_[at(row >> 1)] && linked[at(row + 1)] < 0) return row + 1;
    return -1;
  };
  for (const Candidate& c : candidates) {
    const int a = free_end_of(c.a), b = free_end_of(c.b);
    if (a < 0 || b < 0 || root(a >> 1) == root(b >> 1)) continue;
    linked[at(a)] = b;
    linked[at(b)] = a;
    parent[at(root(a >> 1))] = root(b >> 1);
  }
}

Route RouteImprover::greedy_matching() const {
  const std::vector<int>& linked = linked_;
  // Chain the paths: follow the moves from the start; where a path ends, jump to the
  // nearest end of a path not yet taken.
  std::vector<int> grid_end;
  std::vector<Vec2> points;
  for (int e = 0; e < free_end_; ++e) {
    if (linked[at(e)] >= 0) continue;
    if ((e & 1) && no_direction_[at(e >> 1)] && linked[at(e - 1)] < 0) continue;  // one point
    grid_end.push_back(e);
    points.push_back(ends_[at(e)]);
  }
  PointGrid path_ends(points);
  std::vector<int> grid_id(at(free_end_), -1);
  for (std::size_t g = 0; g < grid_end.size(); ++g) grid_id[at(grid_end[g])] = static_cast<int>(g);
  auto take = [&](int mark) {
    for (const int e : {2 * mark, 2 * mark + 1})
      if (grid_id[at(e)] >= 0) path_ends.remove(grid_id[at(e)]);
  };
  Route route;
  int exit = free_end_ + 1;
  while (static_cast<int>(route.order.size()) < marks_) {
    int entry = linked[at(exit)];
    if (entry < 0) {
      const int g = path_ends.nearest(ends_[at(exit)]);
      if (g < 0) break;  // cannot happen: a mark not yet taken has a free end
      entry = grid_end[at(g)];
    }
    const int mark = entry >> 1;
    take(mark);
    route.order.push_back(mark);
    route.reversed.push_back(static_cast<std::uint8_t>(entry & 1));
    exit = entry ^ 1;
  }
  return route;
}

// The K nearest ends of other marks, for each end (one list per mark without a direction).
// Built in parallel: each list depends only on the points, so the thread count cannot change it.
void RouteImprover::build_neighbour_lists() {
  std::vector<int> endpoint_of;  // grid id -> endpoint
  std::vector<Vec2> points;
  for (int e = 0; e < free_end_; ++e) {
    if ((e & 1) && no_direction_[at(e >> 1)]) continue;
    endpoint_of.push_back(e);
    points.push_back(ends_[at(e)]);
  }
  const PointGrid grid(points);
  neighbours_.assign(at(2 * size_ * kNeighbours), -1);
  neighbour_count_.assign(at(2 * size_), 0);
  parallel_for(endpoint_of.size(), 2048, [&](std::size_t begin, std::size_t end, int) {
    for (std::size_t g = begin; g < end; ++g) {
      const int e = endpoint_of[g];
      int* row = &neighbours_[at(e * kNeighbours)];
      auto same_mark = [&](int id) { return endpoint_of[at(id)] >> 1 == e >> 1; };
      const int count = grid.k_nearest(points[g], kNeighbours, same_mark, row);
      for (int j = 0; j < count; ++j) row[j] = endpoint_of[at(row[j])];
      neighbour_count_[at(e)] = count;
    }
  });
}

// Reverses the run of positions i..j (cyclic, inclusive), or the rest of the cycle if that is
// shorter: the same cycle read the other way, which costs the same.
void RouteImprover::reverse_positions(int i, int j) {
  int len = (j - i + size_) % size_ + 1;
  if (2 * len > size_) {
    const int rest_begin = next(j), rest_end = prev(i);
    i = rest_begin;
    j = rest_end;
    len = size_ - len;
  }
  if (len == 0) return;
  if (journal_on_) journal_.emplace_back(i, j);
  reverse_run(i, j, len);
}

// Reverses positions i..j (cyclic, len of them), flipping each mark: its own inverse.
void RouteImprover::reverse_run(int i, int j, int len) {
  for (int s = 0; s < len / 2; ++s) {
    const int a = order_[at(i)], b = order_[at(j)];
    order_[at(i)] = b;
    order_[at(j)] = a;
    pos_[at(a)] = j;
    pos_[at(b)] = i;
    flip_[at(a)] ^= 1;
    flip_[at(b)] ^= 1;
    i = next(i);
    j = prev(j);
  }
  if (len % 2 == 1) flip_[at(order_[at(i)])] ^= 1;
}

// Replaces the pen-up moves (a, b) and (c, d) by (a, c) and (b, d), where the cycle reads
// a b ... c d in one direction (a and c play the same role).
void RouteImprover::two_opt_move(int a, int b, int c, int d) {
  static_cast<void>(d);
  if (is_exit(a)) {
    reverse_positions(position(b), position(c));
  } else {
    reverse_positions(position(c), position(b));
  }
}

void RouteImprover::touch(int e) {
  const int mark = e >> 1;
  if (queued_[at(mark)]) return;
  queued_[at(mark)] = 1;
  queue_.push_back(mark);
}

// 2-opt from endpoint x: replace x's pen-up move (x, x2) and another (y, y2) by (x, y) and
// (x2, y2), trying y among x's neighbours nearer than x2. For strokes this reverses the run
// between, flipping each stroke in it; with y2 the free end it reverses the route's tail.
double RouteImprover::try_two_opt(int x) {
  if (x == free_end_) return 0;
  const bool x_exit = is_exit(x);
  const int x2 = partner(x);
  const double g1 = dist(x, x2);
  if (g1 <= kMinGain) return 0;
  double best_delta = -kMinGain;
  int best_y = -1, best_y2 = -1;
  const int* list = neighbours(x);
  for (int k = 0, count = neighbour_count(x); k < count; ++k) {
    const double dxy = dist(x, list[k]);
    if (dxy >= g1) break;
    const int y = with_role(list[k], x_exit);
    if (y < 0) continue;
    const int y2 = partner(y);
    const double yy2 = dist(y, y2);
    const double delta = dxy + dist(x2, y2) - g1 - yy2;
    if (delta < best_delta && delta < -kRelativeGain * (g1 + yy2)) {
      best_delta = delta;
      best_y = y;
      best_y2 = y2;
    }
  }
  if (best_y < 0) return 0;
  two_opt_move(x, x2, best_y, best_y2);
  for (const int e : {x, x2, best_y, best_y2}) touch(e);
  return best_delta;
}

// Or-opt: move a run of 1-3 marks that starts or ends at `mark` between two other marks,
// possibly reversed, trying places next to the neighbours of the run's two ends.
double RouteImprover::try_or_opt(int mark) {
  for (int len = 1; len <= 3 && size_ - len >= 3; ++len) {
    for (int anchor = 0; anchor < (len == 1 ? 1 : 2); ++anchor) {
      const int first = anchor == 0 ? pos_[at(mark)] : (pos_[at(mark)] - len + 1 + size_) % size_;
      const int last = (first + len - 1) % size_;
      const int s1 = entry_of(order_[at(first)]), s2 = exit_of(order_[at(last)]);
      const int p = partner(s1), n = partner(s2);
      const double removal_gain = dist(p, s1) + dist(s2, n) - dist(p, n);
      if (removal_gain <= kMinGain) continue;
      const int before = prev(first);
      double best_delta = -kMinGain;
      int best_c = -1, best_d = -1;
      bool best_reversed = false;
      for (const int s : {s1, s2}) {
        if (s == free_end_) continue;
        const int* list = neighbours(s);
        for (int k = 0, count = neighbour_count(s); k < count; ++k) {
          if (dist(s, list[k]) >= removal_gain) break;
          for (const bool exit : {true, false}) {
            const int y = with_role(list[k], exit);
            if (y < 0) continue;
            const int c = exit ? y : partner(y), d = exit ? partner(y) : y;  // the move (c, d)
            if ((position(c) - before + size_) % size_ <= len) continue;     // touches the run
            const double cd = dist(c, d);
            const double forward = dist(c, s1) + dist(s2, d) - cd, backward = dist(c, s2) + dist(s1, d) - cd;
            const double delta = std::min(forward, backward) - removal_gain;
            if (delta < best_delta && delta < -kRelativeGain * (cd + removal_gain + dist(p, n))) {
              best_delta = delta;
              best_c = c;
              best_d = d;
              best_reversed = backward < forward;
            }
          }
        }
      }
      if (best_c < 0) continue;
      // p s1..s2 n .. c d  ->  p c .. n s2..s1 d  ->  p n .. c s2..s1 d  (-> p n .. c s1..s2 d)
      two_opt_move(p, s1, best_c, best_d);
      two_opt_move(p, best_c, n, s2);
      if (!best_reversed) two_opt_move(best_c, s2, s1, best_d);
      for (const int e : {p, s1, s2, n, best_c, best_d}) touch(e);
      return best_delta;
    }
  }
  return 0;
}

// Sequential 3-opt from endpoint t1, the moves 2-opt cannot make: drop (t1, t2), add (t2, t3)
// where t3 plays the other role than t2 (closing (t4, t1) would split the route in two), drop
// (t3, t4); that cuts off the run A from t2 to t3 as a cycle, which a third exchange, (t5, t6)
// inside A dropped and (t4, t5), (t6, t1) added, splices back in: A's two parts swapped, or
// each reversed in place. t3 and t5 come from neighbour lists, each step gaining so far.
double RouteImprover::try_three_opt(int t1) {
  if (t1 == free_end_) return 0;
  const int t2 = partner(t1);
  const double g1 = dist(t1, t2);
  if (g1 <= kMinGain) return 0;
  const bool forward = !is_exit(t2);  // the run A goes from t2 forward through the array
  double best_delta = -kMinGain;
  int best[4] = {-1, -1, -1, -1};  // t3 .. t6
  const int* list3 = neighbours(t2);
  for (int k3 = 0, n3 = neighbour_count(t2); k3 < n3; ++k3) {
    const double d23 = dist(t2, list3[k3]);
    if (d23 >= g1) break;
    const int t3 = with_role(list3[k3], !is_exit(t2));
    if (t3 < 0 || t3 >> 1 == t1 >> 1) continue;
    const int t4 = partner(t3);
    const int lo = forward ? position(t2) : position(t3), hi = forward ? position(t3) : position(t2);
    const double g2 = g1 - d23 + dist(t3, t4);
    const int* list5 = neighbours(t4);
    for (int k5 = 0, n5 = t4 == free_end_ ? 0 : neighbour_count(t4); k5 < n5; ++k5) {
      const double d45 = dist(t4, list5[k5]);
      if (d45 >= g2) break;
      for (const bool exit : {true, false}) {
        const int t5 = with_role(list5[k5], exit);
        if (t5 < 0 || !on_run(lo, position(t5), hi)) continue;
        const int t6 = partner(t5);
        if (!on_run(lo, position(t6), hi)) continue;
        const double d56 = dist(t5, t6), d61 = dist(t6, t1);
        const double delta = d23 + d45 + d61 - g1 - dist(t3, t4) - d56;
        if (delta < best_delta && delta < -kRelativeGain * (g1 + d56 + dist(t3, t4))) {
          best_delta = delta;
          best[0] = t3;
          best[1] = t4;
          best[2] = t5;
          best[3] = t6;
        }
      }
    }
  }
  if (best[0] < 0) return 0;
  const int t3 = best[0], t4 = best[1], t5 = best[2], t6 = best[3];
  if (is_exit(t5) == is_exit(t1)) {
    // t1 t2 A1 t5 t6 A2 t3 t4  ->  t1 t3 A2~ t6 t5 A1~ t2 t4  ->  t1 t6 A2 t3 t5 A1~ t2 t4
    //                           ->  t1 t6 A2 t3 t2 A1 t5 t4
    two_opt_move(t1, t2, t3, t4);
    two_opt_move(t1, t3, t6, t5);
    two_opt_move(t3, t5, t2, t4);
  } else {
    // t1 t2 A1 t6 t5 A2 t3 t4  ->  t1 t6 A1~ t2 t5 A2 t3 t4  ->  t1 t6 A1~ t2 t3 A2~ t5 t4
    two_opt_move(t1, t2, t6, t5);
    two_opt_move(t2, t5, t3, t4);
  }
  for (const int e : {t1, t2, t3, t4, t5, t6}) touch(e);
  return best_delta;
}

double RouteImprover::search_queue() {
  double change = 0;
  while (!queue_.empty()) {
    if (moves_left_ <= 0) {
      for (const int m : queue_) queued_[at(m)] = 0;
      queue_.clear();
      break;
    }
    const int mark = queue_.front();
    queue_.pop_front();
    queued_[at(mark)] = 0;
    double delta = try_two_opt(entry_of(mark));
    if (delta == 0) delta = try_two_opt(exit_of(mark));
    if (delta == 0) delta = try_or_opt(mark);
    // After kicks 3-opt is left out: the searches take a third less time for about the same gain.
    if (delta == 0 && !journal_on_) delta = try_three_opt(entry_of(mark));
    if (delta == 0 && !journal_on_) delta = try_three_opt(exit_of(mark));
    if (delta != 0) {
      touch(2 * mark);
      --moves_left_;
    }
    change += delta;
  }
  return change;
}

// Iterated local search: a local optimum of 2-opt and Or-opt is still ~5% above the best
// route; kicking it out (a double bridge on a short stretch of the route: A B C D -> A C B D,
// a move the local search cannot undo one step at a time), searching again from the kicked
// marks and keeping the result only if it is shorter takes off a few percent more. The
// kicks are drawn from a fixed-seed generator: the same input gives the same route.
void RouteImprover::kick_and_search(std::uint64_t& random) {
  const int max_run = std::min(kKickRun, (size_ - 2) / 4);
  auto draw = [&](int n) { return static_cast<int>(unit_double(mix64(random++)) * n); };
  const int p = draw(size_);
  const int l1 = 1 + draw(max_run), l2 = 1 + draw(max_run);
  const int b1 = (p + 1) % size_, b2 = (p + l1) % size_, c1 = (b2 + 1) % size_, c2 = (p + l1 + l2) % size_,
            after = (c2 + 1) % size_;
  const int a = exit_of(order_[at(p)]), e_b1 = entry_of(order_[at(b1)]), e_b2 = exit_of(order_[at(b2)]),
            e_c1 = entry_of(order_[at(c1)]), e_c2 = exit_of(order_[at(c2)]), d = entry_of(order_[at(after)]);
  const double kick = dist(a, e_c1) + dist(e_c2, e_b1) + dist(e_b2, d) - dist(a, e_b1) - dist(e_b2, e_c1) - dist(e_c2, d);
  journal_.clear();
  journal_on_ = true;
  // B C -> C~ B~ -> C B: three reversals of at most half the cycle.
  reverse_positions(b1, c2);
  reverse_positions(b1, (p + l2) % size_);
  reverse_positions((p + l2 + 1) % size_, c2);
  for (const int e : {a, e_b1, e_b2, e_c1, e_c2, d}) touch(e);
  const double change = kick + search_queue();
  journal_on_ = false;
  if (change < -kMinGain) return;
  for (auto it = journal_.rbegin(); it != journal_.rend(); ++it)
    reverse_run(it->first, it->second, (it->second - it->first + size_) % size_ + 1);
}

Route RouteImprover::improve(long kicks) {
  moves_left_ = 100L * (size_ + kicks);
  for (int p = 1; p < size_; ++p) touch(2 * order_[at(p)]);
  search_queue();
  if (size_ >= 8) {
    std::uint64_t random = kKickSeed;
    for (long k = 0; k < kicks; ++k) kick_and_search(random);
  }
  // Read the cycle from the depot, in the direction that leaves it at the start.
  Route route;
  const int depot = pos_[at(marks_)];
  const bool backward = flip_[at(marks_)] != 0;
  for (int k = 1; k < size_; ++k) {
    const int mark = order_[at(backward ? (depot - k + size_) % size_ : (depot + k) % size_)];
    route.order.push_back(mark);
    route.reversed.push_back(static_cast<std::uint8_t>(flip_[at(mark)] ^ (backward ? 1 : 0)));
  }
  return route;
}

// The shorter of the greedy route and the greedy matching's, improved by local search and
// `kicks` kicks.
Route improve_route(RouteImprover& improver, Vec2 start, const Route& greedy, long kicks) {
  improver.set_start(start);
  const Route matched = improver.greedy_matching();
  improver.set_route(improver.travel(matched) < improver.travel(greedy) ? matched : greedy);
  return improver.improve(kicks);
}

long kicks_for(int marks, double per_mark) { return static_cast<long>(per_mark * marks); }

// ---- merging -----------------------------------------------------------------------------------

// vpype's linemerge: each open stroke, in input order, is extended at its last point and then
// at its first by the nearest unused stroke end within the tolerance (that stroke reversed if
// need be), until no end is in reach. The joint is the pen-down segment between the two ends.
std::vector<Polyline> merge_strokes(const std::vector<Polyline>& open, double tolerance) {
  const int n = static_cast<int>(open.size());
  std::vector<Vec2> ends;  // [2s] stroke s's first point, [2s + 1] its last
  for (const Polyline& s : open) {
    ends.push_back(s.points.front());
    ends.push_back(s.points.back());
  }
  PointGrid grid(ends);
  std::vector<std::uint8_t> used(open.size(), 0);
  auto take = [&](int s) {
    used[static_cast<std::size_t>(s)] = 1;
    grid.remove(2 * s);
    grid.remove(2 * s + 1);
  };
  struct Piece {
    int stroke;
    bool reversed;
  };
  std::vector<Polyline> merged;
  for (int s = 0; s < n; ++s) {
    if (used[static_cast<std::size_t>(s)]) continue;
    take(s);
    std::vector<Piece> tail, head;
    Vec2 tail_end = ends[static_cast<std::size_t>(2 * s + 1)];
    for (int e; (e = grid.nearest(tail_end, tolerance)) >= 0;) {
      take(e / 2);
      const bool reversed = (e & 1) != 0;  // met at its last point: drawn backwards
      tail.push_back({e / 2, reversed});
      tail_end = ends[static_cast<std::size_t>(reversed ? e - 1 : e + 1)];
    }
    Vec2 head_end = ends[static_cast<std::size_t>(2 * s)];
    for (int e; (e = grid.nearest(head_end, tolerance)) >= 0;) {
      take(e / 2);
      const bool reversed = (e & 1) == 0;  // met at its first point: drawn backwards before us
      head.push_back({e / 2, reversed});
      head_end = ends[static_cast<std::size_t>(reversed ? e + 1 : e - 1)];
    }
    Polyline line;
    auto append = [&](const Piece& piece) {
      const std::vector<Vec2>& p = open[static_cast<std::size_t>(piece.stroke)].points;
      if (piece.reversed) {
        line.points.insert(line.points.end(), p.rbegin(), p.rend());
      } else {
        line.points.insert(line.points.end(), p.begin(), p.end());
      }
    };
    for (auto it = head.rbegin(); it != head.rend(); ++it) append(*it);
    append({s, false});
    for (const Piece& piece : tail) append(piece);
    merged.push_back(std::move(line));
  }
  return merged;
}

// ---- one layer ----------------------------------------------------------------------------------

// The index of the vertex nearest p (ties: the first).
std::size_t nearest_vertex(const std::vector<Vec2>& points, Vec2 p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    if (distance2(points[i], p) < distance2(points[best], p)) best = i;
  return best;
}

void add_entry(EntryChoices& entries, Vec2 at, Vec2 leaves_at, int mark) {
  entries.at.push_back(at);
  entries.leaves_at.push_back(leaves_at);
  entries.mark.push_back(mark);
}

// The strokes (finite, not empty) in plotting order from `pen`; pen is left where the last ends.
std::vector<Polyline> order_strokes(std::vector<Polyline> strokes, Vec2& pen) {
  const int n = static_cast<int>(strokes.size());
  Marks marks;
  EntryChoices entries;
  for (int i = 0; i < n; ++i) {
    const Polyline& s = strokes[static_cast<std::size_t>(i)];
    const Vec2 first = s.points.front(), last = s.points.back();
    entries.first_of.push_back(static_cast<int>(entries.at.size()));
    if (s.closed) {
      for (const Vec2& v : s.points) add_entry(entries, v, v, i);
      marks.ends.insert(marks.ends.end(), {first, first});  // the vertex is chosen below
    } else {
      add_entry(entries, first, last, i);
      if (last != first) add_entry(entries, last, first, i);
      marks.ends.insert(marks.ends.end(), {first, last});
    }
    marks.no_direction.push_back(s.closed || first == last ? 1 : 0);
  }
  entries.first_of.push_back(static_cast<int>(entries.at.size()));

  Route route;
  for (const int e : greedy_entries(entries, pen)) {
    const int m = entries.mark[static_cast<std::size_t>(e)];
    const int option = e - entries.first_of[static_cast<std::size_t>(m)];
    route.order.push_back(m);
    route.reversed.push_back(!strokes[static_cast<std::size_t>(m)].closed && option == 1 ? 1 : 0);
    if (strokes[static_cast<std::size_t>(m)].closed) {
      const Vec2 vertex = entries.at[static_cast<std::size_t>(e)];
      marks.ends[static_cast<std::size_t>(2 * m)] = marks.ends[static_cast<std::size_t>(2 * m + 1)] = vertex;
    }
  }
  if (n >= 2) {
    RouteImprover improver(marks);
    route = improve_route(improver, pen, route, kicks_for(n, kKicksPerStroke));
  }

  std::vector<Polyline> out;
  out.reserve(strokes.size());
  for (std::size_t k = 0; k < route.order.size(); ++k) {
    Polyline line = std::move(strokes[static_cast<std::size_t>(route.order[k])]);
    if (line.closed) {
      // Where the pen really arrives, which the route's choice of vertex need not be.
      const std::size_t v = nearest_vertex(line.points, pen);
      std::rotate(line.points.begin(), line.points.begin() + static_cast<std::ptrdiff_t>(v), line.points.end());
      pen = line.points.front();
    } else {
      // A stroke whose ends coincide keeps its direction: reversing it gains nothing.
      if (route.reversed[k] && line.points.front() != line.points.back()) {
        std::reverse(line.points.begin(), line.points.end());
      }
      pen = line.points.back();
    }
    out.push_back(std::move(line));
  }
  return out;
}

// A layer's dots as marks, with what their route needs that does not depend on the start.
struct DotRoute {
  Marks marks;
  EntryChoices entries;
  std::optional<RouteImprover> improver;  // for two dots or more
};

void prepare_dots(const std::vector<Vec2>& dots, DotRoute& prepared) {
  const int n = static_cast<int>(dots.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 p = dots[static_cast<std::size_t>(i)];
    prepared.entries.first_of.push_back(i);
    add_entry(prepared.entries, p, p, i);
    prepared.marks.ends.insert(prepared.marks.ends.end(), {p, p});
    prepared.marks.no_direction.push_back(1);
  }
  prepared.entries.first_of.push_back(n);
  if (n >= 2) prepared.improver.emplace(prepared.marks);
}

// The dots (finite) in plotting order from `pen`; pen is left at the last.
std::vector<Vec2> order_dots(const std::vector<Vec2>& dots, DotRoute& prepared, Vec2& pen) {
  Route route;
  route.order = greedy_entries(prepared.entries, pen);  // one entry per dot: entry id = dot id
  route.reversed.assign(route.order.size(), 0);
  if (prepared.improver) {
    route = improve_route(*prepared.improver, pen, route, kicks_for(static_cast<int>(dots.size()), kKicksPerDot));
  }
  std::vector<Vec2> out;
  out.reserve(dots.size());
  for (const int m : route.order) out.push_back(dots[static_cast<std::size_t>(m)]);
  if (!out.empty()) pen = out.back();
  return out;
}

DrawingLayer optimize_layer(const DrawingLayer& layer, const PathOptimizeOptions& o, Vec2& pen) {
  DrawingLayer out;
  out.id = layer.id;
  // Marks with a non-finite coordinate have no place on the page to sort by: kept as they
  // are, after the others.
  std::vector<Polyline> open, closed, unplaced_strokes;
  for (const Polyline& s : layer.strokes) {
    if (s.points.empty()) continue;
    if (!all_finite(s.points)) {
      unplaced_strokes.push_back(s);
    } else {
      (s.closed ? closed : open).push_back(s);
    }
  }
  if (o.merge_tolerance_px > 0) open = merge_strokes(open, o.merge_tolerance_px);
  std::vector<Polyline> strokes = std::move(open);
  strokes.insert(strokes.end(), std::make_move_iterator(closed.begin()), std::make_move_iterator(closed.end()));
  std::vector<Vec2> dots, unplaced_dots;
  for (const Vec2& p : layer.dots) (is_finite(p) ? dots : unplaced_dots).push_back(p);

  // The dots start where the strokes end, but their neighbour lists and greedy matching do
  // not depend on that: built on the second core while the strokes are ordered.
  DotRoute dot_route;
  parallel_invoke([&] { out.strokes = order_strokes(std::move(strokes), pen); },
                  [&] { prepare_dots(dots, dot_route); });
  out.strokes.insert(out.strokes.end(), unplaced_strokes.begin(), unplaced_strokes.end());
  out.dots = order_dots(dots, dot_route, pen);
  out.dots.insert(out.dots.end(), unplaced_dots.begin(), unplaced_dots.end());
  return out;
}

}  // namespace

Drawing optimize_paths(const Drawing& d, const PathOptimizeOptions& o) {
  Drawing out;
  out.width = d.width;
  out.height = d.height;
  Vec2 pen = is_finite(o.start) ? o.start : Vec2{0, 0};
  for (const DrawingLayer& layer : d.layers) out.layers.push_back(optimize_layer(layer, o, pen));
  return out;
}

double pen_up_travel(const Drawing& d, Vec2 start) {
  double travel = 0;
  Vec2 pen = start;
  for (const DrawingLayer& layer : d.layers) {
    for (const Polyline& s : layer.strokes) {
      if (s.points.empty()) continue;
      travel += length(s.points.front() - pen);
      pen = s.closed ? s.points.front() : s.points.back();
    }
    for (const Vec2& p : layer.dots) {
      travel += length(p - pen);
      pen = p;
    }
  }
  return travel;
}

}  // namespace inkmat
