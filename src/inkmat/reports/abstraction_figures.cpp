// The analysis pictures (abstraction_figures.h): the paper's Figs. 4, 6, 7 and 8 for one material.
#include <inkmat/reports/abstraction_figures.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/image_io.h>
#include <inkmat/reports/plot.h>

namespace inkmat {

namespace {

constexpr int kPlotWidth = 900, kPlotHeight = 560;
constexpr int kCell = 480;  // width of an image panel in a figure sheet (plots beside images are drawn at it)

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// Specular maps are radiance × exposure, unclamped: show both on one scale (the larger of the
// two 99.9th percentiles over the object → white) so that they compare, highlights white on black.
double specular_display_scale(const Abstraction& a) {
  std::vector<float> values;
  for (const Image* img : {&a.specular_textured, &a.specular_untextured})
    for (std::size_t i = 0; i < img->pixel_count(); ++i)
      if (a.mask.pixel_count() != img->pixel_count() || a.mask.data()[i] > 0) values.push_back(img->data()[i]);
  if (values.empty()) return 1;
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(0.999 * static_cast<double>(values.size())));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  const double top = values[k];
  return top > 0 ? 1.0 / top : 1.0;
}

Image scaled_gray(const Image& img, double scale) {
  Image out = Image::gray(img.width(), img.height());
  for (std::size_t i = 0; i < img.pixel_count(); ++i)
    out.data()[i] = static_cast<float>(std::clamp(static_cast<double>(img.data()[i]) * scale, 0.0, 1.0));
  return out;
}

// Tone is linear; shown as ink would show it, without a transfer curve (1 = paper white).
Image tone_display(const Image& tone) { return scaled_gray(tone, 1.0); }

Vec3 hue(double angle01) {
  const double h = 6.0 * (angle01 - std::floor(angle01));
  const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
  switch (static_cast<int>(h) % 6) {
    case 0: return {1, x, 0};
    case 1: return {x, 1, 0};
    case 2: return {0, 1, x};
    case 3: return {0, x, 1};
    case 4: return {x, 0, 1};
    default: return {1, 0, x};
  }
}

// The orientation image in a cyclic colour wheel (0 and 2 pi meet, which a gray ramp would
// tear), dimmed where the gradient is weak, so that flat areas do not look oriented.
Image orientation_display(const Image& orientation) {
  Image out = Image::rgb(orientation.width(), orientation.height());
  const std::size_t n = orientation.pixel_count();
  std::vector<float> mags(orientation.plane(1), orientation.plane(1) + n);
  float ref = 1;
  if (!mags.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.98 * static_cast<double>(n - 1));
    std::nth_element(mags.begin(), mags.begin() + static_cast<std::ptrdiff_t>(k), mags.end());
    ref = mags[k] > 0 ? mags[k] : 1.0f;
  }
  for (int y = 0; y < orientation.height(); ++y)
    for (int x = 0; x < orientation.width(); ++x) {
      const double strength = std::clamp(static_cast<double>(orientation.at(x, y, 1)) / static_cast<double>(ref), 0.0, 1.0);
      out.set_rgb(x, y, hue(static_cast<double>(orientation.at(x, y, 0)) / (2 * kPi)) * (0.15 + 0.85 * strength));
    }
  return out;
}

// `top` above `bottom`, both RGB, centred on a white sheet as wide as the wider one.
Image stack(const Image& top, const Image& bottom) {
  const int w = std::max(top.width(), bottom.width());
  Image out = Image::rgb(w, top.height() + bottom.height(), 1.0f);
  const auto paste = [&](const Image& img, int y0) {
    const int x0 = (w - img.width()) / 2;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) out.set_rgb(x0 + x, y0 + y, img.rgb_at(x, y));
  };
  paste(top, 0);
  paste(bottom, top.height());
  return out;
}

// The intensity as a person would look at it: a diffuse map's luminance is linear, so it gets
// the sRGB curve (without it a dark bark is a black square); a height field is shown as is.
Image intensity_display(const Abstraction& a) {
  if (a.intensity_source != "diffuse map") return a.intensity;
  Image out = a.intensity;
  for (float& v : out.data()) v = static_cast<float>(linear_to_srgb(std::clamp(static_cast<double>(v), 0.0, 1.0)));
  return out;
}

std::vector<double> iota(std::size_t n, double step = 1.0, double offset = 0.0) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = offset + step * static_cast<double>(i);
  return v;
}

std::vector<double> fractions(const std::vector<double>& e) {
  double total = 0;
  for (double v : e) total += v;
  std::vector<double> out(e.size(), 0.0);
  if (total > 0)
    for (std::size_t i = 0; i < e.size(); ++i) out[i] = e[i] / total;
  return out;
}

