#pragma once
// The whole pipeline in one call (docs/ARCHITECTURE.md): scene (scene/) -> G-buffer (render/)
// -> abstraction (abstraction/) -> drawings (ink/), with the seconds of every stage and
// progress. The CLI, the gallery and the benchmarks run it; nothing else chains the stages.
//
//   input:  a Scene; how far to go; the styles to draw with (the scene's own by default)
//   output: PipelineResult — the G-buffer, the abstraction, one drawing per style, timings
//
// Writing files is the caller's (output/drawing_writer.h, render/gbuffer.h, save_abstraction).
#include <vector>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/progress.h>
#include <inkmat/core/timer.h>
#include <inkmat/ink/drawing.h>
#include <inkmat/ink/engine.h>
#include <inkmat/ink/style.h>
#include <inkmat/output/plot.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

namespace inkmat {

/// The last stage to run.
enum class PipelineStop { gbuffer, abstraction, drawing };

struct PipelineOptions {
  PipelineStop until = PipelineStop::drawing;
  /// k x k photoreal samples per pixel; 0 = the scene's setting. The ink engine reads only the
  /// G-buffer's maps, so 1 is enough unless the photoreal image is shown.
  int supersample = 1;
  /// Past the G-buffer stage, the result's G-buffer keeps only its exposure, and its photoreal
  /// image when this is set: the view's maps move into the abstraction, and the maps for
  /// looking at (depth, shading normals) are not made. Until the G-buffer, it has every map.
  bool keep_photoreal = false;
  /// The last drawing frees the abstraction's view maps (tone, speculars, uv) once it has read
  /// them (ink/engine.h draw_ink_releasing_maps): the result's abstraction then has its
  /// measures, mask and normals only. What `inkmat render` and `inkmat batch` do, which need
  /// nothing more; ignored with record_stages.
  bool release_maps = false;
  /// The drawings to make, in order; empty = one, in the scene's own style.
  std::vector<InkStyle> styles;
  /// Keep each drawing's intermediate stages (InkStages: `--debug-dir`, the highlight measure).
  bool record_stages = false;
  /// Optional: hears "rendering" (by rows), "analysing" (by measure) and "drawing" (by engine
  /// stage), each rising to 1.
  Progress* progress = nullptr;
};

struct PipelineDrawing {
  InkStyle style;
  Drawing drawing;  // in plotting order (output/plot.h) unless style.plotter.optimize is off
  InkStats stats;
  InkStages stages;  // empty unless record_stages
  PlotReport engine_order;  // what the engine's own order of the marks would cost a plotter
};

struct PipelineResult {
  GBuffer gbuffer;  // all of it until the G-buffer stage; past it, see keep_photoreal
  Abstraction abstraction;                // computed when until >= abstraction
  std::vector<PipelineDrawing> drawings;  // when until == drawing: one per style
  /// "render: …", "analysis: …", "ink: …" stages, in order.
  StageTimings timings;
};

/// The scene's own style (its `style` section over the defaults, its seed).
InkStyle scene_style(const Scene& scene);

/// What run_pipeline will need for this scene and these options, estimated from the scene
/// before anything is rendered (core/budget.h): the view's G-buffer, maps and analysis, the
/// scene's maps and light probes, each drawing's rasters. The ink engine checks each drawing's
/// tone marks again once the tone is known (ink/engine.h).
JobEstimate estimate_pipeline(const Scene& scene, const PipelineOptions& options = {});

/// Runs the stages up to options.until. Deterministic for the same scene and styles. Refuses a
/// job over the budget (estimate_pipeline) with BudgetError before rendering.
PipelineResult run_pipeline(const Scene& scene, const PipelineOptions& options = {});

/// The pipeline's last stage alone, for an abstraction loaded from disk (`inkmat draw`):
/// one drawing per style, its stages appended to `timings` (optional) as "ink: …", its
/// progress (optional) as "drawing" ("drawing k of n" for several styles).
std::vector<PipelineDrawing> draw_styles(const Abstraction& abstraction, const std::vector<InkStyle>& styles,
                                         StageTimings* timings = nullptr, bool record_stages = false,
                                         Progress* progress = nullptr);

}  // namespace inkmat
