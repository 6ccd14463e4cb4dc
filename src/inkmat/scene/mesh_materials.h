#pragma once
// A model file's materials mapped onto the paper's inputs (§3.1: a Lafortune BRDF, a normal
// map, a diffuse map), as the scene's `material` JSON, so that every value passes the same
// checks as one a user typed, and a scene's `materials` entry merges over it key by key.
// docs/SCENE.md ("Materials from the model file") gives the formulas:
//
//   Phong (OBJ's MTL, FBX, Collada, 3DS): rho_d = Kd; one Ngan-form lobe about the mirror
//     direction (cxy = -1, cz = 1) with rho_s = Ks and n = Ns (the Phong exponent), when Ks > 0.
//   glTF 2.0 metallic-roughness: rho_d = baseColor (1 - metallic), rho_s = mix(0.04, baseColor,
//     metallic); alpha = roughness^2, the Blinn-Phong exponent 2 / alpha^2 - 2 (Walter et al.
//     2007), divided by 4 for a lobe about the mirror direction (the half vector turns half as
//     far), plus 1: n = 1 + (2 / alpha^2 - 2) / 4, at most 10^4. Roughness 1 gives the cosine
//     lobe (n = 1); a flatter one (n -> 0) would read as sharp in §4.2's band measure.
//   Either: where rho_d + rho_s exceeds 1 in a channel, both are divided by their sum.
//   Maps: the colour texture -> diffuse_map; a normal texture -> normal_map (glTF's scale ->
//     normal_strength); a height (bump) texture -> normal_map {"height_map": ..., "amplitude":
//     2 x the MTL's -bm}.
#include <string>

#include <nlohmann/json.hpp>

#include <inkmat/scene/mesh.h>

namespace inkmat {

/// The lobe exponent for a glTF roughness in [0, 1]; strictly decreasing in roughness.
double lobe_exponent_from_roughness(double roughness);

/// The scene `material` object for one of the file's materials. Embedded textures ("*N") are
/// named "MODEL#N" with MODEL the model's path: the scene reader decodes them from the mesh.
nlohmann::json material_json_from_file(const MeshMaterial& m, const std::string& model_path);

}  // namespace inkmat