std::vector<double> cumulative(const std::vector<double>& f) {
  std::vector<double> out(f.size());
  double run = 0;
  for (std::size_t i = 0; i < f.size(); ++i) out[i] = (run += f[i]);
  return out;
}

std::vector<double> flat_lobe_energy(const std::vector<double>& zonal) {
  std::vector<double> e(zonal.size());
  for (std::size_t l = 0; l < zonal.size(); ++l) e[l] = zonal[l] * zonal[l];
  return e;
}

Image sh_figure(const Abstraction& a) {
  const SpecularSharpness& s = a.sharpness;
  const std::size_t bands = s.convolved_band_energy.size();
  const double fraction = a.parameters.sharpness.energy_fraction;
  const std::string dist = a.parameters.sharpness.distribution == NormalDistribution::normals ? "normals" : "mirror directions";

  Plot energy;
  energy.title = "SH band energy (fraction of total)";
  energy.x_label = "band l";
  energy.y_label = "E_l / sum E";
  energy.log_y = true;
  energy.series.push_back({"distribution of " + dist, iota(s.normal_band_energy.size()), fractions(s.normal_band_energy),
                           kPlotGrey, PlotSeries::Style::line, 1.5, false});
  energy.series.push_back({"lobe alone (flat map)", iota(bands), fractions(flat_lobe_energy(s.lobe_zonal)), kPlotGreen,
                           PlotSeries::Style::line, 1.5, true});
  energy.series.push_back({"after convolution", iota(bands), fractions(s.convolved_band_energy), kPlotBlue,
                           PlotSeries::Style::line, 2.0, false});
  energy.vertical_markers.push_back({s.sharpness, format("l* = %.2f", s.sharpness), kPlotRed, true});
  energy.y_min = 1e-8;
  energy.y_max = 1.5;

  Plot cum;
  cum.title = format("Cumulative energy: %.0f%% cutoff", fraction * 100) + format(" at l = %.2f", s.sharpness) +
              format(" (lobe alone %.2f)", s.lobe_cutoff);
  cum.x_label = "band l";
  cum.y_label = "cumulative fraction";
  cum.series.push_back({"lobe alone (flat map)", iota(bands), cumulative(fractions(flat_lobe_energy(s.lobe_zonal))),
                        kPlotGreen, PlotSeries::Style::line, 1.5, true});
  cum.series.push_back({"after convolution", iota(bands), cumulative(fractions(s.convolved_band_energy)), kPlotBlue,
                        PlotSeries::Style::line, 2.0, false});
  cum.horizontal_markers.push_back({fraction, format("%.0f%%", fraction * 100), kPlotGrey, true});
  cum.vertical_markers.push_back({s.sharpness, format("l* = %.2f", s.sharpness), kPlotRed, true});
  cum.vertical_markers.push_back({s.lobe_cutoff, format("lobe %.2f", s.lobe_cutoff), kPlotGreen, true});
  cum.y_min = 0;
  cum.y_max = 1.02;
  const std::string caption_tail = s.band_capped ? " — band limit capped, sharp lobe reads as capped" : "";
  return compose_figure({{render_plot(energy, kPlotWidth, kPlotHeight),
                          "(a) band energies, L = " + std::to_string(s.band_limit) + caption_tail},
                         {render_plot(cum, kPlotWidth, kPlotHeight), "(b) cumulative energy"}},
                        2, kPlotWidth, "Specular sharpness (paper Fig. 6): " + a.inputs.brdf_summary);
}

