#pragma once
// Stage 6 — the gallery: every built-in material through the whole pipeline, and pages that
// reproduce the paper's figures, as a static web page (`inkmat gallery`).
//
//   input:  the built-in materials (material/presets.h), built-in environments and meshes, and
//           optionally a folder of real light probes (../shared/data/envmaps)
//   output: DIR/index.html      every material: photoreal | stipples | hatching | abstraction
//                               pictures, beside its measured parameters (§4) and mark counts (§5)
//           DIR/NAME.html       one material: every abstraction figure, the scene to re-render it
//           DIR/fig01.html      a set of materials drawn (paper Fig. 1)
//           DIR/fig11.html      one glossy material under different environments (Fig. 11)
//           DIR/fig13.html      rising specular sharpness, the highlight shrinking and sharpening (Fig. 13)
//           DIR/fig14.html      photoreal beside drawing for eight materials (Fig. 14)
//           DIR/fig15.html      shape preserved on meshes (Fig. 15)
//           DIR/renders/ID/     each render's files: scene.json, photoreal.png, stipple.{svg,png},
//                               hatch.{svg,png}, abstraction figures, parameters.json
//
// Renders run two at a time (the machine's two cores; each render is itself parallel where its
// stages are, on the same thread pool), in a fixed order of results, so the pages are the same
// for any thread count.
// Every file is written atomically; the pages are written last.
#include <functional>
#include <string>
#include <vector>

namespace inkmat {

struct GalleryOptions {
  std::string out_dir;
  int resolution = 512;                // view width and height of every render
  std::vector<std::string> materials;  // built-in material names; empty: all of them
  std::string envmaps_dir;             // real probes for Fig. 11 (their README names); "": built-in only
  int concurrent_renders = 2;
  /// Called after each render with (finished, total, render id, seconds); may be empty.
  std::function<void(int, int, const std::string&, double)> on_render_done;
};

struct GalleryReport {
  int renders = 0;
  double seconds = 0;                // wall clock of the whole gallery
  double render_seconds = 0;         // summed over renders (> seconds when they overlap)
  std::vector<std::string> pages;    // paths of the HTML pages written, index first
};

/// Throws InputError for an unknown material name or an unusable output folder; never leaves
/// a half-written file.
GalleryReport make_gallery(const GalleryOptions& options);

}  // namespace inkmat
