// Benchmarks of stipple placement (issue: 25 000 stipples on a 1024² tone image in <= 1 s,
// 50 000 in <= 2 s, at MAE <= 0.02 / SSIM >= 0.97 / ink within 3% / NN-CV <= 0.08).
// The target is a Lambert-shaded sphere (coverage 1 - (0.1 + 0.85 max(0, n.l)), radius 480 px,
// light from the upper left); the dot diameter is the one with which `count` dots carry the
// target's ink (stipple_diameter_for_count). Quality numbers are reported as counters.
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#include <inkmat/reports/quality.h>
#include <inkmat/ink/stipple.h>

namespace {

void BM_Stipple_Place(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  inkmat::Image mask;
  const inkmat::Image target = inkmat::shaded_sphere_target(1024, 480, &mask);
  inkmat::StippleOptions opt;
  opt.count = count;
  opt.dot_diameter_px = inkmat::stipple_diameter_for_count(target, count);
  opt.seed = 7;
  std::vector<inkmat::Vec2> pts;
  for (auto _ : state) {
    pts = inkmat::place_stipples(target, opt);
    benchmark::DoNotOptimize(pts.data());
  }
  const inkmat::Image drawn = inkmat::rasterize_dots(pts, opt.dot_diameter_px, 1024, 1024);
  const inkmat::NeighbourStats nn = inkmat::nearest_neighbour_stats(pts);
  const inkmat::ToneFidelity all = inkmat::tone_fidelity(drawn, target, 2 * nn.mean);
  const inkmat::ToneFidelity disc = inkmat::tone_fidelity(drawn, target, 2 * nn.mean, mask);
  state.counters["diameter"] = opt.dot_diameter_px;
  state.counters["mae"] = all.mae;
  state.counters["ssim"] = all.ssim;
  state.counters["ink"] = all.ink_ratio;
  state.counters["mae_disc"] = disc.mae;
  state.counters["ssim_disc"] = disc.ssim;
  state.counters["nn_mean"] = nn.mean;
  state.counters["nn_cv"] = nn.cv;
}

// A flat tone (coverage 0.2 over 512²): blue-noise quality of the point set.
void BM_Stipple_FlatTone(benchmark::State& state) {
  const inkmat::Image target = inkmat::Image::gray(512, 512, 0.2f);
  inkmat::StippleOptions opt;
  opt.dot_diameter_px = static_cast<double>(state.range(0)) / 10.0;
  std::vector<inkmat::Vec2> pts;
  for (auto _ : state) {
    pts = inkmat::place_stipples(target, opt);
    benchmark::DoNotOptimize(pts.data());
  }
  const inkmat::NeighbourStats nn = inkmat::nearest_neighbour_stats(pts);
  const std::vector<double> ps = inkmat::radial_power_spectrum(pts, 512, 512);
  const int ring = static_cast<int>(std::lround(512 / nn.mean));
  double low = 0;
  int nlow = 0;
  for (int b = 1; b < ring / 2 && b < static_cast<int>(ps.size()); ++b, ++nlow) low += ps[static_cast<std::size_t>(b)];
  double peak = 0;
  for (int b = ring / 2; b < std::min<int>(static_cast<int>(ps.size()), 2 * ring); ++b) peak = std::max(peak, ps[static_cast<std::size_t>(b)]);
  const inkmat::Image drawn = inkmat::rasterize_dots(pts, opt.dot_diameter_px, 512, 512);
  const inkmat::ToneFidelity tf = inkmat::tone_fidelity(drawn, target, 2 * nn.mean);
  state.counters["dots"] = static_cast<double>(pts.size());
  state.counters["nn_cv"] = nn.cv;
  state.counters["low_freq"] = nlow ? low / nlow : 0;
  state.counters["ring_peak"] = peak;
  state.counters["ink"] = tf.ink_ratio;
  state.counters["mae"] = tf.mae;
}

}  // namespace

BENCHMARK(BM_Stipple_Place)->Arg(25000)->Arg(50000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Stipple_FlatTone)->Arg(20)->Arg(30)->Unit(benchmark::kMillisecond)->UseRealTime();
