// `inkmat render` and `inkmat draw`: the whole pipeline to a drawing, or a saved abstraction
// to a drawing; and the output side they share with `inkmat tone` (commands.h).
#include "commands.h"

#include <inkmat/core/cache.h>

#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <tuple>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/core/timer.h>
#include <inkmat/ink/engine.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/reports/ink_figures.h>

namespace inkmat_cli {

namespace fs = std::filesystem;

void add_draw_args(CLI::App& cmd, DrawArgs& a, bool with_resolution, bool with_debug_dir) {
  cmd.add_option("-o,--output", a.svg, "the drawing as SVG (one Inkscape layer per mark kind)")->required();
  cmd.add_option("--png", a.png, "also a PNG (black ink on white; the view's size in pixels, or --dpi)");
  cmd.add_option("--pdf", a.pdf, "also a PDF (the page in millimetres)");
  cmd.add_option("--gcode", a.gcode, "also G-code for a GRBL pen plotter (style.plotter.gcode)");
  cmd.add_flag("--gcode-per-layer", a.gcode_per_layer,
               "with --gcode: one file per layer, NAME-LAYER.gcode, instead of one file with a pause at each pen change");
  cmd.add_option("--hpgl", a.hpgl, "also HPGL for an HP 7475A-style plotter (one pen number per layer: style.pens)");
  cmd.add_flag("--no-optimize", a.no_optimize, "keep the engine's order of the marks (style.plotter.optimize = false)");
  cmd.add_option("--dpi", a.dpi, "PNG resolution in dots per inch of the page (default: one pixel per view pixel)")
      ->check(finite_range(1.0, 4800.0));
  cmd.add_option("--style", a.marks, "tone marks: stipple or hatch (overrides style.marks)")
      ->check(CLI::IsMember({"stipple", "hatch"}));
  cmd.add_option("--seed", a.seed, "seed of the marks' randomness (overrides the scene's seed)")->check(unsigned_digits());
  cmd.add_option("--settings", a.settings,
                 "a JSON file whose `style` (and `resolution`) are used: a scene, or the .settings.json written "
                 "beside an earlier drawing");
  if (with_resolution)
    cmd.add_option("--resolution", a.resolution, "view size W or WxH in pixels (W alone keeps the aspect ratio)");
  if (with_debug_dir) cmd.add_option("--debug-dir", a.debug_dir, "write the engine's stages as pictures into this folder");
  cmd.add_flag("-q,--quiet", a.quiet, "print no progress");
  cmd.add_flag("--timings", a.timings, "print where the time went and the peak memory, on stderr");
}

namespace {

std::string lower_ext(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// "out.svg" -> "out.settings.json".
std::string settings_path(const std::string& svg) {
  fs::path p(svg);
  p.replace_extension(".settings.json");
  return p.string();
}


double peak_memory_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

/// Writes every requested file of the pipeline's drawing (each atomically) and the settings
/// beside the SVG.
void write_and_report(const inkmat::Abstraction& abstraction, const inkmat::PipelineDrawing& drawn, const DrawArgs& a,
                      nlohmann::json settings, inkmat::StageTimings& timings) {
  WrittenDrawing written =
      write_drawing_files(drawn.drawing, drawn.style, drawn.stats, drawn.engine_order, a, std::move(settings), timings);
  if (!a.debug_dir.empty()) {
    inkmat::StageTimer timer(&timings);
    for (const std::string& p : inkmat::write_ink_stages(abstraction, drawn.stages, drawn.stats.pen_width_px, a.debug_dir))
      written.paths.push_back(p);
    timer.lap("output: debug pictures");
  }
  report_drawing(drawn.stats, drawn.style, a, written);
}

}  // namespace

void check_output(const std::string& path, const char* flag, const char* ext) {
  if (path.empty()) return;
  if (lower_ext(path) != ext)
    throw inkmat::InputError(path, flag, std::string("expected a file name ending in ") + ext);
  const fs::path parent = fs::absolute(path).parent_path();
  if (!fs::is_directory(parent))
    throw inkmat::InputError(path, flag, "the folder '" + parent.string() + "' does not exist");
  if (fs::is_directory(path)) throw inkmat::InputError(path, flag, "expected a file, and this is a folder");
}

std::pair<int, int> parse_resolution(const std::string& text, int width, int height) {
  const auto fail = [&] {
    throw inkmat::InputError("", "--resolution", "expected W or WxH with whole numbers from 16 to 8192, got '" + text + "'");
  };
  std::size_t x = text.find_first_of("xX");
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 5) fail();
    const int v = std::stoi(s);
    if (v < 16 || v > 8192) fail();
    return v;
  };
  if (x == std::string::npos) {
    const int w = number(text);
    return {w, std::max(16, static_cast<int>(std::lround(static_cast<double>(w) * height / std::max(1, width))))};
  }
  return {number(text.substr(0, x)), number(text.substr(x + 1))};
}

