// `inkmat eval`: the engine's quality on its reference targets (commands.h, ink/evaluate.h).
#include "commands.h"

#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/ink/evaluate.h>

namespace inkmat_cli {

namespace {
nlohmann::json fidelity_json(const inkmat::ToneFidelity& f) {
  return {{"mae", f.mae}, {"ssim", f.ssim}, {"ink_ratio", f.ink_ratio}};
}
const char* verdict(bool ok) { return ok ? "meets" : "MISSES"; }
void print_scales(const inkmat::FidelityByScale& scales, double spacing) {
  std::printf("  blur    ");
  for (const auto& [k, f] : scales) std::printf("  %g x spacing (%.1f px): MAE %.4f SSIM %.4f", k, k * spacing, f.mae, f.ssim);
  std::printf("\n");
}
nlohmann::json scales_json(const inkmat::FidelityByScale& scales) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [k, f] : scales) j.push_back({{"spacings", k}, {"mae", f.mae}, {"ssim", f.ssim}});
  return j;
}
}  // namespace

int run_eval(const EvalArgs& a) {
  const int n = a.size;
  std::printf("inkmat eval: shaded sphere of radius %.0f px in %d x %d (issue 4's reference target)\n\n",
              0.46875 * n, n, n);

  const inkmat::StippleSphereEvaluation st = inkmat::evaluate_stipples_on_sphere(n, a.stipples, a.seed);
  std::printf("stipples  %d dots of %.2f px, placed in %.0f ms; blur sigma %.2f px (2 x mean spacing)\n", st.dots,
              st.diameter_px, st.seconds * 1e3, st.blur_sigma_px);
  std::printf("  image   MAE %.4f  SSIM %.4f  ink %+.2f%%   [goal MAE <= 0.02: %s, SSIM >= 0.97: %s, ink within 3%%: %s]\n",
              st.image.mae, st.image.ssim, 100 * (st.image.ink_ratio - 1), verdict(st.image.mae <= 0.02),
              verdict(st.image.ssim >= 0.97), verdict(std::abs(st.image.ink_ratio - 1) <= 0.03));
  std::printf("  sphere  MAE %.4f  SSIM %.4f  ink %+.2f%%\n", st.disc.mae, st.disc.ssim, 100 * (st.disc.ink_ratio - 1));
  print_scales(st.scales, st.mean_spacing_px);

  const double flat_d = st.diameter_px;
  const inkmat::FlatStippleEvaluation flat = inkmat::evaluate_flat_stipples(std::min(n, 512), 0.2, flat_d, a.seed);
  std::printf("flat tone %d dots at coverage 0.2: nearest-neighbour CV %.3f [goal <= 0.08: %s; white noise ~0.52]\n",
              flat.dots, flat.neighbours.cv, verdict(flat.neighbours.cv <= 0.08));
  std::printf("  power spectrum: low frequencies %.3f of white noise, blue-noise ring peak %.2f at %.0f cycles\n",
              flat.low_frequency_power, flat.ring_peak_power, flat.ring_frequency);

  const double pen = 0.5 / (150.0 / n);  // the default style's 0.5 mm pen on a 150 mm page
  const inkmat::HatchSphereEvaluation h = inkmat::evaluate_hatching_on_sphere(n, pen, a.seed);
  std::printf("aligned hatching  %d lines of a %.2f px pen, placed in %.0f ms; blur sigma %.2f px (2 x mean spacing)\n", h.lines,
              h.pen_px, h.seconds * 1e3, h.blur_sigma_px);
  std::printf("  image   MAE %.4f  SSIM %.4f  ink %+.2f%%   [goal MAE <= 0.05: %s]\n", h.image.mae, h.image.ssim,
              100 * (h.image.ink_ratio - 1), verdict(h.image.mae <= 0.05));
  std::printf("  sphere  MAE %.4f  SSIM %.4f  ink %+.2f%%\n", h.disc.mae, h.disc.ssim, 100 * (h.disc.ink_ratio - 1));
  print_scales(h.scales, h.mean_spacing_px);

  const inkmat::FlowHatchSphereEvaluation f = inkmat::evaluate_flow_hatching_on_sphere(n, pen, a.seed);
  const inkmat::HatchToneQuality& q = f.quality;
  std::printf("flow hatching  %d lines of a %.2f px pen (the default layout), placed in %.0f ms\n", f.lines, f.pen_px,
              f.seconds * 1e3);
  std::printf("  sphere  MAE %.4f  P95 %.4f (blur 2.5 pens)  ink %+.2f%%   [goal MAE <= 0.03: %s, P95 <= 0.08: %s]\n", q.mae,
              q.p95, 100 * (q.ink_ratio - 1), verdict(q.mae <= 0.03), verdict(q.p95 <= 0.08));
  std::printf("  staircase energy %.3f (blur 4 pens) [goal <= 0.5: %s]; worst line-end band %.2f of %d ends [goal <= 2.5: %s]; "
              "blobs %.2f%% [goal <= 1%%: %s]\n",
              q.staircase_energy_ratio, verdict(q.staircase_energy_ratio <= 0.5), q.worst_end_band_ratio, q.interior_ends,
              verdict(q.worst_end_band_ratio <= 2.5), 100 * q.blob_fraction, verdict(q.blob_fraction <= 0.01));

  if (!a.json.empty()) {
    nlohmann::json j;
    j["size"] = n;
    j["stipples"] = {{"dots", st.dots},
                     {"diameter_px", st.diameter_px},
                     {"seconds", st.seconds},
                     {"blur_sigma_px", st.blur_sigma_px},
                     {"image", fidelity_json(st.image)},
                     {"sphere", fidelity_json(st.disc)},
                     {"by_blur", scales_json(st.scales)},
                     {"nn_cv", st.neighbours.cv}};
    j["flat"] = {{"dots", flat.dots},
                 {"nn_cv", flat.neighbours.cv},
                 {"low_frequency_power", flat.low_frequency_power},
                 {"ring_peak_power", flat.ring_peak_power},
                 {"ring_frequency", flat.ring_frequency},
                 {"spectrum", flat.spectrum}};
    j["hatching"] = {{"lines", h.lines},
                     {"pen_px", h.pen_px},
                     {"seconds", h.seconds},
                     {"blur_sigma_px", h.blur_sigma_px},
                     {"image", fidelity_json(h.image)},
                     {"sphere", fidelity_json(h.disc)},
                     {"by_blur", scales_json(h.scales)}};
    j["flow_hatching"] = {{"lines", f.lines},
                          {"pen_px", f.pen_px},
                          {"seconds", f.seconds},
                          {"mae", q.mae},
                          {"p95", q.p95},
                          {"ink_ratio", q.ink_ratio},
                          {"staircase_energy_ratio", q.staircase_energy_ratio},
                          {"worst_end_band_ratio", q.worst_end_band_ratio},
                          {"interior_ends", q.interior_ends},
                          {"blob_fraction", q.blob_fraction}};
    const std::string text = j.dump(2) + "\n";
    inkmat::write_text_atomically(a.json, text);
  }
  return 0;
}

}  // namespace inkmat_cli
