#pragma once
// The gallery's plan (which renders, for which page) and its HTML pages (gallery.h).
//
//   input:  each render's job and measured parameters (in the plan's order)
//   output: DIR/index.html, DIR/NAME.html per material, DIR/fig01.html ... fig15.html
//
// Pages are static HTML with one inline style sheet and no external resources, so the folder
// can be copied anywhere and opened from disk. A short inline script marks, once the page has
// loaded, how many of its images loaded (`data-images-loaded` / `data-images-broken` on
// <body>) and shows a notice when one did not: the gallery's browser test reads these.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/reports/gallery.h>

namespace inkmat {

struct GalleryJob {
  std::string id;      // folder under DIR/renders/
  std::string title;   // caption
  std::string group;   // "material", "fig11", "fig13", "fig15"
  nlohmann::json scene;
  bool figures = false;  // the abstraction's pictures (fig4 ... fig8)
  bool stipple = true, hatch = true;
};

struct GalleryPlan {
  std::vector<std::string> materials;
  std::vector<GalleryJob> jobs;
};

struct GalleryRender {
  GalleryJob job;
  nlohmann::json parameters;          // abstraction_to_json (no images) + "stipple"/"hatch" ink stats + "seconds"
  std::vector<std::string> figures;   // file names in the render's folder
  double seconds = 0;
};

/// The renders the pages need, in page order (materials first). Throws InputError for an
/// unknown material name.
GalleryPlan plan_gallery(const GalleryOptions& options);

/// Runs one render into DIR/renders/ID/ (scene.json, photoreal.png, the drawings, the
/// abstraction figures when asked, parameters.json) and returns what it measured.
GalleryRender run_gallery_render(const GalleryJob& job, const std::string& out_dir);

/// Writes every page (each atomically) and returns their paths, index first.
std::vector<std::string> write_gallery_pages(const std::vector<GalleryRender>& renders, const GalleryOptions& options,
                                             const GalleryReport& report);

}  // namespace inkmat
