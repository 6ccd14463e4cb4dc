#pragma once
// inkmat — pen-and-ink drawings of physically described materials. The public C++ API.
//
// This is the one installed header. Everything else under src/inkmat/ is internal: it is not
// installed and may change in any release. This API follows semantic versioning from 1.0;
// within 0.x a minor release may change it, and says so in its notes.
//
// The pipeline of the paper (docs/ARCHITECTURE.md), one call per stage:
//
//   Scene::from_file / from_json / from_spec / default_scene      the object, material, lights, view
//     -> render(scene)                -> GBuffer       the maps of paper §4.1, float images
//     -> analyze(gbuffer)             -> Abstraction   tone, gloss and texture (§4)
//     -> draw(abstraction, style)     -> Drawing       strokes and dots (§5), written as SVG, PDF, PNG
//
// Every failure the input causes (a malformed scene, a missing file, a job over the memory
// budget) throws an inkmat::api::Error carrying the file, the place in it (a JSON path such as
// `material.brdf.lobes[0].n`, or "line 12") and what was expected: the message the CLI prints
// before it exits with code 2. Any other exception is a bug of ours.
//
// Objects are values that share their immutable contents (copies are cheap); every function
// may be called from several threads at once on different objects. Long calls use every core.
//
//   namespace im = inkmat::api;
//   const im::Scene scene = im::Scene::from_json(R"({"camera": {}, "object": {"sphere": {}},
//       "material": {"preset": "brushed-metal"}, "lights": [{"type": "environment", "builtin": "sky"}]})");
//   const im::Drawing drawing = im::draw(im::analyze(im::render(scene)), R"({"marks": "hatch"})");
//   drawing.write_svg("metal.svg");
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(_WIN32)
#define INKMAT_API
#else
#define INKMAT_API __attribute__((visibility("default")))
#endif

namespace inkmat::api {

/// The library's version, "MAJOR.MINOR.PATCH" (the CLI's `inkmat --version`).
INKMAT_API std::string version();

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/// A failure caused by the input. what() is the CLI's message: "FILE: PATH: MESSAGE".
class INKMAT_API Error : public std::runtime_error {
 public:
  Error(std::string file, std::string json_path, std::string message);
  /// The file at fault ("" where there is none: a string scene without a name, the budget).
  const std::string& file() const noexcept { return file_; }
  /// The place inside it: a JSON path ("camera.resolution[0]"), "line N" of an OBJ, or "".
  const std::string& json_path() const noexcept { return json_path_; }
  /// What was expected, in words.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_, json_path_, message_;
};

/// The input is wrong: malformed, out of range, missing, unreadable.
class INKMAT_API InputError : public Error {
 public:
  using Error::Error;
};

/// The job would need more memory than its budget (set_memory_budget): nothing was started.
class INKMAT_API BudgetError : public Error {
 public:
  using Error::Error;
};

/// The most memory one job (a render, an analysis, a drawing) may take, in bytes; a job
/// estimated to need more throws BudgetError before it starts. Default 4 GiB (the CLI's
/// --max-memory). Process-wide.
INKMAT_API void set_memory_budget(std::uint64_t bytes);

// ---------------------------------------------------------------------------------------------
// Images
// ---------------------------------------------------------------------------------------------

/// A float image: width x height pixels of channels() floats, rows from the top, stored by
/// plane: channel c of pixel (x, y) is data()[(c * height + y) * width + x]. It shares its
/// pixels with the object it came from (no copy is made); data() stays valid while any copy
/// of the Image lives.
class INKMAT_API Image {
 public:
  Image() = default;
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  int channels() const noexcept { return static_cast<int>(channel_names_.size()); }
  /// "Y" for a single channel, "X","Y","Z" for normals, "U","V", "R","G","B".
  const std::vector<std::string>& channel_names() const noexcept { return channel_names_; }
  const float* data() const noexcept { return data_; }
  float at(int x, int y, int channel = 0) const;
  bool empty() const noexcept { return data_ == nullptr; }
  /// Writes the image as OpenEXR (32-bit float, exact) or PNG (8-bit, clamped to [0,1]), by
  /// the path's extension; the file appears whole or not at all.
  void write(const std::string& path) const;

