// Tests of output/plot_paths: optimize_paths keeps every mark (dots as a multiset, strokes as
// pieces in order or reversed, closed ones rotated, pen-down length plus the merge joints),
// joins strokes only within the tolerance, starts closed lines at the vertex nearest the pen,
// is deterministic at any thread count, survives degenerate input, and cuts pen-up travel to
// <= 0.85 of a greedy nearest-end order (vpype's linesort), which is written here, apart
// from the module. Set up /tmp/plotdata (inkmat's own SVG outputs) to also check real drawings.
#include <inkmat/output/plot_paths.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <inkmat/core/polyline.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "test_support.h"

namespace inkmat {
namespace {

constexpr double kGoal = 0.85;

// ---- travel and the greedy reference ----------------------------------------------------------

/// Pen-up travel, computed here from the definition: the pen goes to each mark's first point
/// and ends a stroke at its last (a closed one at its first), a dot at itself.
double travel_of(const Drawing& d, Vec2 start = {0, 0}) {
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

/// Travel of the greedy order with reversal (vpype's linesort), by brute force: per layer,
/// go to the nearest entry of a remaining stroke (either end of an open one, any vertex of a
/// closed one), then to the nearest remaining dot; layers in order from `start`.
double greedy_travel(const Drawing& d, Vec2 start = {0, 0}) {
  double travel = 0;
  Vec2 pen = start;
  for (const DrawingLayer& layer : d.layers) {
    struct Entry {
      Vec2 at, leaves_at;
      std::size_t stroke;
    };
    std::vector<Entry> entries;
    for (std::size_t i = 0; i < layer.strokes.size(); ++i) {
      const Polyline& s = layer.strokes[i];
      if (s.points.empty()) continue;
      if (s.closed) {
        for (const Vec2& v : s.points) entries.push_back({v, v, i});
      } else {
        entries.push_back({s.points.front(), s.points.back(), i});
        entries.push_back({s.points.back(), s.points.front(), i});
      }
    }
    while (!entries.empty()) {
      std::size_t best = 0;
      for (std::size_t j = 1; j < entries.size(); ++j)
        if (length(entries[j].at - pen) < length(entries[best].at - pen)) best = j;
      travel += length(entries[best].at - pen);
      pen = entries[best].leaves_at;
      const std::size_t taken = entries[best].stroke;
      std::erase_if(entries, [&](const Entry& e) { return e.stroke == taken; });
    }
    // Dots: coordinates in two arrays, removed by swapping with the last (the loop vectorises).
    std::vector<double> xs, ys;
    for (const Vec2& p : layer.dots) {
      xs.push_back(p.x);
      ys.push_back(p.y);
    }
    while (!xs.empty()) {
      std::size_t best = 0;
      double best_d2 = INFINITY;
      for (std::size_t j = 0; j < xs.size(); ++j) {
        const double dx = xs[j] - pen.x, dy = ys[j] - pen.y, d2 = dx * dx + dy * dy;
        if (d2 < best_d2) {
          best_d2 = d2;
          best = j;
        }
      }
      travel += std::sqrt(best_d2);
      pen = {xs[best], ys[best]};
      xs[best] = xs.back();
      ys[best] = ys.back();
      xs.pop_back();
      ys.pop_back();
    }
  }
  return travel;
}

// ---- mark keeping -----------------------------------------------------------------------------

bool less_point(const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); }

/// A closed line's points rotated to start at the least point: equal for all its rotations.
std::vector<Vec2> canonical_loop(std::vector<Vec2> points) {
  const auto first = std::min_element(points.begin(), points.end(), less_point);
  std::rotate(points.begin(), first, points.end());
  return points;
}

bool same_points(const std::vector<Vec2>& a, std::size_t at, const std::vector<Vec2>& piece, bool reversed) {
  if (at + piece.size() > a.size()) return false;
  for (std::size_t k = 0; k < piece.size(); ++k)
    if (a[at + k] != piece[reversed ? piece.size() - 1 - k : k]) return false;
  return true;
}

/// Checks that `out` holds exactly the marks of `in`, layer by layer: the dots as a multiset;
/// each output open stroke a chain of input open strokes (each in order or reversed) joined
/// by joints no longer than `tolerance`; the closed strokes as rotations; the pen-down length
/// that of the input plus the joints.
void expect_same_marks(const Drawing& in, const Drawing& out, double tolerance = 0) {
  ASSERT_EQ(in.layers.size(), out.layers.size());
  EXPECT_EQ(in.width, out.width);
  EXPECT_EQ(in.height, out.height);
  for (std::size_t l = 0; l < in.layers.size(); ++l) {
    const DrawingLayer& a = in.layers[l];
    const DrawingLayer& b = out.layers[l];
    SCOPED_TRACE("layer " + a.id);
    EXPECT_EQ(a.id, b.id);

    std::vector<Vec2> dots_in = a.dots, dots_out = b.dots;
    std::sort(dots_in.begin(), dots_in.end(), less_point);
    std::sort(dots_out.begin(), dots_out.end(), less_point);
    EXPECT_EQ(dots_in, dots_out);

    std::vector<std::vector<Vec2>> loops_in, loops_out;
    std::multimap<std::pair<double, double>, std::size_t> open_by_end;  // either end -> stroke
    std::vector<bool> used(a.strokes.size(), false);
    double length_in = 0, length_out = 0, joints = 0;
    std::size_t open_in = 0;
    for (std::size_t i = 0; i < a.strokes.size(); ++i) {
      const Polyline& s = a.strokes[i];
      length_in += polyline_length(s);
      if (s.points.empty()) continue;
      if (s.closed) {
        loops_in.push_back(canonical_loop(s.points));
      } else {
        ++open_in;
        open_by_end.insert({{s.points.front().x, s.points.front().y}, i});
        if (s.points.back() != s.points.front()) open_by_end.insert({{s.points.back().x, s.points.back().y}, i});
      }
    }
    std::size_t open_found = 0;
    for (const Polyline& s : b.strokes) {
      length_out += polyline_length(s);
      ASSERT_FALSE(s.points.empty());
      if (s.closed) {
        loops_out.push_back(canonical_loop(s.points));
        continue;
      }
      // Peel input strokes off the front of the output stroke, longest match first.
      std::size_t at = 0;
      while (at < s.points.size()) {
        const Vec2 p = s.points[at];
        std::size_t best = SIZE_MAX, best_size = 0;
        const auto [lo, hi] = open_by_end.equal_range({p.x, p.y});
        for (auto it = lo; it != hi; ++it) {
          const std::vector<Vec2>& piece = a.strokes[it->second].points;
          if (used[it->second] || piece.size() <= best_size) continue;
          if (same_points(s.points, at, piece, false) || same_points(s.points, at, piece, true)) {
            best = it->second;
            best_size = piece.size();
          }
        }
        ASSERT_NE(best, SIZE_MAX) << "output point " << at << " (" << p.x << ", " << p.y << ") starts no input stroke";
        used[best] = true;
        ++open_found;
        if (at > 0) {
          const double joint = length(s.points[at] - s.points[at - 1]);
          EXPECT_LE(joint, tolerance);
          joints += joint;
        }
        at += best_size;
      }
    }
    EXPECT_EQ(open_found, open_in);
    std::sort(loops_in.begin(), loops_in.end(), [](const auto& x, const auto& y) {
      return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), less_point);
    });
    std::sort(loops_out.begin(), loops_out.end(), [](const auto& x, const auto& y) {
      return std::lexicographical_compare(x.begin(), x.end(), y.begin(), y.end(), less_point);
    });
    EXPECT_EQ(loops_in, loops_out);
    EXPECT_NEAR(length_out, length_in + joints, 1e-9 * std::max(1.0, length_in));
  }
}

