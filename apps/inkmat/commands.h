#pragma once
// The subcommands of the inkmat command line, each a thin layer over the library.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <inkmat/scene/scene.h>

namespace inkmat_cli {

constexpr int kInputErrorExit = 2;

struct SceneArgs {
  std::string scene_path;
  bool use_default = false;
  bool quiet = false;
  bool timings = false;
  int supersample = 0;
};
void add_scene_args(CLI::App& cmd, SceneArgs& a, bool with_flags = true);
/// The scene file, or the built-in default with --default (exactly one of them).
inkmat::Scene load_scene_args(const SceneArgs& a);

struct DrawArgs {
  std::string svg, png, pdf, marks, settings, resolution, debug_dir;
  std::optional<std::uint64_t> seed;
  double dpi = 0;
  bool quiet = false, timings = false;
};
void add_draw_args(CLI::App& cmd, DrawArgs& a, bool with_resolution);

int run_render(const SceneArgs& scene, const DrawArgs& args);
int run_draw(const std::string& abstraction_path, const DrawArgs& args);

struct EvalArgs {
  int size = 1024;
  int stipples = 25000;
  std::uint64_t seed = 7;
  std::string json;  // write the figures as JSON too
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

}  // namespace inkmat_cli
