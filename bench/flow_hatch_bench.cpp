// Benchmark of flow hatching (flow_hatch.h, issue 11) on the 1024² Lambert-shaded sphere of
// ink/quality.h (radius 0.45 x 1024, light from the upper left) with the sphere's normals, pen
// 3.41 px (the default 150 mm page with a 0.5 mm pen): the direction field, the measured tone
// table, one tracing, and the engine's tracing with its tone correction. Counters: lines, the
// tone measures of ink/hatch_quality.h (MAE and P95 at sigma = 2.5 pens, the staircase energy
// ratio, the worst line-end band, the blob fraction).
#include <benchmark/benchmark.h>

#include <inkmat/ink/direction_field.h>
#include <inkmat/reports/evaluate.h>
#include <inkmat/ink/flow_hatch.h>
#include <inkmat/reports/hatch_quality.h>
#include <inkmat/reports/quality.h>

namespace {

using Sphere = inkmat::ShadedSphere;
const Sphere& sphere() {
  static const Sphere s = inkmat::shaded_sphere(1024, 0.45 * 1024);
  return s;
}

constexpr double kPen = 3.41;

inkmat::DirectionField field_of(const Sphere& s) {
  inkmat::DirectionFieldInputs in;
  in.mask = &s.mask;
  in.normals = &s.normals;
  in.tone = &s.tone;
  return inkmat::compute_direction_field(in);
}

void BM_FlowHatch_DirectionField(benchmark::State& state) {
  const Sphere& s = sphere();
  for (auto _ : state) benchmark::DoNotOptimize(field_of(s));
}

void BM_FlowHatch_ToneTable(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(inkmat::HatchToneTable(kPen, 3, 70 * inkmat::kPi / 180, 2.5));
}

void BM_FlowHatch_Sphere(benchmark::State& state) {
  const Sphere& s = sphere();
  const inkmat::DirectionField field = field_of(s);
  inkmat::FlowHatchOptions o;
  o.pen_width_px = kPen;
  o.families = static_cast<int>(state.range(0));
  o.taper_px = 10;
  inkmat::FlowHatchResult r;
  for (auto _ : state) {
    r = inkmat::hatch_flow_reproducing_tone(s.coverage, s.mask, field, {}, o, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(r.lines.data());
  }
  const inkmat::HatchToneQuality q = inkmat::measure_hatch_tone(r.lines, s.coverage, s.mask, kPen);
  state.counters["lines"] = static_cast<double>(r.lines.size());
  state.counters["mae"] = q.mae;
  state.counters["p95"] = q.p95;
  state.counters["stair"] = q.staircase_energy_ratio;
  state.counters["endband"] = q.worst_end_band_ratio;
  state.counters["blob"] = q.blob_fraction;
  state.counters["ink"] = q.ink_ratio;
}

}  // namespace

BENCHMARK(BM_FlowHatch_DirectionField)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FlowHatch_ToneTable)->Unit(benchmark::kMillisecond)->UseRealTime();
// Arguments: families; tone corrections (1: the engine's).
BENCHMARK(BM_FlowHatch_Sphere)->Args({3, 0})->Args({3, 1})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
