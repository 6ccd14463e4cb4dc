#include <inkmat/material/presets.h>

namespace inkmat {

namespace {

// The table. Lafortune values chosen by hand where no MERL fit is cited; see
// docs/MATERIALS.md (issue 5 extends this table to the full set of the paper's classes).
const char* const kPresetTable = R"json([
  {
    "name": "glossy-bumps",
    "class": "synthetic",
    "description": "glossy grey plastic with soft random bumps (the default scene's material)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.45, 0.45, 0.47],
               "lobes": [{"cxy": -1.0, "cz": 1.0, "n": 180, "rho_s": [0.12, 0.12, 0.12]}]},
      "normal_map": {"procedural": "fbm", "size": 512, "frequency": 8, "octaves": 4, "gain": 0.5,
                     "amplitude": 24, "seed": 7},
      "normal_strength": 1.0,
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "lambert-white",
    "class": "synthetic",
    "description": "ideal diffuse white (rho_d = 0.8), no lobe, no normal map",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": 0.8, "lobes": []}
    }
  }
])json";

std::vector<MaterialPreset> parse_table() {
  std::vector<MaterialPreset> out;
  for (const auto& entry : nlohmann::json::parse(kPresetTable)) {
    out.push_back({entry.at("name").get<std::string>(), entry.at("class").get<std::string>(),
                   entry.at("description").get<std::string>(), entry.at("material")});
  }
  return out;
}

}  // namespace

const std::vector<MaterialPreset>& material_presets() {
  static const std::vector<MaterialPreset> presets = parse_table();
  return presets;
}

const MaterialPreset* find_material_preset(const std::string& name) {
  for (const auto& p : material_presets())
    if (p.name == name) return &p;
  return nullptr;
}

std::vector<std::string> material_preset_names() {
  std::vector<std::string> names;
  for (const auto& p : material_presets()) names.push_back(p.name);
  return names;
}

}  // namespace inkmat
