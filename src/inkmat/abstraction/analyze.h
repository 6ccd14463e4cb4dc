#pragma once
// Stage 3 of the pipeline, its entry point (paper §4): the material abstraction
// (abstraction/abstraction.h) computed from a scene's material and the G-buffer of its view.
//
//   input:  Scene (scene/scene.h) and its GBuffer (render/gbuffer.h)
//   output: Abstraction (abstraction/abstraction.h)
#include <string>
#include <utility>
#include <vector>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/progress.h>
#include <inkmat/core/timer.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

namespace inkmat {

/// Computes every parameter from the scene's material and the G-buffer of its view. Uses both
/// cores. Deterministic. `timings` (optional) gets the seconds of each measure; `progress`
/// (optional) hears "analysing" rise as each of its six measures finishes.
Abstraction compute_abstraction(const Scene& scene, const GBuffer& gbuffer, StageTimings* timings = nullptr,
                                Progress* progress = nullptr);
/// The same, moving the view's maps out of the G-buffer instead of copying them (the
/// pipeline's way: the G-buffer's memory becomes the abstraction's). `gbuffer` keeps its
/// exposure, depth, shading normals and photoreal image.
Abstraction compute_abstraction(const Scene& scene, GBuffer&& gbuffer, StageTimings* timings = nullptr,
                                Progress* progress = nullptr);

}  // namespace inkmat
