// Stage 3: computes the Abstraction from a Scene and its G-buffer (abstraction.h).
#include <inkmat/abstraction/analyze.h>

#include <chrono>

#include <inkmat/abstraction/gloss.h>
#include <inkmat/abstraction/texture.h>
#include <inkmat/core/error.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

nlohmann::json vec3_json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

nlohmann::json brdf_json(const LafortuneParams& p) {
  nlohmann::json lobes = nlohmann::json::array();
  for (const LafortuneLobeParams& l : p.lobes)
    lobes.push_back({{"cxy", vec3_json(l.cxy)}, {"cz", vec3_json(l.cz)}, {"n", l.n}, {"rho_s", vec3_json(l.rho_s)}});
  return {{"model", "lafortune"},
          {"form", p.form == LafortuneForm::ngan ? "ngan" : "classic"},
          {"rho_d", vec3_json(p.rho_d)},
          {"lobes", lobes}};
}

double mean_luminance(const Image& rgb) {
  double sum = 0;
  for (int y = 0; y < rgb.height(); ++y)
    for (int x = 0; x < rgb.width(); ++x) sum += luminance(rgb.rgb_at(x, y));
  return rgb.empty() ? 1.0 : sum / static_cast<double>(rgb.pixel_count());
}

/// The measures of one material (§4.2, §4.3): they depend on the material alone, not the view.
void measure_material(const Scene& scene, const Material& m, int view_width, int view_height, const AnalysisParameters& p,
                      MaterialAbstraction& a, ProgressCounter& measures) {
  const Image* normal_map = m.normal_map ? &*m.normal_map : nullptr;
  a.name = m.name;
  AbstractionInputs& in = a.inputs;
  in.scene_file = scene.file;
  in.material_preset = m.preset;
  in.brdf_summary = m.brdf.summary();
  in.brdf = brdf_json(m.brdf.params());
  if (normal_map) {
    in.normal_map_source = m.normal_map_source;
    in.normal_map_width = normal_map->width();
    in.normal_map_height = normal_map->height();
  }
  in.normal_strength = m.normal_strength;
  if (m.diffuse_map) {
    in.diffuse_map_source = m.diffuse_map_source;
    in.diffuse_map_width = m.diffuse_map->width();
    in.diffuse_map_height = m.diffuse_map->height();
    in.diffuse_map_mean_luminance = mean_luminance(*m.diffuse_map);
  }
  in.uv_scale_u = m.uv_scale_u;
  in.uv_scale_v = m.uv_scale_v;
  in.view_width = view_width;
  in.view_height = view_height;

  // The two longest measures (sharpness and the texture chain) are independent; each is
  // parallel inside, but only partly, so running them side by side keeps both cores busy.
  a.contrast = specular_contrast(m.brdf, in.diffuse_map_mean_luminance);
  measures.add(1);
  const auto texture_chain = [&] {
    if (normal_map) a.roughness = measure_roughness(*normal_map);
    measures.add(1);
    if (m.diffuse_map) {
      a.intensity_source = "diffuse map";
      a.intensity = intensity_from_diffuse(*m.diffuse_map);
    } else if (normal_map) {
      a.intensity_source = "height from normal map";
      a.intensity = intensity_from_normals(*normal_map);
    } else {
      a.intensity_source = "none";
    }
    measures.add(1);
    if (!a.intensity.empty()) {
      a.orientations = measure_orientations(a.intensity, p.orientation);
      a.feature_lines = extract_feature_lines(a.intensity, p.feature_lines);
    }
    measures.add(1);
  };
  parallel_invoke(
      [&] {
        a.sharpness = specular_sharpness(m.brdf, normal_map, p.sharpness);
        measures.add(1);
      },
      texture_chain);
}

}  // namespace

Abstraction compute_abstraction(const Scene& scene, const GBuffer& g, StageTimings* timings, Progress* progress) {
  GBuffer maps;  // the maps the abstraction keeps
  maps.exposure = g.exposure;
  maps.tone = g.tone;
  maps.specular_textured = g.specular_textured;
  maps.specular_untextured = g.specular_untextured;
  maps.mask = g.mask;
  maps.normal_geometric = g.normal_geometric;
  maps.uv = g.uv;
  if (scene.part_count() > 1) maps.material_id = g.material_id;
  return compute_abstraction(scene, std::move(maps), timings, progress);
}

Abstraction compute_abstraction(const Scene& scene, GBuffer&& g, StageTimings* timings, Progress* progress) {
  INKMAT_CHECK(g.width() == scene.camera.width && g.height() == scene.camera.height,
               "G-buffer " << g.width() << "x" << g.height() << " is not of the scene's view");
  StageTimer watch(timings);
  NullProgress no_progress;
  const std::size_t parts = scene.part_count();
  // Tone, then per part contrast, sharpness, roughness, intensity, orientations + feature lines.
  ProgressCounter measures(progress ? *progress : no_progress, "analysing", 1 + 5 * parts);

  Abstraction a;
  a.parameters = scene.analysis;

  // Tone (§4.1): the G-buffer's maps as they are; one exposure for all three.
  a.exposure = g.exposure;
  a.tone = std::move(g.tone);
  a.specular_textured = std::move(g.specular_textured);
  a.specular_untextured = std::move(g.specular_untextured);
  a.mask = std::move(g.mask);
  a.normal = std::move(g.normal_geometric);
  a.uv = std::move(g.uv);
  if (parts > 1) a.material_id = std::move(g.material_id);
  watch.lap("tone maps");
  measures.add(1);

  measure_material(scene, scene.material, a.mask.width(), a.mask.height(), a.parameters, a, measures);
  a.further_materials.resize(parts - 1);
  for (std::size_t k = 1; k < parts; ++k) measure_material(scene, scene.part(k), a.mask.width(), a.mask.height(), a.parameters, a.further_materials[k - 1], measures);
  watch.lap("gloss and texture");
  measures.done();
  return a;
}

}  // namespace inkmat
