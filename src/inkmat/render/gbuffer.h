#pragma once
// Stage 2 of the pipeline — the single-pass, non-recursive ray tracer of paper §4.1.
//
//   input:  Scene (scene/scene.h)
//   output: GBuffer — per pixel of the camera's resolution:
//     mask                 1 where the primary ray through the pixel centre hits the object
//     depth                distance from the camera plane along the view axis (scene units; 0 off the object)
//     uv                   texture coordinates "U","V" of the hit (before uv_scale)
//     normal_geometric     "X","Y","Z": the surface normal without the normal map, camera space
//     normal_shading       the same with the normal map applied
//     tone                 luminance of (diffuse map x BRDF x illumination) with the geometric normal,
//                          times the exposure, clamped to [0,1]; 1 off the object (white paper)
//     specular_textured    luminance of the lobes alone with the shading normal, times the exposure
//     specular_untextured  the same with the geometric normal
//     photoreal            "R","G","B": the full BRDF with the normal map, linear, times the exposure
//     material_id          the part hit (Scene::part: a model file's material), 0 off the object
//   Camera space: x right, y up, z towards the camera. One exposure for all maps (ARCHITECTURE):
//   the scene's, or automatic, putting the 99.5th percentile of the photoreal luminance on the
//   object at 1.
#include <string>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/progress.h>
#include <inkmat/core/timer.h>
#include <inkmat/scene/scene.h>

namespace inkmat {

struct GBuffer {
  Image mask, depth, uv, normal_geometric, normal_shading;
  Image tone, specular_textured, specular_untextured, photoreal;
  Image material_id;
  double exposure = 1;
  int width() const { return mask.empty() ? photoreal.width() : mask.width(); }
  int height() const { return mask.empty() ? photoreal.height() : mask.height(); }

  /// The buffers by their file names, in a fixed order.
  std::vector<std::pair<std::string, const Image*>> named() const;
};

/// The maps a render fills; the others stay empty. The analysis and the ink engine read only
/// the `drawing` ones: mask, uv, normal_geometric, tone, the two speculars, and material_id
/// where the scene has several parts. Depth, the shading normals and the photoreal image are
/// for looking at (`inkmat gbuffer`, `inkmat photoreal`); leaving them out saves 28 of the 68
/// bytes a pixel (docs/BENCHMARKS.md, "Memory").
enum class GBufferMaps { all, drawing, drawing_and_photoreal };

struct RenderOptions {
  GBufferMaps maps = GBufferMaps::all;
  int supersample = 0;            // k x k samples per pixel for photoreal; 0 = the scene's setting
  Progress* progress = nullptr;   // optional
  StageTimings* timings = nullptr;  // optional: filled with the stages' times
};

GBuffer render_gbuffer(const Scene& scene, const RenderOptions& options = {});

/// Writes NAME.png (viewable: normals as colours, tone/specular/photoreal as exposed, sRGB for
/// photoreal, the rest normalised to their range) and NAME.exr (raw float) for every buffer
/// into `dir` (created if needed). Each file is written atomically.
void write_gbuffer(const GBuffer& g, const std::string& dir);

/// A viewable 8-bit PNG of the photoreal image (sRGB, clamped), written atomically.
void write_photoreal_png(const GBuffer& g, const std::string& path);

}  // namespace inkmat