// --- shared by the drawing commands (commands.h) ---------------------------------------

void check_outputs(const DrawArgs& a) {
  check_output(a.svg, "-o", ".svg");
  check_output(a.png, "--png", ".png");
  check_output(a.pdf, "--pdf", ".pdf");
  check_output(a.gcode, "--gcode", ".gcode");
  check_output(a.hpgl, "--hpgl", ".hpgl");
  if (a.gcode_per_layer && a.gcode.empty()) throw inkmat::InputError("", "--gcode-per-layer", "expected --gcode FILE with it");
  if (!a.debug_dir.empty() && fs::exists(a.debug_dir) && !fs::is_directory(a.debug_dir))
    throw inkmat::InputError(a.debug_dir, "--debug-dir", "expected a folder, and this is a file");
}

void print_timings(const DrawArgs& a, const inkmat::StageTimings& timings) {
  if (!a.timings) return;
  double total = 0;
  for (const auto& [stage, seconds] : timings) {
    std::fprintf(stderr, "%-52s %8.1f ms\n", stage.c_str(), seconds * 1e3);
    total += seconds;
  }
  std::fprintf(stderr, "%-52s %8.1f ms\n", "total", total * 1e3);
  std::fprintf(stderr, "%-52s %8.1f MB\n", "peak memory (resident)", peak_memory_mb());
  const inkmat::CacheStats c = inkmat::cache_stats();
  std::fprintf(stderr, "cache: %llu from memory, %llu from the folder, %llu computed, %llu corrupt\n",
               static_cast<unsigned long long>(c.memory_hits), static_cast<unsigned long long>(c.folder_hits),
               static_cast<unsigned long long>(c.misses), static_cast<unsigned long long>(c.corrupt));
}

inkmat::InkStyle effective_style(const nlohmann::json& scene_style, const std::string& scene_file,
                                 std::uint64_t scene_seed, const DrawArgs& a, const inkmat::DrawSettings* settings) {
  const bool from_settings = settings && settings->style;
  inkmat::InkStyle s = inkmat::parse_style(from_settings ? *settings->style : scene_style,
                                           from_settings ? a.settings : scene_file, "style", scene_seed);
  if (!a.marks.empty()) s.marks = a.marks == "hatch" ? inkmat::InkStyle::Marks::hatch : inkmat::InkStyle::Marks::stipple;
  if (a.seed) s.seed = *a.seed;
  if (a.no_optimize) s.plotter.optimize = false;
  // `auto`: the plotter's step is HPGL's when an HPGL file is asked for, so that the SVG and PNG
  // beside it show the marks where the plotter draws them; the value used is recorded.
  s.plotter.step_mm = inkmat::resolved_plotter_step_mm(s.plotter, !a.hpgl.empty());
  return s;
}

std::optional<inkmat::DrawSettings> read_settings(const DrawArgs& a) {
  if (a.settings.empty()) return std::nullopt;
  return inkmat::parse_draw_settings(inkmat::parse_json_file(a.settings), a.settings);
}