bool all_finite(const Drawing& d) {
  auto ok = [](const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); };
  for (const DrawingLayer& layer : d.layers) {
    for (const Polyline& s : layer.strokes)
      if (!std::all_of(s.points.begin(), s.points.end(), ok)) return false;
    if (!std::all_of(layer.dots.begin(), layer.dots.end(), ok)) return false;
  }
  return true;
}

// ---- synthetic drawings -----------------------------------------------------------------------

/// Uniform doubles in [0, 1) from a fixed-seed engine (the same on every platform).
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }

 private:
  std::mt19937_64 engine_;
};

template <class T>
void shuffle(std::vector<T>& v, Random& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

/// Stipple-like dots: a jittered side x side grid over a size² page, warped so that the
/// density falls from left to right (x = size u^1.6), in a scrambled order.
std::vector<Vec2> jittered_dots(int side, double size, Random& rng) {
  std::vector<Vec2> dots;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double u = (i + rng.uniform(0.1, 0.9)) / side, v = (j + rng.uniform(0.1, 0.9)) / side;
      dots.push_back({size * std::pow(u, 1.6), size * v});
    }
  }
  shuffle(dots, rng);
  return dots;
}

/// Hatching: `patches` patches of parallel short strokes (5 points, 12-30 px long, 3 px apart)
/// at random angles over a size² page, in a scrambled order, half of them reversed.
std::vector<Polyline> hatch_strokes(int patches, int per_patch, double size, Random& rng) {
  std::vector<Polyline> strokes;
  for (int p = 0; p < patches; ++p) {
    const Vec2 centre{rng.uniform(40, size - 40), rng.uniform(40, size - 40)};
    const double angle = rng.uniform(0, 3.14159);
    const Vec2 along{std::cos(angle), std::sin(angle)}, across{-along.y, along.x};
    for (int k = 0; k < per_patch; ++k) {
      const double half = rng.uniform(6, 15);
      const Vec2 mid = centre + across * (3.0 * (k - per_patch / 2)) + along * rng.uniform(-3, 3);
      Polyline line;
      for (int t = 0; t <= 4; ++t) line.points.push_back(mid + along * (half * (t / 2.0 - 1)));
      if (rng.uniform() < 0.5) std::reverse(line.points.begin(), line.points.end());
      strokes.push_back(std::move(line));
    }
  }
  shuffle(strokes, rng);
  return strokes;
}

