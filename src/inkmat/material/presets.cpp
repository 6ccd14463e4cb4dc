#include <inkmat/material/presets.h>

namespace inkmat {

namespace {

// The table. Where a MERL material fits, its Lafortune values are the one-lobe fits of Ngan,
// Durand & Matusik 2005 ("Experimental Analysis of BRDF Models"), typed in from the published
// table (../shared/data/brdf/ngan2005_merl_lafortune_1lobe.csv) and named in the description;
// the others are chosen by hand as described there.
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
  },
  {
    "name": "porous-stone",
    "class": "stone",
    "description": "matte grey stone, knobbly and mottled (hand-chosen: near-Lambert, a faint broad lobe)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.46, 0.44, 0.40],
               "lobes": [{"cxy": -1.0, "cz": 1.0, "n": 4, "rho_s": [0.03, 0.03, 0.03]}]},
      "normal_map": {"procedural": "bumps", "size": 512, "count": 900, "radius_px": 7, "amplitude": 14, "seed": 21},
      "diffuse_map": {"procedural": "fbm", "size": 512, "frequency": 12, "octaves": 5, "low": 0.75, "high": 1.0, "seed": 22},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "granite",
    "class": "stone",
    "description": "polished speckled granite (hand-chosen: a sharp weak lobe over a speckled diffuse)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.40, 0.38, 0.37],
               "lobes": [{"cxy": -1.0, "cz": 1.0, "n": 400, "rho_s": [0.06, 0.06, 0.06]}]},
      "normal_map": {"procedural": "fbm", "size": 512, "frequency": 32, "octaves": 3, "amplitude": 3, "seed": 31},
      "diffuse_map": {"procedural": "fbm", "size": 512, "frequency": 64, "octaves": 2, "gain": 0.7,
                      "low": [0.25, 0.24, 0.24], "high": [1.0, 0.97, 0.95], "seed": 32},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "sandstone",
    "class": "stone",
    "description": "warm, grainy sandstone (hand-chosen: Lambert, no lobe)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.58, 0.46, 0.33], "lobes": []},
      "normal_map": {"procedural": "fbm", "size": 512, "frequency": 48, "octaves": 3, "amplitude": 10, "seed": 41},
      "diffuse_map": {"procedural": "fbm", "size": 512, "frequency": 6, "octaves": 5, "low": 0.8, "high": 1.0, "seed": 42},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "oak",
    "class": "organic",
    "description": "light oak with open grain (MERL pickled-oak-260, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.151, 0.101, 0.0591],
               "lobes": [{"cxy": -0.595, "cz": 0.541, "n": 46.8, "rho_s": [0.151, 0.132, 0.0906]}]},
      "normal_map": {"procedural": "grain", "size": 512, "ridges": 24, "angle_deg": 90, "waviness": 0.8, "octaves": 2,
                     "amplitude": 8, "seed": 51},
      "diffuse_map": {"procedural": "grain", "size": 512, "ridges": 24, "angle_deg": 90, "waviness": 0.8, "octaves": 2,
                      "low": 0.6, "high": 1.0, "seed": 51},
      "uv_scale": [2.0, 1.0]
    }
  },
  {
    "name": "walnut",
    "class": "organic",
    "description": "dark walnut, satin finish (MERL special-walnut-224, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.0308, 0.0247, 0.0165],
               "lobes": [{"cxy": -0.629, "cz": 0.456, "n": 27.9, "rho_s": [0.323, 0.275, 0.184]}]},
      "normal_map": {"procedural": "grain", "size": 512, "ridges": 40, "angle_deg": 90, "waviness": 0.5, "octaves": 2,
                     "amplitude": 4, "seed": 61},
      "diffuse_map": {"procedural": "grain", "size": 512, "ridges": 40, "angle_deg": 90, "waviness": 0.5, "octaves": 2,
                      "low": 0.55, "high": 1.0, "seed": 61},
      "uv_scale": [2.0, 1.0]
    }
  },
  {
    "name": "leather",
    "class": "organic",
    "description": "brown pebbled leather (hand-chosen: a broad, weak sheen)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.30, 0.17, 0.09],
               "lobes": [{"cxy": -1.0, "cz": 1.0, "n": 15, "rho_s": [0.07, 0.06, 0.05]}]},
      "normal_map": {"procedural": "bumps", "size": 512, "count": 1400, "radius_px": 6, "amplitude": 6, "seed": 71},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "bark",
    "class": "organic",
    "description": "deeply furrowed tree bark (hand-chosen: matte)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.26, 0.21, 0.16], "lobes": []},
      "normal_map": {"procedural": "grain", "size": 512, "ridges": 14, "angle_deg": 90, "waviness": 1.6, "octaves": 4,
                     "amplitude": 30, "seed": 81},
      "diffuse_map": {"procedural": "grain", "size": 512, "ridges": 14, "angle_deg": 90, "waviness": 1.6, "octaves": 4,
                      "low": 0.45, "high": 1.0, "seed": 81},
      "uv_scale": [2.0, 1.0]
    }
  },
  {
    "name": "smooth-plastic",
    "class": "synthetic",
    "description": "smooth glossy grey plastic (MERL gray-plastic, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.106, 0.092, 0.0595],
               "lobes": [{"cxy": -0.579, "cz": 0.573, "n": 978, "rho_s": [0.347, 0.298, 0.185]}]},
      "normal_map": {"procedural": "flat", "size": 64},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "rough-rubber",
    "class": "synthetic",
    "description": "rough rubber (MERL pure-rubber, Ngan et al. 2005 one-lobe fit, with a grainy surface)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.294, 0.224, 0.132],
               "lobes": [{"cxy": -0.638, "cz": 0.432, "n": 29.9, "rho_s": [0.188, 0.15, 0.0995]}]},
      "normal_map": {"procedural": "fbm", "size": 512, "frequency": 40, "octaves": 3, "amplitude": 12, "seed": 101},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "polished-metal",
    "class": "metal",
    "description": "mirror-polished chrome (MERL chrome, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.0106, 0.00755, 0.00681],
               "lobes": [{"cxy": -0.577, "cz": 0.577, "n": 6630, "rho_s": [0.104, 0.0749, 0.0355]}]},
      "normal_map": {"procedural": "flat", "size": 64},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "sandblasted-metal",
    "class": "metal",
    "description": "sandblasted stainless steel (MERL ss440, Ngan et al. 2005 one-lobe fit, on a fine rough surface)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.0294, 0.0181, 0.0122],
               "lobes": [{"cxy": -0.577, "cz": 0.577, "n": 9040, "rho_s": [0.0747, 0.052, 0.052]}]},
      "normal_map": {"procedural": "fbm", "size": 512, "frequency": 96, "octaves": 2, "amplitude": 5, "seed": 121},
      "uv_scale": [4.0, 2.0]
    }
  },
  {
    "name": "burlap",
    "class": "fabric",
    "description": "coarse, irregular burlap weave (MERL beige-fabric, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.241, 0.141, 0.0842],
               "lobes": [{"cxy": -0.707, "cz": 5.09e-8, "n": 2.29, "rho_s": [0.1, 0.0653, 0.0371]}]},
      "normal_map": {"procedural": "weave", "size": 512, "threads": 12, "gap": 0.4, "irregularity": 0.9, "fuzz": 0.2,
                     "amplitude": 6, "seed": 131},
      "diffuse_map": {"procedural": "weave", "size": 512, "threads": 12, "gap": 0.4, "irregularity": 0.9, "fuzz": 0.2,
                      "low": 0.35, "high": 1.0, "seed": 131},
      "uv_scale": [2.0, 1.0]
    }
  },
  {
    "name": "woven-cloth",
    "class": "fabric",
    "description": "fine, regular red woven cloth (MERL red-fabric, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.189, 0.02, 0.00395],
               "lobes": [{"cxy": -0.669, "cz": 0.326, "n": 4.48, "rho_s": [0.0888, 0.019, 0.00901]}]},
      "normal_map": {"procedural": "weave", "size": 512, "threads": 48, "gap": 0.3, "irregularity": 0.1, "fuzz": 0.05,
                     "amplitude": 4, "seed": 141},
      "diffuse_map": {"procedural": "weave", "size": 512, "threads": 48, "gap": 0.3, "irregularity": 0.1, "fuzz": 0.05,
                      "low": 0.6, "high": 1.0, "seed": 141},
      "uv_scale": [2.0, 1.0]
    }
  },
  {
    "name": "brushed-metal",
    "class": "metal",
    "description": "brushed aluminium, fine parallel scratches (MERL aluminium, Ngan et al. 2005 one-lobe fit)",
    "material": {
      "brdf": {"model": "lafortune", "form": "ngan", "rho_d": [0.0335, 0.0287, 0.024],
               "lobes": [{"cxy": -0.577, "cz": 0.577, "n": 7510, "rho_s": [0.0759, 0.0576, 0.0281]}]},
      "normal_map": {"procedural": "scratches", "size": 512, "density": 400, "angle_deg": 0, "amplitude": 2, "seed": 151},
      "uv_scale": [2.0, 1.0]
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
