#include <inkmat/pipeline/pipeline.h>

#include <string>

#include <inkmat/abstraction/analyze.h>

namespace inkmat {

InkStyle scene_style(const Scene& scene) { return parse_style(scene.style, scene.file, "style", scene.seed); }

std::vector<PipelineDrawing> draw_styles(const Abstraction& abstraction, const std::vector<InkStyle>& styles,
                                         StageTimings* timings, bool record_stages, Progress* progress) {
  std::vector<PipelineDrawing> drawings;
  drawings.reserve(styles.size());
  for (const InkStyle& style : styles) {
    PipelineDrawing d{style, {}, {}, {}};
    const std::string stage = styles.size() == 1 ? std::string("drawing")
                                                 : "drawing " + std::to_string(drawings.size() + 1) + " of " +
                                                       std::to_string(styles.size());
    d.drawing = draw_ink(abstraction, style, &d.stats, record_stages ? &d.stages : nullptr, progress, stage);
    if (timings) append_timings(*timings, "ink: ", d.stats.timings);
    drawings.push_back(std::move(d));
  }
  return drawings;
}

PipelineResult run_pipeline(const Scene& scene, const PipelineOptions& options) {
  PipelineResult r;
  RenderOptions render;
  render.supersample = options.supersample;
  render.progress = options.progress;
  render.timings = &r.timings;
  r.gbuffer = render_gbuffer(scene, render);
  if (options.until == PipelineStop::gbuffer) return r;

  StageTimings analysis;
  r.abstraction = compute_abstraction(scene, r.gbuffer, &analysis, options.progress);
  append_timings(r.timings, "analysis: ", analysis);
  if (options.until == PipelineStop::abstraction) return r;

  r.drawings = draw_styles(r.abstraction, options.styles.empty() ? std::vector<InkStyle>{scene_style(scene)} : options.styles,
                           &r.timings, options.record_stages, options.progress);
  return r;
}

}  // namespace inkmat