/// A closed polygon of `n` vertices around `centre`.
Polyline loop(Vec2 centre, double radius, int n) {
  Polyline line;
  line.closed = true;
  for (int k = 0; k < n; ++k) {
    const double a = 6.283185307179586 * k / n;
    line.points.push_back(centre + Vec2{std::cos(a), std::sin(a)} * radius);
  }
  return line;
}

Drawing with_layers(std::vector<DrawingLayer> layers, int size = 1024) {
  Drawing d;
  d.width = d.height = size;
  d.layers = std::move(layers);
  return d;
}

/// The ratio of the optimised drawing's travel to the greedy reference's, after checking
/// that the marks are kept.
double travel_ratio(const Drawing& d, const PathOptimizeOptions& o = {}) {
  const Drawing out = optimize_paths(d, o);
  expect_same_marks(d, out, o.merge_tolerance_px);
  const double greedy = greedy_travel(d, o.start);
  const double ours = travel_of(out, o.start);
  std::printf("    travel %.0f px, greedy %.0f px, ratio %.4f\n", ours, greedy, greedy > 0 ? ours / greedy : 0.0);
  return greedy > 0 ? ours / greedy : 0.0;
}

// ---- travel -----------------------------------------------------------------------------------

TEST(PlotPathsTravel, StippleDotsBeatGreedyBy15Percent) {
  Random rng(11);
  const Drawing d = with_layers({{"tone", {}, jittered_dots(141, 1024, rng)}});
  EXPECT_LE(travel_ratio(d), kGoal);
}

