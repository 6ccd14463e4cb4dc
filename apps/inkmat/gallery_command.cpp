// `inkmat gallery`: every built-in material and the paper's figures as a web page (commands.h,
// gallery/gallery.h).
#include "commands.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <inkmat/core/image_io.h>
#include <inkmat/reports/gallery.h>

namespace inkmat_cli {

int run_gallery(const GalleryArgs& a) {
  inkmat::GalleryOptions o;
  // The whole folder is one output (core/image_io.h): all of it lands, or none.
  o.out_dir = inkmat::stage_output_folder(a.out, "--out");
  o.resolution = a.resolution;
  o.materials = a.materials;
  o.envmaps_dir = a.envmaps;
  o.concurrent_renders = a.concurrent;
  if (!a.quiet)
    o.on_render_done = [](int done, int total, const std::string& id, double seconds) {
      std::fprintf(stderr, "gallery: [%2d/%d] %-22s %5.2f s\n", done, total, id.c_str(), seconds);
    };
  const inkmat::GalleryReport report = inkmat::make_gallery(o);
  std::printf("gallery: %d renders in %.1f s (%.1f s of rendering, %d at a time)\n", report.renders, report.seconds,
              report.render_seconds, a.concurrent);
  std::printf("gallery: open %s\n",
              (std::filesystem::path(a.out) / std::filesystem::path(report.pages.front()).filename()).c_str());
  return 0;
}

}  // namespace inkmat_cli
