#include <inkmat/scene/mesh_materials.h>

#include <algorithm>
#include <cmath>

namespace inkmat {

namespace {

constexpr double kMinExponent = 1, kMaxExponent = 1e4;

nlohmann::json colour(const Vec3& c) { return nlohmann::json::array({c.x, c.y, c.z}); }

Vec3 clamp01(const Vec3& c) {
  const auto f = [](double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; };
  return {f(c.x), f(c.y), f(c.z)};
}

/// A texture reference as the scene reader takes it.
std::string texture_name(const std::string& reference, const std::string& model_path) {
  return reference[0] == '*' ? model_path + "#" + reference.substr(1) : reference;
}

}  // namespace

double lobe_exponent_from_roughness(double roughness) {
  const double r = std::clamp(std::isfinite(roughness) ? roughness : 1.0, 0.0, 1.0);
  const double alpha = std::max(r * r, 1e-4);
  const double blinn = 2 / (alpha * alpha) - 2;
  return std::min(1 + blinn / 4, kMaxExponent);
}

nlohmann::json material_json_from_file(const MeshMaterial& m, const std::string& model_path) {
  Vec3 rho_d, rho_s;
  double n = kMinExponent;
  if (m.model == MeshMaterial::Model::metallic_roughness) {
    const Vec3 base = clamp01(m.base_color);
    const double metallic = std::clamp(std::isfinite(m.metallic) ? m.metallic : 1.0, 0.0, 1.0);
    rho_d = base * (1 - metallic);
    rho_s = Vec3{0.04, 0.04, 0.04} * (1 - metallic) + base * metallic;
    n = lobe_exponent_from_roughness(m.roughness);
  } else {
    rho_d = clamp01(m.diffuse);
    rho_s = clamp01(m.specular);
    n = std::clamp(std::isfinite(m.shininess) ? m.shininess : 0.0, kMinExponent, kMaxExponent);
  }
  // Energy: what is reflected is at most what arrives, channel by channel.
  const auto share = [](double d, double s) { return d + s > 1 ? 1 / (d + s) : 1.0; };
  const Vec3 keep{share(rho_d.x, rho_s.x), share(rho_d.y, rho_s.y), share(rho_d.z, rho_s.z)};
  rho_d = mul(rho_d, keep);
  rho_s = mul(rho_s, keep);
  nlohmann::json brdf = {{"model", "lafortune"}, {"form", "ngan"}, {"rho_d", colour(rho_d)}};
  brdf["lobes"] = nlohmann::json::array();
  if (std::max({rho_s.x, rho_s.y, rho_s.z}) > 0)
    brdf["lobes"].push_back({{"cxy", -1}, {"cz", 1}, {"n", n}, {"rho_s", colour(rho_s)}});
  nlohmann::json material = {{"brdf", brdf}};
  if (!m.diffuse_texture.empty()) material["diffuse_map"] = texture_name(m.diffuse_texture, model_path);
  if (!m.normal_texture.empty()) {
    material["normal_map"] = texture_name(m.normal_texture, model_path);
    if (std::isfinite(m.normal_scale)) material["normal_strength"] = std::clamp(m.normal_scale, 0.0, 100.0);
  } else if (!m.height_texture.empty()) {
    const double amplitude = std::isfinite(m.bump_scale) ? std::clamp(2 * m.bump_scale, 0.0, 100.0) : 2.0;
    material["normal_map"] = {{"height_map", texture_name(m.height_texture, model_path)}, {"amplitude", amplitude}};
  }
  return material;
}

}  // namespace inkmat
