// The highlight series (highlight_series.h).
#include <inkmat/reports/highlight_series.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/image_io.h>
#include <inkmat/ink/engine.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/reports/ink_figures.h>
#include <inkmat/scene/scene.h>

namespace inkmat {

void write_window_probe(const std::string& path) {
  const int W = 256, H = 128;
  Image img = Image::rgb(W, H);
  struct Window {
    double lon, lat, width, height, radiance;
  };
  const Window windows[] = {{-35, 30, 7, 10, 4}, {25, 38, 5, 7, 2.5}, {42, 8, 6, 4, 1.5}, {-12, -4, 4, 4, 1}};
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      // Lat-long (SCENE.md): the centre looks along +z, a quarter from the left edge along +x.
      const double lon = (0.5 - (u + 0.5) / W) * 360, lat = 90 - (v + 0.5) / H * 180;
      double L = lat >= 0 ? 0.1 : 0.05;
      for (const Window& w : windows)
        if (std::abs(lon - w.lon) <= 0.5 * w.width && std::abs(lat - w.lat) <= 0.5 * w.height) L = w.radiance;
      for (int ch = 0; ch < 3; ++ch) img.at(u, v, ch) = static_cast<float>(L);
    }
  write_exr(img, path);
}

std::string highlight_case_scene(const HighlightCase& c, int size, const std::string& probe_file) {
  std::ostringstream s;
  s.precision(17);
  s << R"({"camera": {"projection": "orthographic", "extent": 2.3, "resolution": [)" << size << ", " << size << R"(]},
  "object": {"sphere": {"radius": 1}},
  "material": {"brdf": {"model": "lafortune", "form": "ngan", "rho_d": )" << c.rho_d << R"(, "lobes": [)";
  if (!c.lambertian) s << R"({"cxy": -1, "cz": 1, "n": )" << c.n << R"(, "rho_s": )" << c.rho_s << "}";
  s << R"(]}},
  "lights": [{"type": "directional", "to_light": [-0.45, 0.5, 0.75], "irradiance": 3},
             {"type": "environment", )" << (probe_file.empty() ? std::string(R"("builtin": "studio")") : std::string(R"("file": )") + nlohmann::json(probe_file).dump()) << R"(, "intensity": 1}],
  "render": {"exposure": 1.4, "supersample": 2}})";
  return s.str();
}

HighlightCaseResult run_highlight_scene(const std::string& scene_json, const InkStyle& style,
                                        const std::string& figure_png) {
  const Scene scene = load_scene_json(scene_json, "highlight series", "");
  PipelineOptions options;
  options.supersample = 0;  // the scene's: the photoreal image is measured
  options.keep_photoreal = true;
  options.styles = {style};
  options.record_stages = true;
  const PipelineResult run = run_pipeline(scene, options);
  const GBuffer& g = run.gbuffer;  // the photoreal image; the view's maps are the abstraction's
  const Abstraction& a = run.abstraction;
  const InkStats& stats = run.drawings[0].stats;
  const InkStages& stages = run.drawings[0].stages;
  const Drawing& d = run.drawings[0].drawing;
  Image lum = Image::gray(a.mask.width(), a.mask.height());
  for (int y = 0; y < a.mask.height(); ++y)
    for (int x = 0; x < a.mask.width(); ++x) lum.at(x, y) = static_cast<float>(luminance(g.photoreal.rgb_at(x, y)));
  const double pen = stats.pen_width_px;
  // The issue's measure at 512²: a 61 px median and regions of 20 px; scaled with the view.
  const double scale = std::max(a.mask.width(), a.mask.height()) / 512.0;
  const int window = std::max(3, static_cast<int>(std::lround(61 * scale)) | 1);
  const int min_area = std::max(4, static_cast<int>(std::lround(20 * scale * scale)));
  const HighlightRegions photo = photoreal_highlights(lum, a.mask, window, 0.1, min_area, a.specular_textured);
  const DrawnHighlight drawn = drawn_highlight(stages, d, a.mask, pen, 8 * pen, 0.5 * pen);
  if (!figure_png.empty()) {
    const int w = a.mask.width(), h = a.mask.height();
    const Image ink = render_drawing(d, pen);
    Image fig = Image::rgb(3 * w, h, 1.0f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Vec3 p = g.photoreal.rgb_at(x, y);
        const double srgb[3] = {p.x, p.y, p.z};
        const bool photo_hl = photo.label[static_cast<std::size_t>(y) * w + x] > 0, drawn_hl = drawn.either.at(x, y) > 0.5f;
        const float gray = ink.at(x, y);
        for (int ch = 0; ch < 3; ++ch) {
          fig.at(x, y, ch) = static_cast<float>(std::pow(std::clamp(srgb[ch], 0.0, 1.0), 1 / 2.2));
          fig.at(w + x, y, ch) = gray;
          float m = a.mask.at(x, y) >= 0.5f ? 0.85f : 1.0f;
          if (photo_hl && ch == 0) m = 1, fig.at(2 * w + x, y, 1) = std::min(fig.at(2 * w + x, y, 1), 0.3f);
          fig.at(2 * w + x, y, ch) = std::min(fig.at(2 * w + x, y, ch) , m);
        }
        if (drawn_hl) fig.at(2 * w + x, y, 1) = 1, fig.at(2 * w + x, y, 2) = 0, fig.at(2 * w + x, y, 0) = photo_hl ? 1.0f : 0.2f;
        else if (photo_hl) fig.at(2 * w + x, y, 0) = 1, fig.at(2 * w + x, y, 1) = 0.1f, fig.at(2 * w + x, y, 2) = 0.1f;
      }
    write_png(fig, figure_png);
  }
  HighlightCaseResult r;
  r.match = match_highlights(photo, drawn, a.mask);
  r.photoreal_brightest_excess = photo.brightest_excess;
  r.highlight_marks = stats.highlight_marks;
  r.demarcation = stats.demarcation;
  return r;
}

HighlightCaseResult run_highlight_case(const HighlightCase& c, int size, const std::string& probe_file,
                                       const InkStyle& style, const std::string& figure_png) {
  HighlightCaseResult r = run_highlight_scene(highlight_case_scene(c, size, probe_file), style, figure_png);
  r.c = c;
  return r;
}

std::vector<HighlightCase> highlight_series() {
  std::vector<HighlightCase> v;
  for (double n : {300.0, 600.0, 1000.0, 2000.0, 3000.0}) v.push_back({n, 0.1, 0.5, false});
  for (double rs : {0.03, 0.06, 0.12, 0.25}) v.push_back({300, rs, 0.5, false});
  return v;
}

}  // namespace inkmat
