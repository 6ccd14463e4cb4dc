#pragma once
// The engine's reference evaluations (issue 4's quality goals; `inkmat eval`, the benchmarks
// and the tests share them):
//
//   input:  a size, a stipple count or pen width, a seed
//   output: tone fidelity (MAE, SSIM, ink ratio) of stipples and of aligned hatching on the
//           shaded sphere of ink/quality.h, blurred at twice the marks' mean spacing; the
//           issue-11 measures of flow hatching (ink/hatch_quality.h) on the same sphere; blue-noise
//           quality of stipples on a flat tone (nearest-neighbour CV, power spectrum)
#include <cstdint>
#include <utility>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/reports/hatch_quality.h>
#include <inkmat/reports/quality.h>

namespace inkmat {

/// Camera-space unit normals of the sphere of shaded_sphere_target (x right, y up, z to the
/// camera; (0, 0, 1) off the sphere).
Image sphere_normals(int size, double radius_px);

/// Everything a hatcher reads of the shaded sphere: the target coverage and mask of
/// shaded_sphere_target, the normals, and the tone (1 − coverage on the sphere, 1 off it).
struct ShadedSphere {
  Image coverage, mask, normals, tone;
};
ShadedSphere shaded_sphere(int size, double radius_px);

/// Tone fidelity over the whole image at blurs of 1, 2 and 4 mark spacings (the goals are
/// stated at 2): (multiple of the spacing, fidelity).
using FidelityByScale = std::vector<std::pair<double, ToneFidelity>>;

struct StippleSphereEvaluation {
  int dots = 0;
  double diameter_px = 0, mean_spacing_px = 0, blur_sigma_px = 0, seconds = 0;
  ToneFidelity image;  // over the whole image
  ToneFidelity disc;   // over the sphere only
  FidelityByScale scales;
  NeighbourStats neighbours;
};
/// `count` stipples on shaded_sphere_target(size, 0.46875 size), their diameter the one that
/// carries the target's ink; blur sigma = 2 x the mean nearest-neighbour distance.
StippleSphereEvaluation evaluate_stipples_on_sphere(int size, int count, std::uint64_t seed);

struct FlatStippleEvaluation {
  int dots = 0;
  double coverage = 0, diameter_px = 0;
  NeighbourStats neighbours;
  double low_frequency_power = 0;  // mean radial power below half the blue-noise ring (white noise: 1)
  double ring_peak_power = 0;      // the ring's peak
  double ring_frequency = 0;       // cycles per image: size / mean spacing
  double ink_ratio = 0;
  std::vector<double> spectrum;    // radial_power_spectrum
};
FlatStippleEvaluation evaluate_flat_stipples(int size, double coverage, double diameter_px, std::uint64_t seed);

struct HatchSphereEvaluation {
  int lines = 0;
  double pen_px = 0, mean_spacing_px = 0, blur_sigma_px = 0, seconds = 0;
  ToneFidelity image, disc;
  FidelityByScale scales;
};
/// Vertical hatching as the engine draws it (hatch_reproducing_tone, straight prototypes, warped by the sphere's normals with omega_warp =
/// 0.25 size) of the shaded sphere; blur sigma = 2 x the mean line spacing (sphere area /
/// total line length).
HatchSphereEvaluation evaluate_hatching_on_sphere(int size, double pen_px, std::uint64_t seed);

struct FlowHatchSphereEvaluation {
  int lines = 0;
  double pen_px = 0, seconds = 0;
  HatchToneQuality quality;            // ink/hatch_quality.h, over the sphere
  std::vector<Polyline> strokes;       // the lines drawn
};
/// Flow hatching as the engine draws it (ink/flow_hatch.h: the field of the sphere's normals and
/// tone, three families, the engine's corrections; the default style's taper and stagger) of
/// the shaded sphere, measured by measure_hatch_tone.
FlowHatchSphereEvaluation evaluate_flow_hatching_on_sphere(int size, double pen_px, std::uint64_t seed);

}  // namespace inkmat
