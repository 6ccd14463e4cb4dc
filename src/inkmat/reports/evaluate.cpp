// Reference evaluations of the ink engine (evaluate.h).
#include <inkmat/reports/evaluate.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <inkmat/ink/direction_field.h>
#include <inkmat/ink/flow_hatch.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/ink/engine.h>
#include <inkmat/ink/stipple.h>

namespace inkmat {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double sphere_radius(int size) { return 0.46875 * size; }  // 480 px at 1024²
FidelityByScale by_scale(const Image& drawn, const Image& target, double spacing) {
  FidelityByScale out;
  for (double k : {1.0, 2.0, 4.0}) out.emplace_back(k, tone_fidelity(drawn, target, k * spacing));
  return out;
}
}  // namespace

Image sphere_normals(int size, double radius_px) {
  Image n(size, size, {"X", "Y", "Z"});
  const double c = 0.5 * size;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double nx = (x + 0.5 - c) / radius_px, ny = -(y + 0.5 - c) / radius_px;
      const double r2 = nx * nx + ny * ny;
      const bool in = r2 < 1;
      n.at(x, y, 0) = in ? static_cast<float>(nx) : 0.0f;
      n.at(x, y, 1) = in ? static_cast<float>(ny) : 0.0f;
      n.at(x, y, 2) = in ? static_cast<float>(std::sqrt(1 - r2)) : 1.0f;
    }
  return n;
}

StippleSphereEvaluation evaluate_stipples_on_sphere(int size, int count, std::uint64_t seed) {
  StippleSphereEvaluation e;
  Image mask;
  const Image target = shaded_sphere_target(size, sphere_radius(size), &mask);
  StippleOptions opt;
  opt.count = count;
  opt.dot_diameter_px = stipple_diameter_for_count(target, count);
  opt.seed = seed;
  const auto t0 = Clock::now();
  const std::vector<Vec2> dots = place_stipples(target, opt);
  e.seconds = seconds_since(t0);
  e.dots = static_cast<int>(dots.size());
  e.diameter_px = opt.dot_diameter_px;
  e.neighbours = nearest_neighbour_stats(dots);
  e.mean_spacing_px = e.neighbours.mean;
  e.blur_sigma_px = 2 * e.neighbours.mean;
  const Image drawn = rasterize_dots(dots, opt.dot_diameter_px, size, size);
  e.image = tone_fidelity(drawn, target, e.blur_sigma_px);
  e.disc = tone_fidelity(drawn, target, e.blur_sigma_px, mask);
  e.scales = by_scale(drawn, target, e.mean_spacing_px);
  return e;
}

FlatStippleEvaluation evaluate_flat_stipples(int size, double coverage, double diameter_px, std::uint64_t seed) {
  FlatStippleEvaluation e;
  e.coverage = coverage;
  e.diameter_px = diameter_px;
  const Image target = Image::gray(size, size, static_cast<float>(coverage));
  StippleOptions opt;
  opt.dot_diameter_px = diameter_px;
  opt.seed = seed;
  const std::vector<Vec2> dots = place_stipples(target, opt);
  e.dots = static_cast<int>(dots.size());
  e.neighbours = nearest_neighbour_stats(dots);
  e.spectrum = radial_power_spectrum(dots, size, size);
  e.ring_frequency = e.neighbours.mean > 0 ? size / e.neighbours.mean : 0;
  const int ring = static_cast<int>(std::lround(e.ring_frequency));
  int n_low = 0;
  for (int b = 1; b < ring / 2 && b < static_cast<int>(e.spectrum.size()); ++b, ++n_low)
    e.low_frequency_power += e.spectrum[static_cast<std::size_t>(b)];
  if (n_low) e.low_frequency_power /= n_low;
  for (int b = ring / 2; b < std::min<int>(static_cast<int>(e.spectrum.size()), 2 * ring); ++b)
    e.ring_peak_power = std::max(e.ring_peak_power, e.spectrum[static_cast<std::size_t>(b)]);
  const Image drawn = rasterize_dots(dots, diameter_px, size, size);
  e.ink_ratio = tone_fidelity(drawn, target, 2 * e.neighbours.mean).ink_ratio;
  return e;
}

ShadedSphere shaded_sphere(int size, double radius_px) {
  ShadedSphere s;
  s.coverage = shaded_sphere_target(size, radius_px, &s.mask);
  s.normals = sphere_normals(size, radius_px);
  s.tone = Image::gray(size, size, 1.0f);
  for (std::size_t i = 0; i < s.tone.pixel_count(); ++i)
    if (s.mask.data()[i] >= 0.5f) s.tone.data()[i] = 1 - s.coverage.data()[i];
  return s;
}

HatchSphereEvaluation evaluate_hatching_on_sphere(int size, double pen_px, std::uint64_t seed) {
  HatchSphereEvaluation e;
  e.pen_px = pen_px;
  Image mask;
  const double radius = sphere_radius(size);
  const Image target = shaded_sphere_target(size, radius, &mask);
  const Image normals = sphere_normals(size, radius);
  Image tone = Image::gray(size, size, 1.0f);
  double area = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      tone.at(x, y) = 1 - target.at(x, y);
      area += static_cast<double>(mask.at(x, y));
    }
  HatchOptions opt;
  opt.pen_width_px = pen_px;
  opt.resolution_px = size;
  opt.warp_px = 0.25 * size;
  opt.seed = seed;
  const auto t0 = Clock::now();
  const std::vector<Polyline> lines = hatch_reproducing_tone(tone, normals, mask, {}, opt);
  e.seconds = seconds_since(t0);
  e.lines = static_cast<int>(lines.size());
  double length = 0;
  for (const Polyline& l : lines) length += polyline_length(l);
  e.mean_spacing_px = length > 0 ? area / length : 0;
  e.blur_sigma_px = 2 * e.mean_spacing_px;
  const Image drawn = rasterize_strokes(lines, pen_px, size, size);
  e.image = tone_fidelity(drawn, target, e.blur_sigma_px);
  e.disc = tone_fidelity(drawn, target, e.blur_sigma_px, mask);
  e.scales = by_scale(drawn, target, e.mean_spacing_px);
  return e;
}

FlowHatchSphereEvaluation evaluate_flow_hatching_on_sphere(int size, double pen_px, std::uint64_t seed) {
  FlowHatchSphereEvaluation e;
  e.pen_px = pen_px;
  const ShadedSphere s = shaded_sphere(size, sphere_radius(size));
  const auto t0 = Clock::now();
  DirectionFieldInputs in;
  in.mask = &s.mask;
  in.normals = &s.normals;
  in.tone = &s.tone;
  const InkStyle style;
  FlowHatchOptions o = flow_hatch_options(style, pen_px, size, style.page.pen_width_mm / pen_px);
  o.seed = seed;
  FlowHatchResult r = hatch_flow_reproducing_tone(s.coverage, s.mask, compute_direction_field(in), {}, o, kFlowToneCorrections);
  e.seconds = seconds_since(t0);
  e.lines = static_cast<int>(r.lines.size());
  e.quality = measure_hatch_tone(r.lines, s.coverage, s.mask, pen_px);
  e.strokes = std::move(r.lines);
  return e;
}

}  // namespace inkmat
