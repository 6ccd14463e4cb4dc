#pragma once
// Built-in materials, as data: each preset is the JSON of a scene's `material` section
// (SCENE.md), so a preset can do nothing that a scene file cannot, and a scene that says
// `"preset": NAME` may override any single field.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace inkmat {

struct MaterialPreset {
  std::string name;
  std::string material_class;  // the paper's Fig. 3 classes: stone, fabric, organic, synthetic, metal
  std::string description;
  nlohmann::json material;     // a `material` section, without "preset"
};

const std::vector<MaterialPreset>& material_presets();
/// nullptr when there is no preset of that name.
const MaterialPreset* find_material_preset(const std::string& name);
std::vector<std::string> material_preset_names();

}  // namespace inkmat