 private:
  friend struct Access;
  std::shared_ptr<const void> owner_;
  const float* data_ = nullptr;
  int width_ = 0, height_ = 0;
  std::vector<std::string> channel_names_;
};

// ---------------------------------------------------------------------------------------------
// Scenes (docs/SCENE.md is the full format)
// ---------------------------------------------------------------------------------------------

/// One Lafortune lobe in Ngan et al.'s form: (cxy, cxy, cz), exponent n, albedo rho_s.
struct LobeSpec {
  double cxy = -1, cz = 1, n = 20, rho_s = 0.1;
};

/// A material: a built-in preset (`inkmat materials` lists them), with what is given here over
/// it; with preset "", rho_d and lobes give the whole BRDF.
struct MaterialSpec {
  std::string preset = "smooth-plastic";
  std::optional<std::array<double, 3>> rho_d;  // diffuse albedo, RGB
  std::vector<LobeSpec> lobes;                 // replaces the preset's lobes when not empty
  std::string normal_map;                      // an image file ("" = the preset's, or flat)
  std::string diffuse_map;                     // an image file ("" = the preset's, or none)
};

struct CameraSpec {
  std::array<double, 3> eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  bool perspective = false;
  double fov_deg = 30;  // perspective: vertical field of view
  double extent = 2.4;  // orthographic: visible height in scene units
  int width = 512, height = 512;
  bool frame = false;   // move the eye (or set the extent) so that the object fills the view
};

struct LightSpec {
  enum class Type { sky, studio, environment_file, directional, point };
  Type type = Type::sky;
  std::string file;                      // environment_file: a .hdr or .exr probe (lat-long)
  std::array<double, 3> direction{0, 0, 1};  // directional: towards the light
  std::array<double, 3> position{0, 0, 5};   // point
  double intensity = 1;                  // radiance scale, irradiance or intensity
};

/// A scene as structs: the same scene as the JSON these fields stand for (so it is checked by
/// the same rules, and its errors name the JSON paths of that document).
struct SceneSpec {
  CameraSpec camera;
  std::string mesh;  // a model file (OBJ, glTF, PLY, STL, FBX, ...); "" = the unit sphere
  MaterialSpec material;
  std::vector<LightSpec> lights{LightSpec{}};
  std::string style_json;  // the `style` section as JSON ("" = the defaults)
  std::uint64_t seed = 1;
};

class INKMAT_API Scene {
 public:
  /// A scene file; the files it names are resolved against its folder.
  static Scene from_file(const std::string& path);
  /// A scene as JSON text; files it names are resolved against base_dir ("" = the current
  /// folder). `name` stands for the file in error messages.
  static Scene from_json(const std::string& json, const std::string& base_dir = "", const std::string& name = "<string>");
  static Scene from_spec(const SceneSpec& spec);
  /// The built-in default scene (`inkmat default-scene` prints it).
  static Scene default_scene();

  int width() const;
  int height() const;
  /// The same scene at another resolution (1..8192 a side; InputError otherwise).
  Scene with_resolution(int width, int height) const;
  /// The materials of the object: 1, or a model file's parts.
  int part_count() const;
  std::string part_name(int k) const;
  /// The scene's `style` section, as JSON (draw() starts from it for this scene's abstraction).
  std::string style_json() const;

 private:
  friend struct Access;
  std::shared_ptr<const void> impl_;
};

// ---------------------------------------------------------------------------------------------
// The stages
// ---------------------------------------------------------------------------------------------

/// Stage 2 (paper §4.1): the G-buffer and the maps, each a float Image.
class INKMAT_API GBuffer {
 public:
  int width() const;
  int height() const;
  /// The one exposure every tone map shares.
  double exposure() const;
  /// "mask", "depth", "uv", "normal_geometric", "normal_shading", "tone", "specular_textured",
  /// "specular_untextured", "photoreal", "material_id": the file names of `inkmat gbuffer`.
  std::vector<std::string> names() const;
  /// One map by name (InputError for an unknown one).
  Image map(const std::string& name) const;
  /// NAME.exr and NAME.png of every map into `folder`, as `inkmat gbuffer --out` writes them.
  void write(const std::string& folder) const;
  /// The scene it was rendered from.
  Scene scene() const;

