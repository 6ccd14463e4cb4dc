// `inkmat materials`: the built-in material library (material/presets.h), listed, or one
// material's maps written out (commands.h).
#include "commands.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/material/presets.h>
#include <inkmat/scene/scene.h>

namespace inkmat_cli {

namespace {

/// The preset as a scene's material: every map generated, every value checked.
inkmat::Material load_preset(const std::string& name) {
  const nlohmann::json scene = {{"camera", nlohmann::json::object()},
                                {"object", {{"sphere", nlohmann::json::object()}}},
                                {"material", {{"preset", name}}},
                                {"lights", {{{"type", "directional"}, {"to_light", {0, 0, 1}}}}}};
  return inkmat::load_scene_json(scene.dump(), "<material " + name + ">", "").material;
}

std::string map_summary(const nlohmann::json& material, const char* key) {
  if (!material.contains(key)) return "-";
  const nlohmann::json& m = material.at(key);
  if (m.is_string()) return m.get<std::string>();
  return m.value("procedural", std::string("?")) + " " + std::to_string(m.value("size", 512));
}

}  // namespace

int run_materials(const MaterialsArgs& a) {
  if (a.show.empty() && a.tsv) {
    std::printf("name\tclass\tbrdf\tnormal_map\tdiffuse_map\tdescription\n");
    for (const inkmat::MaterialPreset& p : inkmat::material_presets())
      std::printf("%s\t%s\t%s\t%s\t%s\t%s\n", p.name.c_str(), p.material_class.c_str(),
                  load_preset(p.name).brdf.summary().c_str(), map_summary(p.material, "normal_map").c_str(),
                  map_summary(p.material, "diffuse_map").c_str(), p.description.c_str());
    return 0;
  }
  if (a.show.empty()) {
    std::printf("%-18s %-10s %-54s %-12s %-12s %s\n", "name", "class", "brdf", "normal map", "diffuse map", "description");
    for (const inkmat::MaterialPreset& p : inkmat::material_presets()) {
      const inkmat::Material m = load_preset(p.name);
      std::printf("%-18s %-10s %-54s %-12s %-12s %s\n", p.name.c_str(), p.material_class.c_str(), m.brdf.summary().c_str(),
                  map_summary(p.material, "normal_map").c_str(), map_summary(p.material, "diffuse_map").c_str(),
                  p.description.c_str());
    }
    return 0;
  }
  if (!inkmat::find_material_preset(a.show)) {
    std::string msg = "unknown material \"" + a.show + "\"";
    const std::string near = inkmat::closest_match(a.show, inkmat::material_preset_names());
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    throw inkmat::InputError("", "materials show", msg + " (`inkmat materials` lists them)");
  }
  if (a.out.empty()) throw inkmat::InputError("", "--out", "expected an output folder for the material's maps");
  const inkmat::MaterialPreset& p = *inkmat::find_material_preset(a.show);
  const inkmat::Material m = load_preset(p.name);
  // All of the folder, or none of it (core/image_io.h).
  const std::filesystem::path dir(inkmat::stage_output_folder(a.out, "--out"));
  const std::filesystem::path shown_dir(a.out);
  std::vector<std::string> written;
  const std::string json_path = (dir / "material.json").string();
  const std::string text = nlohmann::json({{"name", p.name}, {"class", p.material_class}, {"description", p.description},
                                           {"material", p.material}})
                               .dump(2) +
                           "\n";
  inkmat::write_text_atomically(json_path, text);
  written.push_back("material.json");
  if (m.normal_map) {
    // Viewable: tangent-space normals as colours, (n + 1) / 2; the EXR keeps them exactly.
    inkmat::Image view(m.normal_map->width(), m.normal_map->height(), {"R", "G", "B"});
    for (std::size_t i = 0; i < view.data().size(); ++i) view.data()[i] = 0.5f * (m.normal_map->data()[i] + 1.0f);
    write_png(view, (dir / "normal_map.png").string());
    write_exr(*m.normal_map, (dir / "normal_map.exr").string());
    written.push_back("normal_map.png");
    written.push_back("normal_map.exr");
  }
  if (m.diffuse_map) {
    write_png(*m.diffuse_map, (dir / "diffuse_map.png").string(), {8, true});
    written.push_back("diffuse_map.png");
  }
  std::printf("%s (%s): %s\n", p.name.c_str(), p.material_class.c_str(), m.brdf.summary().c_str());
  for (const std::string& w : written) std::cerr << "wrote " << (shown_dir / w).string() << "\n";
  return 0;
}

}  // namespace inkmat_cli
