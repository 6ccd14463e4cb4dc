#pragma once
// The subcommands of the inkmat command line, each a thin layer over the library.
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include <inkmat/ink/engine.h>
#include <inkmat/output/plot.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/scene/scene.h>

namespace inkmat_cli {

constexpr int kInputErrorExit = 2;

/// A number option's check: a finite number in [lo, hi]. CLI::Range lets NaN through (every
/// comparison with it is false).
inline CLI::Validator finite_range(double lo, double hi) {
  const std::string range = "[" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]";
  return CLI::Validator(
      [lo, hi, range](std::string& text) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || !std::isfinite(v) || v < lo || v > hi)
          return "expected a finite number in " + range + ", got '" + text + "'";
        return {};
      },
      "NUMBER in " + range);
}

/// An unsigned integer option's check: digits only ("-1" would wrap to 2^64 - 1).
inline CLI::Validator unsigned_digits() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (text.empty() || text.size() > 20 || text.find_first_not_of("0123456789") != std::string::npos)
          return "expected a non-negative whole number (digits only), got '" + text + "'";
        return {};
      },
      "UINT");
}
constexpr int kOutOfMemoryExit = 3;  // std::bad_alloc: the job is too large for this machine

struct SceneArgs {
  std::string scene_path;
  std::string resolution;  // --resolution: the view's size instead of the scene's
  bool use_default = false;
  bool quiet = false;
  bool timings = false;
  int supersample = 0;
};
void add_scene_args(CLI::App& cmd, SceneArgs& a, bool with_flags = true);
/// The scene file, or the built-in default with --default (exactly one of them), at
/// --resolution when given.
inkmat::Scene load_scene_args(const SceneArgs& a);
/// --resolution's W (the aspect ratio kept from width x height) or WxH, each 16 to 8192.
std::pair<int, int> parse_resolution(const std::string& text, int width, int height);

struct DrawArgs {
  std::string svg, png, pdf, marks, settings, resolution, debug_dir;
  std::string gcode, hpgl;  // plotter files (output/plot.h)
  bool gcode_per_layer = false, no_optimize = false;
  std::optional<std::uint64_t> seed;
  double dpi = 0;
  bool quiet = false, timings = false;
};
void add_draw_args(CLI::App& cmd, DrawArgs& a, bool with_resolution, bool with_debug_dir = true);

// The output side that render, draw and tone share (draw_commands.cpp).
/// Throws InputError, before any work, for an output that cannot be written: a wrong
/// extension, a missing folder, a folder where a file goes (or a file where --debug-dir goes).
void check_outputs(const DrawArgs& a);
/// An output file's checks before any work: its extension (lower case, with the dot), its
/// folder exists, it is not a folder. InputError naming the path and the flag otherwise.
void check_output(const std::string& path, const char* flag, const char* ext);
/// The --settings file, read and checked (ink/style.h: DrawSettings), or nothing.
std::optional<inkmat::DrawSettings> read_settings(const DrawArgs& a);
/// The style: the defaults, then `base_style` (a scene's, from `base_file`) or, when given, the
/// --settings file's `style`, then --style and --seed.
inkmat::InkStyle effective_style(const nlohmann::json& base_style, const std::string& base_file,
                                 std::uint64_t base_seed, const DrawArgs& a, const inkmat::DrawSettings* settings);
/// Refuses the command's job — `job` (the pipeline's or the drawing's) plus the --png raster —
/// when it is over the budget (core/budget.h) or the PNG is too large, before any work.
void enforce_job(inkmat::JobEstimate job, int width, int height, const inkmat::InkStyle& style, const DrawArgs& a,
                 const std::string& file);
/// Writes the SVG, the --png and --pdf, and beside the SVG NAME.settings.json: `settings` plus
/// the effective style, the drawing's size, the page and the statistics. Every file is written
/// atomically. Adds the ink stages' times and the writing's to `timings`; returns the paths.
/// `d` is in plotting order; `engine_order` is the plot report of the engine's own order
/// (output/plot.h), written beside the plotted one. Also the G-code and HPGL files.
struct WrittenDrawing {
  std::vector<std::string> paths;
  inkmat::PlotReport engine_order, plotted;
};
WrittenDrawing write_drawing_files(const inkmat::Drawing& d, const inkmat::InkStyle& style, const inkmat::InkStats& stats,
                                   const inkmat::PlotReport& engine_order, const DrawArgs& a, nlohmann::json settings,
                                   inkmat::StageTimings& timings);
/// The drawing's numbers on stdout (tone_only: only those a tone-only drawing has), the plot
/// report before and after optimisation, and, unless --quiet, the files written on stderr.
void report_drawing(const inkmat::InkStats& stats, const inkmat::InkStyle& style, const DrawArgs& a,
                    const WrittenDrawing& written, bool tone_only = false);
/// With --timings: each stage, the total and the peak memory on stderr.
void print_timings(const DrawArgs& a, const inkmat::StageTimings& timings);

int run_render(const SceneArgs& scene, const DrawArgs& args);
int run_draw(const std::string& abstraction_path, const DrawArgs& args);

/// `inkmat batch MANIFEST`: many jobs in one process, resumable, sharded (batch_command.cpp).
struct BatchArgs {
  std::string manifest, out, shard;
  bool list = false, quiet = false;
};
void add_batch_args(CLI::App& cmd, BatchArgs& a);
int run_batch(const BatchArgs& a);

/// `inkmat tone IMAGE`: the displayed lightness of any image drawn in stipples or lines
/// (tone_command.cpp).
struct ToneArgs {
  std::string image;
  int width_px = 0;  // 0: the image's own width (or the --settings file's width_px)
  bool quality = false;  // measure the drawing against the tone (ink/hatch_quality.h)
  DrawArgs draw;     // no --resolution, no --debug-dir
};
void add_tone_args(CLI::App& cmd, ToneArgs& a);
int run_tone(const ToneArgs& args);

struct EvalArgs {
  int size = 1024;
  int stipples = 25000;
  std::uint64_t seed = 7;
  std::string json;  // write the figures as JSON too
  bool highlights = false;   // the highlight series instead (issue 17, docs/BENCHMARKS.md)
  std::string figures;       // with highlights: write each case's picture here
};
int run_eval(const EvalArgs& args);

struct MaterialsArgs {
  std::string show;  // empty: list every material
  std::string out;
  bool tsv = false;  // the list as tab-separated fields
};
int run_materials(const MaterialsArgs& args);

struct GalleryArgs {
  std::string out;
  int resolution = 512;
  std::vector<std::string> materials;
  std::string envmaps;
  int concurrent = 2;
  bool quiet = false;
};
int run_gallery(const GalleryArgs& args);

struct SchemaArgs {
  std::string section;      // "style" or "analysis": print its table
  std::string update_docs;  // or rewrite the generated tables of this file
};
void add_schema_args(CLI::App& cmd, SchemaArgs& a);
int run_schema(const SchemaArgs& args);
/// (section, its markdown table) for every settings section with a field table.
std::vector<std::pair<std::string, std::string>> settings_tables_markdown();

}  // namespace inkmat_cli