TEST(PlotPathsTravel, ScrambledHatchingBeatsGreedyBy15Percent) {
  Random rng(12);
  const Drawing d = with_layers({{"texture", hatch_strokes(50, 30, 1024, rng), {}}});
  EXPECT_LE(travel_ratio(d), kGoal);
}

TEST(PlotPathsTravel, MixedLayersBeatGreedyBy15Percent) {
  // Layers of the sizes of inkmat's drawings: a few contour lines and loops, ~1000 hatch
  // strokes of texture, ~12 000 tone dots, a few highlight strokes. (Small, sparse layers alone
  // cannot reach the goal: 200 strokes in 10 patches get to ~0.93 of greedy even with
  // 100 kicks per mark, greedy loses little between a few far-apart patches.)
  Random rng(13);
  std::vector<Polyline> contour = hatch_strokes(4, 10, 1024, rng);
  for (int k = 0; k < 20; ++k) contour.push_back(loop({rng.uniform(50, 970), rng.uniform(50, 970)}, rng.uniform(5, 40), 24));
  shuffle(contour, rng);
  const Drawing d = with_layers({{"contour", contour, {}},
                                 {"texture", hatch_strokes(40, 25, 1024, rng), {}},
                                 {"tone", {}, jittered_dots(110, 1024, rng)},
                                 {"highlight", hatch_strokes(5, 12, 1024, rng), {}}});
  EXPECT_LE(travel_ratio(d), kGoal);
  // Merging on top (the engine's strokes rarely meet, these hatch strokes never do) must not
  // cost travel.
  PathOptimizeOptions merge;
  merge.merge_tolerance_px = 0.5;
  EXPECT_LE(travel_ratio(d, merge), kGoal);
}

TEST(PlotPathsTravel, StartPointIsWhereThePenStands) {
  Random rng(14);
  const Drawing d = with_layers({{"tone", {}, jittered_dots(40, 1024, rng)}});
  PathOptimizeOptions o;
  o.start = {1024, 1024};
  EXPECT_LE(travel_ratio(d, o), kGoal);
  EXPECT_NEAR(pen_up_travel(optimize_paths(d, o), o.start), travel_of(optimize_paths(d, o), o.start), 1e-9);
}

// ---- merging and closed lines -----------------------------------------------------------------

Polyline open_line(std::vector<Vec2> points) { return {std::move(points), false}; }

TEST(PlotPathsMerge, JoinsEndsWithinTheTolerance) {
  const Drawing d = with_layers({{"contour",
                                  {open_line({{0, 0}, {10, 0}}), open_line({{30, 0}, {20, 0}}),
                                   open_line({{10.05, 0}, {19.97, 0}})},
                                  {}}});
  PathOptimizeOptions o;
  o.merge_tolerance_px = 0.1;
  const Drawing out = optimize_paths(d, o);
  ASSERT_EQ(out.layers[0].strokes.size(), 1u);
  EXPECT_EQ(out.layers[0].strokes[0].points.size(), 6u);
  expect_same_marks(d, out, o.merge_tolerance_px);
}

TEST(PlotPathsMerge, KeepsEndsFartherThanTheToleranceApart) {
  const Drawing d = with_layers({{"contour", {open_line({{0, 0}, {10, 0}}), open_line({{10.2, 0}, {20, 0}})}, {}}});
  PathOptimizeOptions o;
  o.merge_tolerance_px = 0.1;
  const Drawing out = optimize_paths(d, o);
  EXPECT_EQ(out.layers[0].strokes.size(), 2u);
  expect_same_marks(d, out, o.merge_tolerance_px);
  // Tolerance 0 disables merging, even of ends that coincide.
  const Drawing touching = with_layers({{"contour", {open_line({{0, 0}, {10, 0}}), open_line({{10, 0}, {20, 0}})}, {}}});
  EXPECT_EQ(optimize_paths(touching).layers[0].strokes.size(), 2u);
}

