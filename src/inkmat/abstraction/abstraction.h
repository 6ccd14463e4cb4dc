#pragma once
// Stage 3 of the pipeline — the material abstraction (paper §3.2 and §4; the middle column of
// its Fig. 4): the tone, gloss and texture parameters that drive any pen-and-ink engine. This
// header is the stage's output type, all that the ink engine reads; abstraction/analyze.h
// computes it from a Scene and its GBuffer.
//
//   Abstraction —
//     tone     (§4.1) tone map and textured / untextured specular maps, one shared exposure
//     gloss    (§4.2) specular contrast; specular sharpness by SH convolution (measures.h; gloss.h computes)
//     texture  (§4.3) roughness, dominant orientations, feature lines (measures.h; texture.h computes),
//              all measured on the flat material sample, in material-texture pixels
//     view     mask, geometric normals and uv of the view, which the ink engine needs besides
//     inputs   what it was computed from: material, map sources and sizes, every parameter
//     parts    a view of several materials (a model file's): gloss, texture and inputs per
//              material, and which material each pixel shows
//
// An Abstraction is a saved artefact: save_abstraction writes DIR/abstraction.json plus float
// EXR images, load_abstraction reads them back exactly (load(save(a)) == a), so another engine
// can be driven from it without the scene.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <inkmat/abstraction/measures.h>
#include <inkmat/core/image.h>
#include <inkmat/core/polyline.h>
#include <inkmat/scene/analysis_settings.h>

namespace inkmat {

// AnalysisParameters, every parameter of the stage: scene/analysis_settings.h (the scene's
// `analysis` section is read into it at load).

/// Where the abstraction came from.
struct AbstractionInputs {
  std::string scene_file;        // "" for the built-in default scene
  std::string material_preset;   // "" when the scene gives the material in full
  std::string brdf_summary;      // LafortuneBrdf::summary()
  nlohmann::json brdf;           // the Lafortune parameters (form, rho_d, lobes)
  std::string normal_map_source;  // file, "procedural:<kind>" or "" (flat)
  int normal_map_width = 0, normal_map_height = 0;
  double normal_strength = 1;
  std::string diffuse_map_source;  // "" without a diffuse map
  int diffuse_map_width = 0, diffuse_map_height = 0;
  double diffuse_map_mean_luminance = 1;
  double uv_scale_u = 1, uv_scale_v = 1;
  int view_width = 0, view_height = 0;
  bool operator==(const AbstractionInputs&) const = default;
};

/// What the abstraction measures of one material (§4.2 gloss, §4.3 texture): everything but the
/// view. A view of several materials (a model file's parts) has one per part.
struct MaterialAbstraction {
  std::string name;  // the model file's name for the material ("" for the scene's own)
  AbstractionInputs inputs;

  // Gloss (§4.2).
  SpecularContrast contrast;
  SpecularSharpness sharpness;

  // Texture (§4.3), in material-texture pixels.
  Roughness roughness;
  std::string intensity_source;  // "diffuse map", "height from normal map" or "none"
  Image intensity;               // the material's intensity image (orientations, feature lines)
  Orientations orientations;
  std::vector<Polyline> feature_lines;

  bool operator==(const MaterialAbstraction&) const = default;
};

/// The abstraction of a view: its first (often only) material's measures, as the base, and the
/// view's maps. Part k > 0 of a view of several materials is further_materials[k - 1], drawn
/// where material_id is k.
struct Abstraction : MaterialAbstraction {
  AnalysisParameters parameters;

  // Tone (§4.1): view-sized, exposed with the one exposure of the G-buffer.
  double exposure = 1;
  Image tone, specular_textured, specular_untextured;

  // The view, for the ink engine (camera space normals: x right, y up, z towards the camera).
  Image mask, normal, uv;

  // Several materials: the part of each pixel (0 .. further_materials.size()), and the measures
  // of parts 1 and up. Both empty for one material.
  Image material_id;
  std::vector<MaterialAbstraction> further_materials;

  std::size_t part_count() const { return 1 + further_materials.size(); }
  const MaterialAbstraction& part(std::size_t k) const { return k == 0 ? *this : further_materials.at(k - 1); }

  bool operator==(const Abstraction&) const = default;
};

/// Part k of a view alone, as an abstraction of one material: its measures, and the view's
/// maps with the mask held to the part's pixels. What the ink engine draws part by part.
Abstraction part_view(const Abstraction& a, std::size_t k);

/// Writes DIR/abstraction.json and the images as 32-bit float EXR (tone, specular_textured,
/// specular_untextured, intensity, mask, normal, uv; with several materials also material_id
/// and intensity_K for part K's). Creates DIR; every file is atomic.
void save_abstraction(const Abstraction& a, const std::string& dir);
/// Reads what save_abstraction wrote; `path` is the JSON file or its folder. Any missing or
/// malformed part throws InputError naming the file and the field.
Abstraction load_abstraction(const std::string& path);

/// The JSON document of save_abstraction (images referenced by file name).
nlohmann::json abstraction_to_json(const Abstraction& a);

}  // namespace inkmat