void report_drawing(const inkmat::InkStats& s, const inkmat::InkStyle& style, const DrawArgs& a,
                    const WrittenDrawing& written, bool tone_only) {
  std::printf("marks               %s\n", inkmat::to_string(style.marks));
  std::printf("pen_width_px        %.2f (%.2f mm)\n", s.pen_width_px, style.page.pen_width_mm);
  if (tone_only) {
    std::printf("tone_marks          %d drawn\n", s.tone_marks);
  } else {
    std::printf("texture_scale       %.3f drawing px per texture px\n", s.texture_scale);
    std::printf("prototype_lines     %d (omega_length %.1f px)\n", s.prototype_lines, s.omega_length_px);
    std::printf("texture_marks       %d (%d shortest prototypes dropped; %.3f of the object claimed, %.3f inked)\n",
                s.texture_marks, s.texture_dropped_prototypes, s.texture_claim, s.texture_coverage);
    std::printf("tone_marks          %d placed, %d highlight removed (%d swaps), %d clipped near texture, %d drawn\n",
                s.initial_tone_marks, s.highlight_marks, s.swaps, s.clipped_by_texture, s.tone_marks);
    std::printf("demarcation         %s (%d strokes; specular sharpness %.2f, p_sharp %.2f)\n", s.demarcation ? "yes" : "no",
                s.demarcation_strokes, s.specular_sharpness, style.p_sharp);
    std::printf("contour_strokes     %d\n", s.contour_strokes);
  }
  // The plot, per layer with marks and in total; optimised, also the engine's own order.
  std::printf("plot                %s%s\n", inkmat::plot_report_line(written.plotted.total).c_str(),
              style.plotter.optimize ? "" : " (the engine's order: --no-optimize)");
  for (std::size_t i = 0; i < written.plotted.layers.size(); ++i) {
    const auto& [id, m] = written.plotted.layers[i];
    if (m.lifts == 0) continue;
    std::printf("plot.%-15s %s", id.c_str(), inkmat::plot_report_line(m).c_str());
    if (style.plotter.optimize && i < written.engine_order.layers.size())
      std::printf("; engine order: pen-up %.0f mm", written.engine_order.layers[i].second.pen_up_mm);
    std::printf("\n");
  }
  if (style.plotter.optimize) {
    const double before = written.engine_order.total.pen_up_mm;
    std::printf("plot_engine_order   %s (pen-up travel x%.2f of that)\n",
                inkmat::plot_report_line(written.engine_order.total).c_str(),
                written.plotted.total.pen_up_mm > 0 ? before / written.plotted.total.pen_up_mm : 1.0);
  }
  if (!a.quiet)
    for (const std::string& p : written.paths) std::cerr << "wrote " << p << "\n";
}

namespace {
/// "out.gcode" -> "out-tone.gcode".
std::string layer_file(const std::string& path, const std::string& layer_id) {
  fs::path p(path);
  const std::string ext = p.extension().string();
  p.replace_filename(p.stem().string() + "-" + layer_id + ext);
  return p.string();
}
}  // namespace

WrittenDrawing write_drawing_files(const inkmat::Drawing& d, const inkmat::InkStyle& style, const inkmat::InkStats& stats,
                                   const inkmat::PlotReport& engine_order, const DrawArgs& a, nlohmann::json settings,
                                   inkmat::StageTimings& timings) {
  inkmat::StageTimer timer(&timings);
  WrittenDrawing written;
  written.engine_order = engine_order;
  const inkmat::PlotPlan plan = inkmat::plan_plot(d, style.page, style.plotter);
  written.plotted = inkmat::plot_report(plan, style.plotter);
  inkmat::write_svg(d, style.page, a.svg);
  written.paths.push_back(a.svg);
  if (!a.png.empty()) {
    inkmat::write_drawing_png(d, style.page, a.png, a.dpi);
    written.paths.push_back(a.png);
  }
  if (!a.pdf.empty()) {
    inkmat::write_pdf(d, style.page, a.pdf);
    written.paths.push_back(a.pdf);
  }
  if (!a.gcode.empty() && !a.gcode_per_layer) {
    inkmat::write_text_atomically(a.gcode, inkmat::plan_to_gcode(plan, style.plotter));
    written.paths.push_back(a.gcode);
  }
  if (!a.gcode.empty() && a.gcode_per_layer) {
    for (std::size_t i = 0; i < plan.layers.size(); ++i) {
      if (plan.layers[i].paths.empty()) continue;
      const std::string path = layer_file(a.gcode, plan.layers[i].id);
      inkmat::write_text_atomically(path, inkmat::plan_to_gcode(plan, style.plotter, {i}));
      written.paths.push_back(path);
    }
  }
  if (!a.hpgl.empty()) {
    inkmat::write_text_atomically(a.hpgl, inkmat::plan_to_hpgl(plan));
    written.paths.push_back(a.hpgl);
  }
  const inkmat::PageLayout layout = inkmat::page_layout(d.width, d.height, style.page);
  settings["style"] = inkmat::style_to_json(style);
  settings["resolution"] = {d.width, d.height};
  settings["page_mm"] = {layout.sheet_width_mm, layout.sheet_height_mm};
  settings["drawing_mm"] = {{"offset", {layout.offset_x_mm, layout.offset_y_mm}},
                            {"size", {d.width * layout.mm_per_px, d.height * layout.mm_per_px}}};
  settings["stats"] = inkmat::ink_stats_json(stats);
  settings["plot"] = {{"plotted", inkmat::plot_report_json(written.plotted)},
                      {"engine_order", inkmat::plot_report_json(engine_order)},
                      {"optimized", style.plotter.optimize}};
  settings["inkmat"] = INKMAT_VERSION;
  const std::string sp = settings_path(a.svg);
  const std::string text = settings.dump(2) + "\n";
  inkmat::write_text_atomically(sp, text);
  written.paths.push_back(sp);
  timer.lap("output: write files");
  return written;
}