TEST(PlotPathsMerge, ClosedLineStartsAtTheVertexNearestThePen) {
  // The pen ends the open stroke at (100, 48); the square's nearest vertex is (100, 40).
  Polyline square{{{60, 40}, {60, 0}, {100, 0}, {100, 40}}, true};
  const Drawing d = with_layers({{"contour", {square, open_line({{0, 48}, {100, 48}})}, {}}});
  const Drawing out = optimize_paths(d);
  ASSERT_EQ(out.layers[0].strokes.size(), 2u);
  const Polyline& first = out.layers[0].strokes[0];
  const Polyline& second = out.layers[0].strokes[1];
  EXPECT_FALSE(first.closed);
  EXPECT_EQ(first.points.front(), Vec2(0, 48));
  EXPECT_TRUE(second.closed);
  EXPECT_EQ(second.points, (std::vector<Vec2>{{100, 40}, {60, 40}, {60, 0}, {100, 0}}));
  expect_same_marks(d, out);
  // Closed lines are never merged, not even within the tolerance.
  PathOptimizeOptions o;
  o.merge_tolerance_px = 20;
  const Drawing merged = optimize_paths(d, o);
  EXPECT_EQ(merged.layers[0].strokes.size(), 2u);
}

// ---- determinism and degenerate input ---------------------------------------------------------

TEST(PlotPathsDeterminism, SameInputSameOutputAtAnyThreadCount) {
  Random rng(21);
  const Drawing d = with_layers({{"texture", hatch_strokes(20, 20, 1024, rng), jittered_dots(120, 1024, rng)}});
  PathOptimizeOptions o;
  o.merge_tolerance_px = 1;
  const Drawing once = optimize_paths(d, o);
  EXPECT_EQ(optimize_paths(d, o), once);
  const tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  EXPECT_EQ(optimize_paths(d, o), once);
}

TEST(PlotPathsEdgeCases, EmptyDrawingAndEmptyLayers) {
  EXPECT_EQ(optimize_paths(Drawing{}), Drawing{});
  const Drawing empty_layers = with_layers({{"contour", {}, {}}, {"tone", {}, {}}});
  EXPECT_EQ(optimize_paths(empty_layers), empty_layers);
}

TEST(PlotPathsEdgeCases, SingleDotAndOnePointStrokes) {
  const Drawing one_dot = with_layers({{"tone", {}, {{5, 7}}}});
  EXPECT_EQ(optimize_paths(one_dot), one_dot);
  const Drawing points = with_layers({{"contour",
                                       {open_line({{3, 3}}), open_line({{1, 1}}), open_line({{3, 3}}),
                                        Polyline{{{2, 2}}, true}, open_line({{0, 0}, {0, 0}})},
                                       {{2, 2}, {2, 2}, {9, 9}}}});
  for (const double tolerance : {0.0, 0.5}) {
    PathOptimizeOptions o;
    o.merge_tolerance_px = tolerance;
    const Drawing out = optimize_paths(points, o);
    expect_same_marks(points, out, tolerance);
    EXPECT_TRUE(all_finite(out));
    EXPECT_LE(travel_of(out), greedy_travel(points) + 1e-9);
  }
}

TEST(PlotPathsEdgeCases, DuplicatesCollinearAndEmptyStrokes) {
  Random rng(31);
  DrawingLayer layer{"tone", {}, {}};
  for (int k = 0; k < 500; ++k) layer.dots.push_back({std::floor(rng.uniform(0, 20)), 5});  // many duplicates, one line
  layer.strokes.push_back({});  // no points: dropped, it draws nothing
  layer.strokes.push_back(open_line({{4, 4}, {8, 4}}));
  const Drawing d = with_layers({layer});
  const Drawing out = optimize_paths(d);
  EXPECT_EQ(out.layers[0].strokes.size(), 1u);
  expect_same_marks(d, out);
  EXPECT_TRUE(all_finite(out));
  EXPECT_LE(travel_of(out), greedy_travel(d) + 1e-9);
}

