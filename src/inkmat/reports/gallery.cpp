// The gallery (gallery.h): which renders the pages need, running them two at a time, and
// collecting what each measured. The pages themselves are written by gallery_pages.cpp.
#include <inkmat/reports/gallery.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <mutex>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/core/parallel.h>
#include <inkmat/ink/engine.h>
#include <inkmat/material/presets.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/render/gbuffer.h>
#include <inkmat/reports/abstraction_figures.h>
#include <inkmat/reports/gallery_pages.h>
#include <inkmat/scene/scene.h>

namespace inkmat {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;


json sky() { return {{"type", "environment"}, {"builtin", "sky"}}; }

/// The default scene's camera and sphere with `material` under `lights`.
json scene_with(const json& material, const json& lights, int resolution, const json& object = {{"sphere", json::object()}}) {
  return {{"camera",
           {{"projection", "orthographic"}, {"extent", 2.3}, {"eye", {0, 0, 5}}, {"target", {0, 0, 0}}, {"resolution", {resolution, resolution}}}},
          {"object", object},
          {"material", material},
          {"lights", lights},
          {"render", {{"exposure", "auto"}, {"supersample", 2}}},
          {"seed", 1}};
}

}  // namespace

GalleryRender run_gallery_render(const GalleryJob& job, const std::string& out_dir) {
  const auto t0 = Clock::now();
  GalleryRender r;
  r.job = job;
  const fs::path dir = fs::path(out_dir) / "renders" / job.id;
  fs::create_directories(dir);
  const std::string scene_text = job.scene.dump(2) + "\n";
  write_text_atomically((dir / "scene.json").string(), scene_text);
  const Scene scene = load_scene_json(scene_text, "<gallery " + job.id + ">", "");

  PipelineOptions options;
  options.supersample = 0;  // the scene's supersampling: the photoreal image is shown
  options.keep_photoreal = true;
  for (const bool hatch : {false, true}) {
    if (hatch ? !job.hatch : !job.stipple) continue;
    InkStyle style = scene_style(scene);
    style.marks = hatch ? InkStyle::Marks::hatch : InkStyle::Marks::stipple;
    options.styles.push_back(style);
  }
  if (options.styles.empty()) options.until = PipelineStop::abstraction;
  const PipelineResult run = run_pipeline(scene, options);
  write_photoreal_png(run.gbuffer, (dir / "photoreal.png").string());
  const Abstraction& a = run.abstraction;
  // The abstraction's one JSON form (abstraction.h); its images are not saved here.
  r.parameters = abstraction_to_json(a);
  r.parameters.erase("images");
  r.parameters["brdf"] = scene.material.brdf.summary();
  if (job.figures)
    for (const std::string& p : write_abstraction_figures(a, dir.string()))
      r.figures.push_back(fs::path(p).filename().string());
  for (const PipelineDrawing& drawn : run.drawings) {
    const std::string name = drawn.style.marks == InkStyle::Marks::hatch ? "hatch" : "stipple";
    write_svg(drawn.drawing, drawn.style.page, (dir / (name + ".svg")).string());
    write_drawing_png(drawn.drawing, drawn.style.page, (dir / (name + ".png")).string());
    r.parameters[name] = ink_stats_json(drawn.stats);
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  r.parameters["seconds"] = std::round(r.seconds * 100) / 100;
  write_text_atomically((dir / "parameters.json").string(), r.parameters.dump(2) + "\n");
  return r;
}

namespace {

std::vector<std::string> chosen_materials(const GalleryOptions& o) {
  if (o.materials.empty()) return material_preset_names();
  for (const std::string& m : o.materials) {
    if (find_material_preset(m)) continue;
    std::string msg = "unknown material \"" + m + "\"";
    const std::string near = closest_match(m, material_preset_names());
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    throw InputError("", "--materials", msg + " (`inkmat materials` lists them)");
  }
  return o.materials;
}

/// The real probes of ../shared/data/envmaps used for Fig. 11 when the folder has them
/// (docs/SCENE.md "Real light probes" gives each file's mapping and orientation).
struct Probe {
  std::string label, path;
  double rotation_deg;
};
std::vector<Probe> probes_in(const std::string& dir) {
  std::vector<Probe> found;
  if (dir.empty()) return found;
  for (const Probe& p : {Probe{"Ennis-Brown House (light probe)", "probulator_ennis.hdr", -30},
                         Probe{"Grace Cathedral (light probe)", "probulator_grace.hdr", -20}}) {
    const fs::path file = fs::path(dir) / p.path;
    if (fs::is_regular_file(file)) found.push_back({p.label, fs::absolute(file).string(), p.rotation_deg});
  }
  return found;
}

}  // namespace

GalleryPlan plan_gallery(const GalleryOptions& o) {
  GalleryPlan plan;
  plan.materials = chosen_materials(o);
  const int res = o.resolution;
  for (const std::string& m : plan.materials) {
    GalleryJob j;
    j.id = m;
    j.title = m;
    j.group = "material";
    j.scene = scene_with({{"preset", m}}, json::array({sky()}), res);
    j.figures = true;
    plan.jobs.push_back(j);
  }

  // Fig. 11: one glossy material, the same view, different light. The built-in sky (a sun
  // disc) and studio (two soft boxes) always; the real probes when their folder is given,
  // turned so that their main light is behind-left of the camera (docs/SCENE.md). The
  // material is smooth (no texture marks) so that only the highlights' shapes differ.
  const json glossy = {{"brdf",
                        {{"model", "lafortune"},
                         {"form", "ngan"},
                         {"rho_d", 0.3},
                         {"lobes", {{{"cxy", -1}, {"cz", 1}, {"n", 150}, {"rho_s", 0.4}}}}}}};
  std::vector<std::pair<std::string, json>> environments = {
      {"built-in sky and sun", sky()}, {"built-in studio, two soft boxes", {{"type", "environment"}, {"builtin", "studio"}}}};
  for (const auto& [label, path, rotation] : probes_in(o.envmaps_dir))
    environments.emplace_back(label, json{{"type", "environment"}, {"file", path}, {"rotation_deg", rotation}});
  for (std::size_t i = 0; i < environments.size(); ++i) {
    GalleryJob j;
    j.id = "fig11-" + std::to_string(i + 1);
    j.title = environments[i].first;
    j.group = "fig11";
    j.scene = scene_with(glossy, json::array({environments[i].second}), res);
    j.scene["style"] = {{"texture", {{"enabled", false}}}};
    plan.jobs.push_back(j);
  }

  // Fig. 13: a controlled gloss series, the Phong-like lobe's exponent rising with everything
  // else fixed (no texture), lit by a key light and a dim sky.
  for (const double n : {10.0, 60.0, 300.0, 1500.0, 8000.0}) {
    GalleryJob j;
    j.id = "fig13-n" + std::to_string(static_cast<int>(n));
    j.title = "n = " + std::to_string(static_cast<int>(n));
    j.group = "fig13";
    const json material = {{"brdf",
                            {{"model", "lafortune"},
                             {"form", "ngan"},
                             {"rho_d", 0.35},
                             {"lobes", {{{"cxy", -1}, {"cz", 1}, {"n", n}, {"rho_s", 0.3}}}}}}};
    const json lights = {{{"type", "directional"}, {"to_light", {-0.5, 0.6, 1}}, {"irradiance", 2.5}},
                         {{"type", "environment"}, {"builtin", "sky"}, {"intensity", 0.3}}};
    j.scene = scene_with(material, lights, res);
    j.scene["render"]["exposure"] = 2.5;  // one exposure for the series, so tone is comparable
    j.scene["style"] = {{"texture", {{"enabled", false}}}};
    j.scene["seed"] = 2;
    j.hatch = false;
    plan.jobs.push_back(j);
  }

  // Fig. 15: shape on meshes.
  for (const auto& [mesh, material] : {std::pair<std::string, std::string>{"vase", "oak"}, {"knot", "polished-metal"}, {"torus", "sandstone"}}) {
    GalleryJob j;
    j.id = "fig15-" + mesh;
    j.title = mesh + ", " + material;
    j.group = "fig15";
    j.scene = scene_with({{"preset", material}}, json::array({sky()}), res, {{"mesh", {{"builtin", mesh}}}});
    plan.jobs.push_back(j);
  }
  return plan;
}

GalleryReport make_gallery(const GalleryOptions& o) {
  const auto t0 = Clock::now();
  if (o.out_dir.empty()) throw InputError("", "--out", "expected an output folder");
  if (fs::exists(o.out_dir) && !fs::is_directory(o.out_dir))
    throw InputError(o.out_dir, "--out", "expected a folder, and this is a file");
  if (o.resolution < 32 || o.resolution > 4096)
    throw InputError("", "--resolution", "expected a size from 32 to 4096 pixels, got " + std::to_string(o.resolution));
  if (!o.envmaps_dir.empty() && !fs::is_directory(o.envmaps_dir))
    throw InputError(o.envmaps_dir, "--envmaps", "expected a folder of light probes, and it does not exist");
  const GalleryPlan plan = plan_gallery(o);
  fs::create_directories(o.out_dir);

  // `concurrent_renders` at a time (each a loop taking the next job), on the same thread pool
  // as the loops inside each render, so the two levels share the cores instead of
  // oversubscribing them; results keep the plan's order. Big jobs are not reordered: the
  // plan is short enough that the tail is one render.
  std::vector<GalleryRender> results(plan.jobs.size());
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= plan.jobs.size()) return;
      try {
        results[i] = run_gallery_render(plan.jobs[i], o.out_dir);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next.store(plan.jobs.size());
        return;
      }
      const int done = ++finished;
      if (o.on_render_done) {
        std::lock_guard<std::mutex> lock(mutex);
        o.on_render_done(done, static_cast<int>(plan.jobs.size()), plan.jobs[i].id, results[i].seconds);
      }
    }
  };
  const int workers = std::max(1, std::min<int>(o.concurrent_renders, static_cast<int>(plan.jobs.size())));
  parallel_for(static_cast<std::size_t>(workers), 1, [&](std::size_t, std::size_t, int) { worker(); });
  if (error) std::rethrow_exception(error);

  GalleryReport report;
  report.renders = static_cast<int>(results.size());
  for (const GalleryRender& r : results) report.render_seconds += r.seconds;
  report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  report.pages = write_gallery_pages(results, o, report);
  report.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return report;
}

}  // namespace inkmat