void enforce_job(inkmat::JobEstimate job, int width, int height, const inkmat::InkStyle& style, const DrawArgs& a,
                 const std::string& file) {
  // The sheet: a drawing that does not fit inside the margins fails now, not after the render.
  (void)inkmat::page_layout(width, height, style.page);
  if (!a.png.empty()) {
    inkmat::check_png_size(width, height, style.page, a.dpi, a.png);
    inkmat::add_png_estimate(job, width, height, style.page, a.dpi);
  }
  inkmat::enforce_budget(job, file, "");
}

// --- the commands -----------------------------------------------------------------------

int run_render(const SceneArgs& scene_args, const DrawArgs& a) {
  check_outputs(a);
  inkmat::StageTimings timings;
  inkmat::StageTimer timer(&timings);
  const std::optional<inkmat::DrawSettings> settings = read_settings(a);
  inkmat::Scene scene = load_scene_args(scene_args);
  // Resolution: the flag, else the settings file's, else the scene's.
  if (!a.resolution.empty()) {
    const auto [w, h] = parse_resolution(a.resolution, scene.camera.width, scene.camera.height);
    scene.camera.width = w, scene.camera.height = h;
  } else if (settings && settings->resolution) {
    std::tie(scene.camera.width, scene.camera.height) = *settings->resolution;
  }
  // The style is read before the render, so that a bad one fails at once.
  const inkmat::InkStyle style = effective_style(scene.style, scene.file, scene.seed, a, settings ? &*settings : nullptr);
  timer.lap("scene: read and validate");

  inkmat::StderrProgress progress(a.quiet ? inkmat::StderrProgress::Mode::quiet : inkmat::StderrProgress::Mode::automatic);
  inkmat::PipelineOptions options;
  options.supersample = 1;  // the ink engine reads the G-buffer's maps, not the photoreal image
  options.styles = {style};
  options.record_stages = !a.debug_dir.empty();
  options.release_maps = true;  // nothing below reads the view maps but the debug pictures
  options.progress = &progress;
  enforce_job(inkmat::estimate_pipeline(scene, options), scene.camera.width, scene.camera.height, style, a, scene.file);
  inkmat::PipelineResult run = inkmat::run_pipeline(scene, options);
  inkmat::append_timings(timings, "", run.timings);

  nlohmann::json record;
  record["command"] = "render";
  record["scene"] = scene.file.empty() ? std::string("<built-in default scene>") : fs::absolute(scene.file).string();
  write_and_report(run.abstraction, run.drawings.front(), a, record, timings);
  print_timings(a, timings);
  return 0;
}

int run_draw(const std::string& abstraction_path, const DrawArgs& a) {
  check_outputs(a);
  inkmat::StageTimings timings;
  inkmat::StageTimer timer(&timings);
  const std::optional<inkmat::DrawSettings> settings = read_settings(a);
  const inkmat::Abstraction abstraction = inkmat::load_abstraction(abstraction_path);
  const inkmat::InkStyle style = effective_style(nlohmann::json::object(), "", 1, a, settings ? &*settings : nullptr);
  inkmat::JobEstimate job;
  inkmat::add_drawing_estimate(job, abstraction.inputs.view_width, abstraction.inputs.view_height, style);
  enforce_job(job, abstraction.inputs.view_width, abstraction.inputs.view_height, style, a, abstraction_path);
  timer.lap("abstraction: load");
  inkmat::StderrProgress progress(a.quiet ? inkmat::StderrProgress::Mode::quiet : inkmat::StderrProgress::Mode::automatic);
  const std::vector<inkmat::PipelineDrawing> drawn =
      inkmat::draw_styles(abstraction, {style}, &timings, !a.debug_dir.empty(), &progress);
  nlohmann::json record;
  record["command"] = "draw";
  record["abstraction"] = fs::absolute(abstraction_path).string();
  write_and_report(abstraction, drawn.front(), a, record, timings);
  print_timings(a, timings);
  return 0;
}

}  // namespace inkmat_cli
