// The inkmat command line: a thin layer that parses flags into options and calls the library.
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include <malloc.h>

#include <CLI/CLI.hpp>

#include "commands.h"

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/budget.h>
#include <inkmat/core/cache.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/interrupt.h>
#include <inkmat/core/timer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/reports/abstraction_figures.h>
#include <inkmat/reports/plot.h>
#include <inkmat/scene/scene.h>

namespace inkmat_cli {

void add_scene_args(CLI::App& cmd, SceneArgs& a, bool with_flags) {
  cmd.add_option("scene", a.scene_path, "scene file (JSON, see docs/SCENE.md)");
  cmd.add_flag("--default", a.use_default, "use the built-in default scene instead of a file");
  if (!with_flags) return;
  cmd.add_flag("-q,--quiet", a.quiet, "print no progress");
  cmd.add_flag("--timings", a.timings, "print where the time went, stage by stage, on stderr");
  cmd.add_option("--supersample", a.supersample, "k: k x k stratified samples per pixel for the photoreal image")
      ->check(CLI::Range(1, 16));
  cmd.add_option("--resolution", a.resolution, "view size W or WxH in pixels (W alone keeps the aspect ratio)");
}

inkmat::Scene load_scene_args(const SceneArgs& a) {
  if (a.use_default == !a.scene_path.empty())
    throw inkmat::InputError("", "command line", a.use_default ? "give either a scene file or --default, not both"
                                                               : "expected a scene file (or --default for the built-in scene)");
  inkmat::Scene scene = a.use_default ? inkmat::default_scene() : inkmat::load_scene(a.scene_path);
  if (!a.resolution.empty())
    std::tie(scene.camera.width, scene.camera.height) = parse_resolution(a.resolution, scene.camera.width, scene.camera.height);
  return scene;
}

}  // namespace inkmat_cli

namespace {

using inkmat_cli::kInputErrorExit;
using inkmat_cli::kOutOfMemoryExit;
using inkmat_cli::SceneArgs;
using inkmat_cli::add_scene_args;

inkmat::Scene load(const SceneArgs& a) { return inkmat_cli::load_scene_args(a); }

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// "PATH: reason" (and the second path, for a copy or rename) of a refused filesystem call.
std::string filesystem_error_text(const std::filesystem::filesystem_error& e) {
  std::string text = e.path1().empty() ? std::string("<path>") : e.path1().string();
  if (!e.path2().empty()) text += " -> " + e.path2().string();
  return text + ": " + e.code().message();
}

/// The subcommand that ran ("render", "materials show"), for messages.
std::string command_name(const CLI::App& app) {
  std::string name;
  for (const CLI::App* cmd = &app; cmd != nullptr;) {
    const auto parsed = cmd->get_subcommands();
    cmd = parsed.empty() ? nullptr : parsed.front();
    if (cmd) name += (name.empty() ? "" : " ") + cmd->get_name();
  }
  return name.empty() ? "inkmat" : name;
}

}  // namespace

