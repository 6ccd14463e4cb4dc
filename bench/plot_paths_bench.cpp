// Benchmarks of the plotting order (output/plot_paths; goal: 30 000 dots + 2 000 strokes in
// well under 0.3 s, writing the files included, at <= 0.85 x the pen-up travel of a greedy
// nearest-end order, vpype's linesort).
// The drawing is synthetic, from a fixed seed: a tone layer of stipple-like dots (a jittered
// grid whose density falls from left to right) and a texture layer of hatching (patches of
// short parallel strokes at random angles), both in a scrambled order, half the strokes
// reversed. The greedy reference is computed once, outside the timed loop; the travel ratio
// is reported as a counter.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include <inkmat/output/plot_paths.h>

namespace {

using inkmat::Drawing;
using inkmat::DrawingLayer;
using inkmat::Polyline;
using inkmat::Vec2;

double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1p-53; }

template <class T>
void scramble(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<std::size_t>(uniform(rng) * static_cast<double>(i))]);
}

// `dots` dots (rounded down to a square grid) and `strokes` 5-point hatch strokes on a 1024² page.
Drawing synthetic_drawing(int dots, int strokes, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  DrawingLayer texture{"texture", {}, {}}, tone{"tone", {}, {}};
  const int per_patch = 25;
  for (int p = 0; p * per_patch < strokes; ++p) {
    const Vec2 centre{40 + 944 * uniform(rng), 40 + 944 * uniform(rng)};
    const double angle = 3.14159 * uniform(rng);
    const Vec2 along{std::cos(angle), std::sin(angle)}, across{-along.y, along.x};
    for (int k = 0; k < per_patch && static_cast<int>(texture.strokes.size()) < strokes; ++k) {
      const double half = 6 + 9 * uniform(rng);
      const Vec2 mid = centre + across * (3.0 * (k - per_patch / 2)) + along * (6 * uniform(rng) - 3);
      Polyline line;
      for (int t = 0; t <= 4; ++t) line.points.push_back(mid + along * (half * (t / 2.0 - 1)));
      if (uniform(rng) < 0.5) std::reverse(line.points.begin(), line.points.end());
      texture.strokes.push_back(std::move(line));
    }
  }
  const int side = static_cast<int>(std::sqrt(dots));
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double u = (i + 0.1 + 0.8 * uniform(rng)) / side, v = (j + 0.1 + 0.8 * uniform(rng)) / side;
      tone.dots.push_back({1024 * std::pow(u, 1.6), 1024 * v});
    }
  }
  scramble(texture.strokes, rng);
  scramble(tone.dots, rng);
  Drawing d;
  d.width = d.height = 1024;
  d.layers = {{"contour", {}, {}}, texture, tone, {"highlight", {}, {}}};
  return d;
}

// Greedy nearest-end order with reversal, by brute force (vpype's linesort): the reference.
double greedy_travel(const Drawing& d) {
  double travel = 0;
  Vec2 pen{0, 0};
  for (const DrawingLayer& layer : d.layers) {
    std::vector<const Polyline*> left;
    for (const Polyline& s : layer.strokes) left.push_back(&s);
    while (!left.empty()) {
      std::size_t best = 0;
      bool reversed = false;
      double best_d = INFINITY;
      for (std::size_t i = 0; i < left.size(); ++i) {
        const double to_first = inkmat::length(left[i]->points.front() - pen), to_last = inkmat::length(left[i]->points.back() - pen);
        if (std::min(to_first, to_last) < best_d) {
          best_d = std::min(to_first, to_last);
          best = i;
          reversed = to_last < to_first;
        }
      }
      travel += best_d;
      pen = reversed ? left[best]->points.front() : left[best]->points.back();
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
    }
    std::vector<Vec2> dots = layer.dots;
    while (!dots.empty()) {
      std::size_t best = 0;
      for (std::size_t i = 1; i < dots.size(); ++i)
        if (inkmat::length(dots[i] - pen) < inkmat::length(dots[best] - pen)) best = i;
      travel += inkmat::length(dots[best] - pen);
      pen = dots[best];
      dots[best] = dots.back();
      dots.pop_back();
    }
  }
  return travel;
}

void BM_PlotPaths_Optimize(benchmark::State& state) {
  const Drawing d = synthetic_drawing(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), 5);
  Drawing out;
  for (auto _ : state) {
    out = inkmat::optimize_paths(d);
    benchmark::DoNotOptimize(out.layers.data());
  }
  const double greedy = greedy_travel(d);
  state.counters["dots"] = static_cast<double>(d.layers[2].dots.size());
  state.counters["strokes"] = static_cast<double>(d.layers[1].strokes.size());
  state.counters["travel_px"] = inkmat::pen_up_travel(out);
  state.counters["greedy_px"] = greedy;
  state.counters["ratio"] = inkmat::pen_up_travel(out) / greedy;
  state.counters["ratio_as_given"] = inkmat::pen_up_travel(d) / greedy;
}

}  // namespace

BENCHMARK(BM_PlotPaths_Optimize)->Args({30000, 2000})->Unit(benchmark::kMillisecond)->UseRealTime();
