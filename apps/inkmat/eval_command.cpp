// `inkmat eval`: the engine's quality on its reference targets (commands.h, ink/evaluate.h).
#include "commands.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/reports/highlight_series.h>
#include <inkmat/reports/evaluate.h>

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

// The highlight series (gallery/highlight_series.h) at 512², in every style, and three
// built-in materials under the default sky.
int run_eval_highlights(const EvalArgs& a) {
  namespace fs = std::filesystem;
  const int size = 512;
  // Outputs checked before the minute of renders.
  check_output(a.json, "--json", ".json");
  // The pictures' folder is one output with the JSON: all of them land, or none.
  const std::string figures = a.figures.empty() ? std::string() : inkmat::stage_output_folder(a.figures, "--figures");
  const fs::path work = inkmat::scratch_folder("eval");
  const std::string probe = (work / "windows.exr").string();
  inkmat::write_window_probe(probe);
  struct Style {
    const char* name;
    inkmat::InkStyle style;
  };
  std::vector<Style> styles(3);
  styles[0].name = "stipples";
  styles[1].name = "hatching (flow)";
  styles[1].style.marks = inkmat::InkStyle::Marks::hatch;
  styles[2].name = "hatching (aligned)";
  styles[2].style.marks = inkmat::InkStyle::Marks::hatch;
  styles[2].style.hatch_layout = inkmat::InkStyle::HatchLayout::aligned;
  nlohmann::json out = nlohmann::json::array();
  std::printf("inkmat eval --highlights: a sphere at %d², rho_d 0.5, under a sun and a dim window probe; photoreal\n"
              "highlights: regions >= 20 px, >= 0.1 over the 61 px median; matched within 4 px\n\n", size);
  auto figure = [&](const std::string& id) { return figures.empty() ? std::string() : (fs::path(figures) / (id + ".png")).string(); };
  for (std::size_t si = 0; si < styles.size(); ++si) {
    Style& st = styles[si];
    st.style.seed = a.seed;
    std::printf("%s\n  %-6s %-6s %8s %8s %9s %9s %10s\n", st.name, "n", "rho_s", "photoreal", "drawn", "precision", "holes %", "demarcated %");
    int regions = 0, found = 0;
    double drawn = 0, near = 0;
    std::vector<inkmat::HighlightCase> cases = {{30, 0.1, 0.5, false}, {100, 0.1, 0.5, false}};
    for (const inkmat::HighlightCase& c : inkmat::highlight_series()) cases.push_back(c);
    cases.push_back({0, 0, 0.5, true});
    for (const inkmat::HighlightCase& c : cases) {
      char id[96];
      std::snprintf(id, sizeof id, "%zu_%s_rs%g", si, c.lambertian ? "lambert" : ("n" + std::to_string(static_cast<int>(c.n))).c_str(), c.rho_s);
      const inkmat::HighlightCaseResult r = inkmat::run_highlight_case(c, size, probe, st.style, figure(id));
      const inkmat::HighlightMatch& m = r.match;
      const bool in_series = !c.lambertian && c.n >= 300;
      if (in_series) regions += m.photoreal_regions, found += m.found_regions, drawn += m.drawn_px, near += m.drawn_near_px;
      std::printf("  %-6s %-6g %8d %8d %9.2f %9.2f %10.2f%s\n", c.lambertian ? "lambert" : std::to_string(static_cast<int>(c.n)).c_str(),
                  c.rho_s, m.photoreal_regions, m.found_regions, m.precision, 100 * m.hole_fraction, 100 * m.enclosed_fraction,
                  in_series ? "" : "   (order / none only)");
      out.push_back({{"style", st.name}, {"n", c.n}, {"rho_s", c.rho_s}, {"lambertian", c.lambertian},
                     {"photoreal", m.photoreal_regions}, {"drawn", m.found_regions}, {"precision", m.precision},
                     {"hole_fraction", m.hole_fraction}, {"enclosed_fraction", m.enclosed_fraction}});
    }
    const double recall = regions > 0 ? static_cast<double>(found) / regions : 1, precision = drawn > 0 ? near / drawn : 1;
    std::printf("  series: %d of %d photoreal highlights drawn (%.0f%%) [goal >= 90%%: %s]; %.0f%% of the drawn highlight "
                "near one [goal >= 80%%: %s]\n\n", found, regions, 100 * recall, verdict(recall >= 0.9), 100 * precision,
                verdict(precision >= 0.8));
  }
  std::printf("built-in materials under the default sky (512²)\n");
  for (std::size_t si = 0; si < 2; ++si)
    for (const char* preset : {"smooth-plastic", "polished-metal", "granite"}) {
      const std::string scene = std::string(R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [512, 512]},
        "object": {"sphere": {"radius": 1}}, "material": {"preset": ")") + preset +
                                R"("}, "lights": [{"type": "environment", "builtin": "sky"}], "render": {"supersample": 2}})";
      const inkmat::HighlightCaseResult r =
          inkmat::run_highlight_scene(scene, styles[si].style, figure(std::string(preset) + "_" + std::to_string(si)));
      std::printf("  %-16s %-16s %d of %d photoreal highlights drawn; brightest spot (%.3f over the median) %s; "
                  "precision %.2f, holes %.2f%%, demarcated %.2f%%\n", preset, styles[si].name, r.match.found_regions,
                  r.match.photoreal_regions, r.photoreal_brightest_excess, r.match.brightest_drawn ? "drawn" : "NOT drawn",
                  r.match.precision, 100 * r.match.hole_fraction, 100 * r.match.enclosed_fraction);
      out.push_back({{"style", styles[si].name}, {"preset", preset}, {"photoreal", r.match.photoreal_regions},
                     {"drawn", r.match.found_regions}, {"precision", r.match.precision},
                     {"brightest_excess", r.photoreal_brightest_excess}, {"brightest_drawn", r.match.brightest_drawn},
                     {"hole_fraction", r.match.hole_fraction}, {"enclosed_fraction", r.match.enclosed_fraction}});
    }
  if (!a.json.empty()) inkmat::write_text_atomically(a.json, out.dump(2) + "\n");
  return 0;
}

int run_eval(const EvalArgs& a) {
  if (a.highlights) return run_eval_highlights(a);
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
