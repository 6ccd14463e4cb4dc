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

}  // namespace inkmat