Image orientation_figure(const Abstraction& a) {
  const Orientations& o = a.orientations;
  Plot hist;
  hist.title = o.dominant_orientations_rad.empty() ? "Orientation histogram: no dominant orientation"
                                                  : "Orientation histogram and detected peaks";
  hist.x_label = "gradient direction (rad, counter-clockwise from +x, y up)";
  hist.y_label = "weighted count";
  const std::size_t bins = o.histogram.size();
  const double step = bins ? 2 * kPi / static_cast<double>(bins) : 1;
  hist.series.push_back({"histogram", iota(bins, step, 0.5 * step), o.histogram, kPlotBlue, PlotSeries::Style::steps, 1.2, false});
  hist.series.push_back({"white top-hat", iota(bins, step, 0.5 * step), o.tophat, kPlotGreen, PlotSeries::Style::line, 1.5, false});
  if (bins)
    hist.horizontal_markers.push_back({a.parameters.orientation.peak_threshold / static_cast<double>(bins), "threshold",
                                       kPlotGrey, true});
  for (double p : o.gradient_peaks_rad) {
    const std::size_t i = std::min(bins ? bins - 1 : 0, static_cast<std::size_t>(p / step));
    hist.points.push_back({p, bins ? o.histogram[i] : 0.0, format("%.2f", p), kPlotRed});
  }
  hist.x_min = 0;
  hist.x_max = 2 * kPi;
  hist.x_ticks = {{0, "0"}, {kPi / 2, "π/2"}, {kPi, "π"}, {1.5 * kPi, "3π/2"}, {2 * kPi, "2π"}};

  std::string strokes = "strokes:";
  for (double d : o.dominant_orientations_rad) strokes += format(" %.3f rad", d) + format(" (%.1f°)", d * 180 / kPi);
  if (o.dominant_orientations_rad.empty()) strokes = "no dominant orientation";

  std::vector<FigurePanel> panels;
  if (!a.intensity.empty()) {
    panels.push_back({intensity_display(a), "(a) intensity: " + a.intensity_source});
    panels.push_back({orientation_display(orientation_image(a.intensity)), "(b) orientation image (hue = direction)"});
  }
  const std::string title = "Dominant orientations (paper Fig. 7, top): " + strokes;
  hist.title = "(c) " + hist.title;
  if (panels.empty()) return render_plot(hist, kPlotWidth, kPlotHeight);
  const Image top = compose_figure(panels, 2, kCell, title);
  return stack(top, render_plot(hist, top.width(), kPlotHeight));
}

Image roughness_figure(const Abstraction& a) {
  const Roughness& r = a.roughness;
  Plot spec;
  spec.title = r.roughness_px ? "Roughness = S / (2 ω_max) = " + format("%.1f px", *r.roughness_px)
                              : std::string("Roughness: flat normal map (no gradient energy)");
  spec.x_label = "frequency ω (cycles per " + std::to_string(r.side) + " px)";
  spec.y_label = "spectral energy of the normal's derivative";
  spec.series.push_back({"", iota(r.spectrum.size()), r.spectrum, kPlotBlue, PlotSeries::Style::line, 1.5, false});
  if (r.roughness_px) spec.vertical_markers.push_back({r.omega_max, format("ω_max = %.2f", r.omega_max), kPlotRed, true});
  spec.x_min = 0;
  spec.title = "(b) " + spec.title;
  if (a.intensity.empty()) return render_plot(spec, kPlotWidth, kPlotHeight);
  const Image top = compose_figure({{intensity_display(a), "(a) input intensity map"}}, 1, kCell,
                                   "Roughness (paper Fig. 7, bottom): spectrum of the normal map's gradient");
  return stack(top, render_plot(spec, std::max(top.width(), kPlotWidth), kPlotHeight));
}

Image feature_line_figure(const Abstraction& a) {
  std::vector<std::vector<Vec2>> lines;
  std::vector<bool> closed;
  for (const Polyline& l : a.feature_lines) {
    lines.push_back(l.points);
    closed.push_back(l.closed);
  }
  const Image base = a.intensity.empty() ? Image::gray(256, 256, 1.0f) : intensity_display(a);
  const double width = std::max(1.0, std::max(base.width(), base.height()) / 400.0);
  return compose_figure({{base, "(a) intensity map"},
                         {overlay_polylines(base, lines, kPlotRed, width, closed),
                          "(b) " + std::to_string(a.feature_lines.size()) + " feature lines"}},
                        2, 600, "Feature lines (paper Fig. 8)");
}

void save(const Image& img, const std::string& path, std::vector<std::string>& written) {
  write_png(img, path);
  written.push_back(path);
}

}  // namespace

std::vector<std::string> write_abstraction_figures(const Abstraction& a, const std::string& dir) {
  create_output_folder(dir);
  std::vector<std::string> written;
  const double spec_scale = specular_display_scale(a);
  const Image tone = tone_display(a.tone);
  const Image textured = scaled_gray(a.specular_textured, spec_scale);
  const Image untextured = scaled_gray(a.specular_untextured, spec_scale);
  save(compose_figure({{tone, "(a) tone map"}, {textured, "(b) textured specular map"},
                       {untextured, "(c) untextured specular map"}},
                      3, kCell, "Tone and specular maps (paper Fig. 4), exposure " + format("%.3g", a.exposure)),
       dir + "/fig4_tone_specular.png", written);
  save(sh_figure(a), dir + "/fig6_sh_band_energy.png", written);
  save(orientation_figure(a), dir + "/fig7_orientations.png", written);
  save(roughness_figure(a), dir + "/fig7_roughness.png", written);
  save(feature_line_figure(a), dir + "/fig8_feature_lines.png", written);
  save(tone, dir + "/tone.png", written);
  save(textured, dir + "/specular_textured.png", written);
  save(untextured, dir + "/specular_untextured.png", written);
  return written;
}

}  // namespace inkmat