int main(int argc, char** argv) {
  // The pipeline allocates and frees many image-sized buffers; glibc would hand each back to
  // the kernel and fault fresh zero pages in for the next (about 0.1 s of a 1024² render).
  // Keeping freed memory for reuse costs no peak memory.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  CLI::App app{"inkmat — pen-and-ink drawings of physically described materials"};
  app.set_version_flag("--version", std::string("inkmat ") + INKMAT_VERSION);
  app.require_subcommand(1);
  // The resource budget (core/budget.h): a job estimated to need more is refused before it
  // allocates. A global option; after the command's name it is still understood (fallthrough).
  std::string max_memory = "4G";
  app.add_option("--max-memory", max_memory,
                 "the most memory a job may take (default 4G; K, M, G or T; a plain number is megabytes): a job "
                 "estimated to need more stops at once with exit 2, saying what to lower")
      ->type_name("SIZE");
  // The cache of derived images (core/cache.h): a folder shared by processes, and its size.
  std::string cache_dir, cache_size = "4G";
  app.add_option("--cache-dir", cache_dir,
                 "keep pre-convolved environments, decoded light probes and procedural maps in this folder for later runs, which "
                 "may run at the same time (default: $INKMAT_CACHE_DIR, else none)")
      ->type_name("DIR");
  app.add_option("--cache-size", cache_size, "the cache folder's size limit (default 4G): past it, the entries used least recently go")
      ->type_name("SIZE");
  app.fallthrough();

  SceneArgs photo_args;
  std::string photo_out;
  CLI::App* photoreal = app.add_subcommand("photoreal", "render the photoreal image of a scene (PNG or EXR)");
  add_scene_args(*photoreal, photo_args);
  photoreal->add_option("-o,--output", photo_out, "output image (.png: sRGB 8-bit; .exr: linear float)")->required();

  SceneArgs gb_args;
  std::string gb_out;
  CLI::App* gbuffer = app.add_subcommand("gbuffer", "render the G-buffer and the maps of paper §4.1 into a folder");
  add_scene_args(*gbuffer, gb_args);
  gbuffer->add_option("--out", gb_out, "output folder (NAME.png and NAME.exr per buffer)")->required();

  SceneArgs an_args;
  std::string an_out;
  bool an_no_figures = false;
  CLI::App* analyze = app.add_subcommand(
      "analyze", "extract the material abstraction of paper §4 (tone, gloss, texture) into a folder, with its figures");
  add_scene_args(*analyze, an_args);
  analyze->add_option("--out", an_out, "output folder: abstraction.json, float EXR maps, figure PNGs")->required();
  analyze->add_flag("--no-figures", an_no_figures, "write abstraction.json and the maps only");

  SceneArgs render_scene;
  inkmat_cli::DrawArgs render_args;
  CLI::App* render = app.add_subcommand("render", "draw a scene in pen and ink: the whole pipeline (paper §3-§5) to SVG, PNG, PDF");
  inkmat_cli::add_scene_args(*render, render_scene, false);
  inkmat_cli::add_draw_args(*render, render_args, true);

  std::string draw_input;
  inkmat_cli::DrawArgs draw_args;
  CLI::App* draw = app.add_subcommand("draw", "draw a saved abstraction (inkmat analyze's abstraction.json) in pen and ink");
  draw->add_option("abstraction", draw_input, "abstraction.json, or the folder holding it")->required();
  inkmat_cli::add_draw_args(*draw, draw_args, false);

  inkmat_cli::ToneArgs tone_args;
  CLI::App* batch = app.add_subcommand(
      "batch", "run a manifest of many drawings in one process: resumable, sharded with --shard I/N (docs/BATCH.md)");
  inkmat_cli::BatchArgs batch_args;
  inkmat_cli::add_batch_args(*batch, batch_args);
  CLI::App* tone = app.add_subcommand("tone", "draw the tone of any image (PNG, JPEG, EXR) in stipples or lines to SVG, PNG, PDF");
  inkmat_cli::add_tone_args(*tone, tone_args);

  inkmat_cli::EvalArgs eval_args;
  CLI::App* eval = app.add_subcommand(
      "eval", "measure the engine's tone fidelity and blue-noise quality on reference targets (docs/BENCHMARKS.md)");
  eval->add_option("--size", eval_args.size, "target size in pixels")->check(CLI::Range(64, 4096));
  eval->add_option("--stipples", eval_args.stipples, "number of stipples on the shaded sphere")->check(CLI::Range(100, 1000000));
  eval->add_option("--seed", eval_args.seed, "seed")->check(inkmat_cli::unsigned_digits());
  eval->add_option("--json", eval_args.json, "also write the figures to this JSON file");
  eval->add_flag("--highlights", eval_args.highlights,
                 "instead: the highlight series (lobes under a sun and a window probe, three built-in materials under "
                 "the sky), drawn highlights against the photoreal ones");
  eval->add_option("--figures", eval_args.figures, "with --highlights: write each case's picture (photoreal | drawing | match) here");

  std::string sheet_out, sheet_title;
  int sheet_columns = 3, sheet_cell = 512;
  std::vector<std::string> sheet_items;
  CLI::App* sheet = app.add_subcommand("sheet", "lay PNG pictures out as a captioned figure sheet (docs/figures)");
  sheet->add_option("-o,--output", sheet_out, "the sheet (PNG)")->required();
  sheet->add_option("--title", sheet_title, "title over the sheet");
  sheet->add_option("--columns", sheet_columns, "pictures per row")->check(CLI::Range(1, 16));
  sheet->add_option("--cell", sheet_cell, "width of each picture in pixels")->check(CLI::Range(16, 4096));
  sheet->add_option("items", sheet_items, "PICTURE.png CAPTION pairs")->required();

  inkmat_cli::MaterialsArgs materials_args;
  CLI::App* materials = app.add_subcommand("materials", "list the built-in materials, one per line (name first)");
  materials->add_flag("--tsv", materials_args.tsv, "tab-separated fields (name, class, brdf, maps, description)");
  CLI::App* materials_show = materials->add_subcommand("show", "write one built-in material's maps and parameters");
  materials_show->add_option("name", materials_args.show, "the material's name")->required();
  materials_show->add_option("--out", materials_args.out, "output folder")->required();

  inkmat_cli::GalleryArgs gallery_args;
  CLI::App* gallery = app.add_subcommand(
      "gallery", "render every built-in material and the paper's figures into a web page (DIR/index.html)");
  gallery->add_option("--out", gallery_args.out, "output folder")->required();
  gallery->add_option("--resolution", gallery_args.resolution, "view size of every render, in pixels")->check(CLI::Range(32, 4096));
  gallery->add_option("--materials", gallery_args.materials, "only these built-in materials (default: all)")->delimiter(',');
  gallery->add_option("--envmaps", gallery_args.envmaps,
                      "a folder with the real light probes (probulator_ennis.hdr, probulator_grace.hdr) for Fig. 11");
  gallery->add_option("--concurrent", gallery_args.concurrent, "renders at a time")->check(CLI::Range(1, 64));
  gallery->add_flag("-q,--quiet", gallery_args.quiet, "print no progress");

  inkmat_cli::SchemaArgs schema_args;
  CLI::App* schema = app.add_subcommand("schema", "print a settings section's table of keys (docs/SCENE.md), or update that file's");
  inkmat_cli::add_schema_args(*schema, schema_args);

  CLI::App* scene_cmd = app.add_subcommand("default-scene", "print the built-in default scene as JSON (a starting point)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kInputErrorExit;
  }

  // Every command runs inside one OutputTransaction where its outputs are a set (a drawing's
  // SVG, PNG, PDF, settings and debug pictures; analyze's folder; a G-buffer; the gallery's,
  // eval's and a material's folders, which are staged whole): all of them are renamed into
  // place when the command succeeds, none when it fails or is interrupted.
  inkmat::install_interrupt_cleanup();
  const auto run_command = [&]() -> int {
    inkmat::set_resource_budget({inkmat::parse_memory_size(max_memory, "--max-memory"), 0});
    if (cache_dir.empty())
      if (const char* env = std::getenv("INKMAT_CACHE_DIR")) cache_dir = env;
    if (!cache_dir.empty())
      inkmat::set_cache_folder(cache_dir, static_cast<std::uint64_t>(inkmat::parse_memory_size(cache_size, "--cache-size")));
    // Commands of many renders keep what the next may reuse in memory too (a quarter of the
    // budget at most); one render would only hold its maps twice.
    if (*batch || *gallery)
      inkmat::set_memory_cache_limit(std::min<std::uint64_t>(std::uint64_t{1} << 30,
                                                             static_cast<std::uint64_t>(inkmat::resource_budget().memory_bytes) / 4));
    if (*scene_cmd) {
      std::cout << inkmat::default_scene_json();
      return 0;
    }
    if (*sheet) {
      if (sheet_items.size() % 2 != 0)
        throw inkmat::InputError("", "sheet", "expected PICTURE.png CAPTION pairs, got an odd number of items");
      std::vector<inkmat::FigurePanel> panels;
      for (std::size_t i = 0; i < sheet_items.size(); i += 2)
        panels.push_back({inkmat::read_image(sheet_items[i]), sheet_items[i + 1]});
      inkmat::write_png(inkmat::compose_figure(panels, sheet_columns, sheet_cell, sheet_title), sheet_out);
      return 0;
    }
    render_scene.quiet = render_args.quiet;
    if (*render) return inkmat_cli::run_render(render_scene, render_args);
    if (*draw) return inkmat_cli::run_draw(draw_input, draw_args);
    if (*tone) return inkmat_cli::run_tone(tone_args);
    if (*batch) return inkmat_cli::run_batch(batch_args);
    if (*eval) return inkmat_cli::run_eval(eval_args);
    if (*materials) return inkmat_cli::run_materials(materials_args);
    if (*gallery) return inkmat_cli::run_gallery(gallery_args);
    if (*schema) return inkmat_cli::run_schema(schema_args);
    SceneArgs& args = *photoreal ? photo_args : (*gbuffer ? gb_args : an_args);
    const std::string& out_dir = *gbuffer ? gb_out : an_out;
    if ((*gbuffer || *analyze) && std::filesystem::exists(out_dir) && !std::filesystem::is_directory(out_dir))
      throw inkmat::InputError(out_dir, "--out", "expected a folder, and this is a file");
    if (*photoreal) {
      const std::string ext = lower_extension(photo_out);
      if (ext != ".png" && ext != ".exr") throw inkmat::InputError(photo_out, "-o", "expected a .png or .exr output file");
      // Fail before the render, not after it, when the file cannot be written there.
      const std::filesystem::path parent = std::filesystem::absolute(photo_out).parent_path();
      if (!std::filesystem::is_directory(parent))
        throw inkmat::InputError(photo_out, "-o", "the folder '" + parent.string() + "' does not exist");
    }
    inkmat::StageTimings timings;
    inkmat::StageTimer timer(&timings);
    const inkmat::Scene scene = load(args);
    timer.lap("scene: read and validate");
    inkmat::StderrProgress progress(args.quiet ? inkmat::StderrProgress::Mode::quiet : inkmat::StderrProgress::Mode::automatic);
    inkmat::PipelineOptions options;
    options.until = *analyze ? inkmat::PipelineStop::abstraction : inkmat::PipelineStop::gbuffer;
    options.supersample = args.supersample;
    options.progress = &progress;
    {
      // These commands write every buffer through the image codec (~80 MB of libraries).
      inkmat::JobEstimate job = inkmat::estimate_pipeline(scene, options);
      job.add("writing the images", 80e6 + 25.0 * scene.camera.width * scene.camera.height, 0, "lower the resolution");
      inkmat::enforce_budget(job, scene.file, "");
    }
    const inkmat::PipelineResult run = inkmat::run_pipeline(scene, options);
    inkmat::append_timings(timings, "", run.timings);
    inkmat::StageTimer write_timer(&timings);
    const inkmat::GBuffer& g = run.gbuffer;
    if (*photoreal) {
      if (lower_extension(photo_out) == ".exr") inkmat::write_exr(g.photoreal, photo_out);
      else inkmat::write_photoreal_png(g, photo_out);
      if (!args.quiet) std::cerr << "wrote " << photo_out << " (exposure " << g.exposure << ")\n";
    } else if (*gbuffer) {
      inkmat::write_gbuffer(g, gb_out);
      if (!args.quiet) std::cerr << "wrote " << g.named().size() << " buffers to " << gb_out << " (exposure " << g.exposure << ")\n";
    } else {
      const inkmat::Abstraction& a = run.abstraction;
      const bool existed = std::filesystem::exists(an_out);
      std::size_t figures = 0;
      try {
        inkmat::save_abstraction(a, an_out);
        if (!an_no_figures) figures = inkmat::write_abstraction_figures(a, an_out).size();
      } catch (...) {
        std::error_code ec;
        if (!existed) std::filesystem::remove_all(an_out, ec);
        throw;
      }
      // One block per material; a header line names each where the view has several.
      for (std::size_t k = 0; k < a.part_count(); ++k) {
        const inkmat::MaterialAbstraction& m = a.part(k);
        if (a.part_count() > 1)
          std::printf("%smaterial %zu of %zu: %s\n", k ? "\n" : "", k + 1, a.part_count(), m.name.empty() ? "(unnamed)" : m.name.c_str());
        std::printf("specular_contrast   %.4f\n", m.contrast.contrast);
        std::printf("specular_sharpness  %.3f (lobe alone %.3f, band limit %d)\n", m.sharpness.sharpness,
                    m.sharpness.lobe_cutoff, m.sharpness.band_limit);
        if (m.roughness.roughness_px) std::printf("roughness_px        %.2f\n", *m.roughness.roughness_px);
        else std::printf("roughness_px        none (flat normal map)\n");
        std::printf("dominant_orientations_rad ");
        if (m.orientations.dominant_orientations_rad.empty()) std::printf("none");
        for (double d : m.orientations.dominant_orientations_rad) std::printf("%.4f ", d);
        std::printf("\nfeature_lines       %zu\n", m.feature_lines.size());
      }
      if (!args.quiet)
        std::cerr << "wrote " << an_out << "/abstraction.json, its maps and " << figures << " pictures\n";
    }
    write_timer.lap(*analyze ? "output: abstraction and figures" : "output: write files");
    if (args.timings)
      for (const auto& [stage, seconds] : timings) std::fprintf(stderr, "%-36s %8.1f ms\n", stage.c_str(), seconds * 1e3);
    return 0;
  };

  try {
    inkmat::OutputTransaction outputs;
    const int code = run_command();
    if (code == 0) outputs.commit();
    return code;
  } catch (const inkmat::InputError& e) {
    std::cerr << "inkmat: error: " << e.what() << "\n";
    return kInputErrorExit;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user named that the system refuses (a parent that is a file, a name too long,
    // no permission): the user's to fix, so exit 2 with the path and the system's reason.
    std::cerr << "inkmat: error: " << filesystem_error_text(e) << "\n";
    return kInputErrorExit;
  } catch (const std::bad_alloc&) {
    std::cerr << "inkmat: error: out of memory while running '" << command_name(app) << "'"
              << " (lower the resolution, the page's dpi or the map sizes)\n";
    return kOutOfMemoryExit;
  } catch (const std::exception& e) {
    std::cerr << "inkmat: internal error: " << e.what() << "\n";
    return 1;
  }
}
