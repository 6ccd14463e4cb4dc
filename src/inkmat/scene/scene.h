#pragma once
// Stage 1 of the pipeline — the Scene: everything the paper takes as input (§3.1).
//
//   input:  a JSON scene file (docs/SCENE.md) and the image/mesh files it names
//   output: Scene {camera, object, material (one per part of a model file), lights, render and
//           analysis settings, style, seed}
//
// A Scene is fully loaded and validated: every file it names is read, every value is checked,
// so later stages never see bad input. Camera space: x right, y up, z towards the camera.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/core/image.h>
#include <inkmat/material/lafortune.h>
#include <inkmat/scene/analysis_settings.h>
#include <inkmat/scene/environment.h>
#include <inkmat/scene/geometry.h>
#include <inkmat/scene/mesh.h>

namespace inkmat {

struct Camera {
  enum class Projection { orthographic, perspective };
  Projection projection = Projection::orthographic;
  double extent = 2.4;   // orthographic: visible height in scene units
  double fov_deg = 30;   // perspective: vertical field of view
  Vec3 eye{0, 0, 5};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  int width = 512, height = 512;

  /// Camera basis (right, up, back = towards the camera), orthonormal.
  Vec3 right() const;
  Vec3 true_up() const;
  Vec3 back() const;
  /// World → camera-space direction (x right, y up, z towards the camera).
  Vec3 to_camera(const Vec3& world_dir) const;
  /// The primary ray through image position (px, py) in pixels (0,0 = top-left corner).
  Ray ray(double px, double py) const;

  /// The same with the basis computed once (the renderer's per-pixel path).
  struct Rays {
    Vec3 eye, right, up, back;
    double aspect = 1, half_extent = 1, tan_half_fov = 1;
    int width = 1, height = 1;
    bool orthographic = true;
    Ray ray(double px, double py) const;
    Vec3 to_camera(const Vec3& d) const { return {dot(d, right), dot(d, up), dot(d, back)}; }
  };
  Rays rays() const;
};

struct MeshObject {
  std::string path;
  std::shared_ptr<const TriangleMesh> mesh;
};

struct Object {
  std::variant<Sphere, MeshObject> shape = Sphere{};
};

struct Material {
  std::string name;              // the model file's name for it ("" for the scene's own)
  std::string preset;            // name of the built-in preset it started from, or ""
  LafortuneBrdf brdf;
  /// Tangent-space unit normals (procedural.h layout, OpenGL convention, strength applied).
  std::optional<Image> normal_map;
  std::string normal_map_source;   // file path or "procedural:<kind>"
  std::string normal_map_convention = "opengl";
  double normal_strength = 1;
  /// Linear RGB in [0,1]; multiplies rho_d (SCENE.md).
  std::optional<Image> diffuse_map;
  std::string diffuse_map_source;
  double uv_scale_u = 1, uv_scale_v = 1;  // texture repeats per unit of u and of v
};

struct DirectionalLight {
  Vec3 to_light{0, 0, 1};   // unit, world space
  Vec3 irradiance{1, 1, 1};  // W/m^2 per channel on a surface facing the light
};
struct PointLight {
  Vec3 position{0, 0, 5};
  Vec3 intensity{1, 1, 1};  // W/sr per channel
};
struct EnvironmentLight {
  std::string source;  // file path, "builtin:sky" or "builtin:studio"
  std::shared_ptr<const EnvironmentMap> map;
};
using Light = std::variant<DirectionalLight, PointLight, EnvironmentLight>;

struct RenderSettings {
  std::optional<double> exposure;  // radiance → tone scale; empty = automatic (ARCHITECTURE)
  int supersample = 1;             // k: k x k stratified samples per pixel for the photoreal image
};

struct Scene {
  std::string file;       // the scene file ("" for the built-in default)
  std::string base_dir;   // paths are relative to this
  Camera camera;
  Object object;
  /// The object's material; for a model file with several (and no scene `material` covering
  /// them all), its first part's.
  Material material;
  /// That model's further parts, 1 .. N-1. Part k is drawn where the mesh's triangle_materials
  /// is k (the scene reader makes it so); a sphere, a built-in mesh or one material: empty.
  std::vector<Material> further_parts;
  std::size_t part_count() const { return 1 + further_parts.size(); }
  const Material& part(std::size_t k) const { return k == 0 ? material : further_parts.at(k - 1); }
  std::vector<Light> lights;
  RenderSettings render;
  AnalysisParameters analysis;  // the `analysis` section over the defaults (analysis_settings.h)
  nlohmann::json style = nlohmann::json::object();  // validated by the ink engine
  std::uint64_t seed = 1;
};

/// Reads and validates a scene file. Throws InputError naming the file, JSON path and what
/// was expected; never returns a partly valid scene.
Scene load_scene(const std::string& path);
/// The same from JSON text; `file_label` is used in messages, `base_dir` resolves paths.
Scene load_scene_json(const std::string& text, const std::string& file_label, const std::string& base_dir);

/// The built-in default scene: a sphere with the built-in glossy, bumpy material under the
/// built-in sky-and-sun environment. Needs no file outside the repository.
Scene default_scene();
/// Its JSON text (what `default_scene()` parses), for users to start from.
std::string default_scene_json();

}  // namespace inkmat
