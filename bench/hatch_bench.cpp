// Benchmark of tone hatching (hatch.h, paper §5.3): vertical lines on the 1024² Lambert-shaded
// sphere (radius 0.45 x 1024, light from the upper left; the target), with the
// sphere's normals and the §5.2 warp (omega_warp = 0.25 R, the engine's default), pen 3.4 px.
// Goal: well under 1 s (aim: <= 300 ms on the 2-core machine). Counters: lines, total length,
// mean spacing (object area / length) and the tone fidelity (blur sigma = 2 x spacing).
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#include <inkmat/reports/evaluate.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/reports/quality.h>

namespace {

struct SphereInputs {
  inkmat::Image coverage, tone, normals, mask;
};

SphereInputs sphere_inputs(int size, double radius) {
  SphereInputs s;
  s.coverage = inkmat::shaded_sphere_target(size, radius, &s.mask);
  s.tone = inkmat::Image::gray(size, size, 1.0f);
  for (std::size_t i = 0; i < s.tone.pixel_count(); ++i)
    if (s.mask.data()[i] > 0.5f) s.tone.data()[i] = 1 - s.coverage.data()[i];
  s.normals = inkmat::sphere_normals(size, radius);
  return s;
}

void BM_HatchToneLines(benchmark::State& state) {
  const int size = 1024;
  const SphereInputs s = sphere_inputs(size, 0.45 * size);
  inkmat::HatchOptions opt;
  opt.pen_width_px = static_cast<double>(state.range(0)) / 10.0;
  opt.resolution_px = size;
  opt.warp_px = 0.25 * size;
  std::vector<inkmat::Polyline> lines;
  for (auto _ : state) {
    lines = inkmat::hatch_reproducing_tone(s.tone, s.normals, s.mask, {}, opt, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(lines.data());
  }
  double length = 0, area = 0;
  for (const inkmat::Polyline& l : lines) length += inkmat::polyline_length(l);
  for (float v : s.mask.data()) area += v > 0.5f ? 1 : 0;
  const double spacing = length > 0 ? area / length : 0;
  const inkmat::Image drawn = inkmat::rasterize_strokes(lines, opt.pen_width_px, size, size);
  const inkmat::ToneFidelity tf = inkmat::tone_fidelity(drawn, s.coverage, 2 * spacing, s.mask);
  state.counters["lines"] = static_cast<double>(lines.size());
  state.counters["length"] = length;
  state.counters["spacing"] = spacing;
  state.counters["mae"] = tf.mae;
  state.counters["ssim"] = tf.ssim;
  state.counters["ink"] = tf.ink_ratio;
}

}  // namespace

// Arguments: pen width in tenths of a pixel; tone corrections (0: the sweep alone; 1: the engine's).
BENCHMARK(BM_HatchToneLines)->Args({34, 0})->Args({34, 1})->Args({20, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
