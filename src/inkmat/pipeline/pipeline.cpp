#include <inkmat/pipeline/pipeline.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <string>
#include <variant>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/core/budget.h>

namespace inkmat {

InkStyle scene_style(const Scene& scene) { return parse_style(scene.style, scene.file, "style", scene.seed); }

namespace {
/// draw_styles; with `release` (the abstraction itself), the last drawing frees the view maps
/// as it goes (draw_ink_releasing_maps).
std::vector<PipelineDrawing> draw_styles_releasing(const Abstraction& abstraction, const std::vector<InkStyle>& styles,
                                                   StageTimings* timings, bool record_stages, Progress* progress,
                                                   Abstraction* release) {
  std::vector<PipelineDrawing> drawings;
  drawings.reserve(styles.size());
  for (const InkStyle& style : styles) {
    PipelineDrawing d{style, {}, {}, {}, {}};
    const std::string stage = styles.size() == 1 ? std::string("drawing")
                                                 : "drawing " + std::to_string(drawings.size() + 1) + " of " +
                                                       std::to_string(styles.size());
    const bool last = drawings.size() + 1 == styles.size();
    d.drawing = release && last && !record_stages
                    ? draw_ink_releasing_maps(*release, style, &d.stats, progress, stage)
                    : draw_ink(abstraction, style, &d.stats, record_stages ? &d.stages : nullptr, progress, stage);
    if (timings) append_timings(*timings, "ink: ", d.stats.timings);
    const auto t0 = std::chrono::steady_clock::now();
    d.engine_order = reorder_for_plotting(d.drawing, style.page, style.plotter);
    if (timings) timings->emplace_back("output: plotting order", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    drawings.push_back(std::move(d));
  }
  return drawings;
}
}  // namespace

std::vector<PipelineDrawing> draw_styles(const Abstraction& abstraction, const std::vector<InkStyle>& styles,
                                         StageTimings* timings, bool record_stages, Progress* progress) {
  return draw_styles_releasing(abstraction, styles, timings, record_stages, progress, nullptr);
}

namespace {
// Costs on the reference machine (docs/BENCHMARKS.md "Resource estimates" and "Memory"), from
// peak memory and stage times at 1024² to 4096²: per view pixel, the G-buffer's maps beyond
// the abstraction's (ink/engine.h kViewMapBytesPerPixel): the photoreal image, and for the
// whole G-buffer depth and shading normals; the render's own lists (the exposure's
// luminances, 8 bytes an object pixel); per lobe, the lighting's precomputation and the gloss
// analysis (independent of the view); per map float, the scene's maps with what the lighting
// and the texture analysis derive from them (pyramids, FFT planes). The view's maps are made
// once and handed on from stage to stage (moved, then freed as the drawing reads them): they
// count once, with the largest stage's own scratch.
constexpr double kPhotorealBytesPerPixel = 12, kInspectionBytesPerPixel = 16, kMaterialIdBytesPerPixel = 4;
constexpr double kRenderScratchBytesPerPixel = 8, kRenderSecondsPerPixel = 0.5e-6;
constexpr double kSecondsPerLobe = 0.3;
constexpr double kMapBytesPerFloat = 4 * 3, kMapSecondsPerPixel = 0.1e-6;
constexpr double kProcessBytes = 45e6;  // the program and its libraries, before the image codec

double image_floats(const Image& img) { return static_cast<double>(img.pixel_count()) * img.channels(); }
}  // namespace

JobEstimate estimate_pipeline(const Scene& scene, const PipelineOptions& options) {
  JobEstimate job;
  const double px = static_cast<double>(scene.camera.width) * scene.camera.height;
  const int k = options.supersample > 0 ? options.supersample : scene.render.supersample;
  const std::string view = "the " + std::to_string(scene.camera.width) + "x" + std::to_string(scene.camera.height) + " view";
  const std::string lower_view = "lower the resolution (camera.resolution or --resolution)";
  job.add("the program", kProcessBytes, 0, lower_view);
  double view_bytes = 0;  // the G-buffer's maps besides the abstraction's
  if (options.until == PipelineStop::gbuffer) view_bytes = kPhotorealBytesPerPixel + kInspectionBytesPerPixel + kMaterialIdBytesPerPixel;
  else if (options.keep_photoreal) view_bytes = kPhotorealBytesPerPixel;
  // The material ids: with the whole G-buffer (counted above), else with the view's maps for a
  // scene of several parts.
  if (options.until != PipelineStop::drawing)
    view_bytes += kViewMapBytesPerPixel +
                  (scene.part_count() > 1 && options.until != PipelineStop::gbuffer ? kMaterialIdBytesPerPixel : 0);
  job.add(view, px * (view_bytes + kRenderScratchBytesPerPixel), px * k * k * kRenderSecondsPerPixel, lower_view);
  std::size_t lobes = 0;  // every part's: each precomputes its own lighting
  for (std::size_t part = 0; part < scene.part_count(); ++part) lobes += scene.part(part).brdf.params().lobes.size();
  if (lobes > 0)
    job.add(std::to_string(lobes) + " lobe(s)", 0, static_cast<double>(lobes) * kSecondsPerLobe,
            "use fewer lobes (material.brdf.lobes)");
  double map_floats = 0, map_px = 0;
  for (std::size_t part = 0; part < scene.part_count(); ++part)
    for (const std::optional<Image>* m : {&scene.part(part).normal_map, &scene.part(part).diffuse_map})
      if (m->has_value()) map_floats += image_floats(**m), map_px += static_cast<double>((*m)->pixel_count());
  for (const Light& light : scene.lights)
    if (const auto* env = std::get_if<EnvironmentLight>(&light); env && env->map)
      map_floats += image_floats(env->map->level(0)), map_px += static_cast<double>(env->map->level(0).pixel_count());
  if (map_floats > 0)
    job.add("the scene's maps and light probes", map_floats * kMapBytesPerFloat, map_px * kMapSecondsPerPixel,
            "use smaller maps or light probes");
  if (options.until != PipelineStop::drawing) return job;
  // The drawings are made one after another: the costliest one counts for memory, all for time.
  // The last may free the maps as it goes.
  JobEstimate drawings;
  const std::vector<InkStyle> styles = options.styles.empty() ? std::vector<InkStyle>{scene_style(scene)} : options.styles;
  for (std::size_t i = 0; i < styles.size(); ++i)
    add_drawing_estimate(drawings, scene.camera.width, scene.camera.height, styles[i],
                         options.release_maps && !options.record_stages && i + 1 == styles.size(), scene.part_count());
  double bytes = 0, seconds = 0;
  for (const JobEstimate::Part& p : drawings.parts()) bytes = std::max(bytes, p.bytes), seconds += p.seconds;
  job.add("the drawing's maps and rasters", bytes, seconds, lower_view);
  return job;
}

PipelineResult run_pipeline(const Scene& scene, const PipelineOptions& options) {
  enforce_budget(estimate_pipeline(scene, options), scene.file, "");
  PipelineResult r;
  RenderOptions render;
  render.supersample = options.supersample;
  render.maps = options.until == PipelineStop::gbuffer ? GBufferMaps::all
                : options.keep_photoreal              ? GBufferMaps::drawing_and_photoreal
                                                      : GBufferMaps::drawing;
  render.progress = options.progress;
  render.timings = &r.timings;
  r.gbuffer = render_gbuffer(scene, render);
  release_free_memory(static_cast<double>(scene.camera.width) * scene.camera.height);
  if (options.until == PipelineStop::gbuffer) return r;

  StageTimings analysis;
  r.abstraction = compute_abstraction(scene, std::move(r.gbuffer), &analysis, options.progress);
  append_timings(r.timings, "analysis: ", analysis);
  release_free_memory(static_cast<double>(scene.camera.width) * scene.camera.height);
  if (options.until == PipelineStop::abstraction) return r;

  r.drawings = draw_styles_releasing(r.abstraction,
                                     options.styles.empty() ? std::vector<InkStyle>{scene_style(scene)} : options.styles,
                                     &r.timings, options.record_stages, options.progress,
                                     options.release_maps ? &r.abstraction : nullptr);
  return r;
}

}  // namespace inkmat