TEST(PlotPathsEdgeCases, NonFiniteMarksAreKeptAtTheEnd) {
  const double nan = std::nan("");
  const Drawing d = with_layers({{"tone",
                                  {open_line({{nan, 1}, {2, 2}}), open_line({{5, 5}, {6, 6}}), open_line({{1, 1}, {0, 1}})},
                                  {{nan, nan}, {3, 3}, {INFINITY, 0}, {1, 0}}}});
  PathOptimizeOptions o;
  o.start = {nan, 0};  // an unusable start counts as (0, 0)
  const Drawing out = optimize_paths(d, o);
  const DrawingLayer& layer = out.layers[0];
  ASSERT_EQ(layer.strokes.size(), 3u);
  EXPECT_TRUE(std::isnan(layer.strokes[2].points[0].x));
  EXPECT_EQ(layer.strokes[0].points, (std::vector<Vec2>{{0, 1}, {1, 1}}));
  ASSERT_EQ(layer.dots.size(), 4u);
  EXPECT_EQ(layer.dots[0], Vec2(3, 3));
  EXPECT_EQ(layer.dots[1], Vec2(1, 0));
  EXPECT_TRUE(std::isnan(layer.dots[2].x));
  EXPECT_TRUE(std::isinf(layer.dots[3].x));
}

TEST(PlotPathsEdgeCases, FarOutliersNeitherHangNorCostTravel) {
  // Rounding at 1e12 px once made moves cycle; outliers must not spoil the grid either.
  Random rng(41);
  std::vector<Vec2> dots = jittered_dots(60, 1024, rng);
  dots.push_back({1e9, -1e9});
  dots.push_back({-1e12, 3});
  const Drawing d = with_layers({{"tone", {}, dots}});
  EXPECT_LE(travel_ratio(d), 1.0);
}

// ---- inkmat's own drawings --------------------------------------------------------------------

// The drawings: the default scene's stipple and hatch drawings, and three gallery
// materials (the default sphere and sky with a built-in material), in the engine's own order.
TEST(PlotPathsInkmatDrawings, EachBeatsGreedyBy15Percent) {
  const int size = testing::sanitized() ? 256 : 512;
  for (const char* preset : {"", "oak", "polished-metal", "granite"})
    for (const InkStyle::Marks marks : {InkStyle::Marks::stipple, InkStyle::Marks::hatch}) {
      nlohmann::json scene_json = nlohmann::json::parse(default_scene_json());
      if (*preset) scene_json["material"] = {{"preset", preset}};
      scene_json["camera"]["resolution"] = {size, size};
      const Scene scene = load_scene_json(scene_json.dump(), "<default scene>", "");
      InkStyle style = scene_style(scene);
      style.marks = marks;
      style.plotter.optimize = false;  // the engine's order, as the writers would get it without plot_order
      PipelineOptions options;
      options.supersample = 1;
      options.styles = {style};
      const Drawing d = run_pipeline(scene, options).drawings.front().drawing;
      const std::string name = std::string(*preset ? preset : "default") + " " + to_string(marks);
      SCOPED_TRACE(name);
      std::size_t strokes = 0, dots = 0;
      for (const DrawingLayer& layer : d.layers) {
        strokes += layer.strokes.size();
        dots += layer.dots.size();
      }
      std::printf("  %s: %zu strokes, %zu dots; the engine's order: travel %.0f px = %.2f x greedy\n", name.c_str(), strokes,
                  dots, travel_of(d), travel_of(d) / std::max(1e-9, greedy_travel(d)));
      EXPECT_GT(strokes + dots, 0u);
      // With the tolerance the CLI uses (0.1 mm on the 150 mm page), so that joins count too.
      PathOptimizeOptions o;
      o.merge_tolerance_px = 0.1 / mm_per_pixel(d, style.page);
      EXPECT_LE(travel_ratio(d, o), kGoal);
    }
}

}  // namespace
}  // namespace inkmat