 private:
  friend struct Access;
  std::shared_ptr<const void> impl_;
};

struct RenderOptions {
  /// k x k photoreal samples per pixel; 0 = the scene's setting. The other maps take one.
  int supersample = 0;
};

INKMAT_API GBuffer render(const Scene& scene, const RenderOptions& options = {});

/// Stage 3 (paper §4): the material abstraction. Its scalar parameters are those of the first
/// material (part 0); a model file's other parts are in to_json()'s "further_materials".
class INKMAT_API Abstraction {
 public:
  double exposure() const;
  double specular_contrast() const;   // §4.2
  double specular_sharpness() const;  // §4.2, the SH band that holds the energy
  /// §4.3, in material-texture pixels; empty for a flat normal map.
  std::optional<double> roughness_px() const;
  std::vector<double> dominant_orientations_rad() const;  // §4.3
  /// §4.3 feature lines, each a polyline of (x, y) material-texture pixels.
  std::vector<std::vector<std::array<double, 2>>> feature_lines() const;
  int part_count() const;
  /// Every parameter, as `inkmat analyze` writes abstraction.json (images by file name).
  std::string to_json() const;
  /// "tone", "specular_textured", "specular_untextured", "intensity", "mask", "normal", "uv"
  /// (and "material_id" for several materials).
  std::vector<std::string> names() const;
  Image map(const std::string& name) const;
  /// abstraction.json and its EXR maps into `folder` (what `inkmat draw` reads).
  void save(const std::string& folder) const;
  /// What save() (or `inkmat analyze`) wrote: the folder or its abstraction.json.
  static Abstraction load(const std::string& path);

 private:
  friend struct Access;
  std::shared_ptr<const void> impl_;
};

INKMAT_API Abstraction analyze(const GBuffer& gbuffer);

/// Stage 4 (paper §5): the drawing, in the pixel coordinates of the view ((0,0) the top-left
/// corner, x right, y down), in plotting order.
class INKMAT_API Drawing {
 public:
  struct Layer {
    std::string id;  // "contour", "texture", "tone", "highlight"
    std::vector<std::vector<std::array<double, 2>>> strokes;  // polylines of the pen's width
    std::vector<std::array<double, 2>> dots;                  // round marks of the pen's width
  };
  int width() const;
  int height() const;
  /// The pen's width in drawing pixels.
  double pen_width_px() const;
  const std::vector<Layer>& layers() const;
  /// The engine's report (marks placed and drawn, plot time ...) as JSON, as `inkmat render`
  /// writes it beside the SVG.
  std::string stats_json() const;
  /// The style it was drawn with, every key, as JSON.
  std::string style_json() const;
  std::string svg() const;
  /// Each file appears whole or not at all.
  void write_svg(const std::string& path) const;
  void write_pdf(const std::string& path) const;
  /// dpi 0: one pixel per drawing pixel.
  void write_png(const std::string& path, double dpi = 0) const;

 private:
  friend struct Access;
  std::shared_ptr<const void> impl_;
};

/// Draws the abstraction with a style: `style_json` (the scene file's `style` section, e.g.
/// {"marks": "hatch"}) merged over the style of the abstraction's scene (the defaults for one
/// loaded from disk). `seed` replaces the style's seed.
INKMAT_API Drawing draw(const Abstraction& abstraction, const std::string& style_json = "",
                        std::optional<std::uint64_t> seed = std::nullopt);

/// The built-in materials' names, in `inkmat materials` order.
INKMAT_API std::vector<std::string> material_names();

/// Where this installation's helper files are (PREFIX/libexec/inkmat: the image codec module and
/// the model reader program). Programs built with find_package(inkmat) or pkg-config have it
/// set before main() (below); one that copies the helpers elsewhere says where.
INKMAT_API void set_helper_folder(const std::string& folder);

}  // namespace inkmat::api

#ifdef INKMAT_HELPER_DIR  // defined by find_package(inkmat) and `pkg-config --cflags inkmat`
namespace inkmat::api::detail {
inline const bool helper_folder_set = (set_helper_folder(INKMAT_HELPER_DIR), true);
}  // namespace inkmat::api::detail
#endif
