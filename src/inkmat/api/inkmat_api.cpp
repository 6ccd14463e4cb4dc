// The public API (include/inkmat/inkmat.h): a thin layer over the pipeline's stages
// (pipeline/pipeline.h), which the CLI runs too, so that a program and `inkmat` give the same
// maps, abstraction and drawing for the same scene. Internal errors become the public ones here.
#include <inkmat/inkmat.h>

#include <utility>

#include <nlohmann/json.hpp>

#include <inkmat/abstraction/analyze.h>
#include <inkmat/core/budget.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/install_paths.h>
#include <inkmat/ink/engine.h>
#include <inkmat/material/presets.h>
#include <inkmat/output/drawing_writer.h>
#include <inkmat/output/plot.h>
#include <inkmat/pipeline/pipeline.h>

namespace inkmat::api {

namespace {

std::string compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string s = file;
  if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
  return s.empty() ? what : s + ": " + what;
}

/// Runs `f`, turning the pipeline's errors into the public ones.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const inkmat::BudgetError& e) {
    throw BudgetError(e.file(), e.where(), e.expected());
  } catch (const inkmat::InputError& e) {
    throw InputError(e.file(), e.where(), e.expected());
  }
}

struct SceneData {
  inkmat::Scene scene;
};
struct GBufferData {
  std::shared_ptr<const SceneData> scene;
  inkmat::GBuffer gbuffer;
};
struct AbstractionData {
  inkmat::Abstraction abstraction;
  nlohmann::json style = nlohmann::json::object();  // the scene's own `style` section
  std::string style_file;                            // the scene file, for the style's errors
  std::uint64_t seed = 1;
};
struct DrawingData {
  inkmat::PipelineDrawing drawn;
  std::vector<Drawing::Layer> layers;
};

nlohmann::json array3(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }

nlohmann::json parse_json_text(const std::string& text, const std::string& what) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("", what, std::string("malformed JSON: ") + e.what());
  }
}

}  // namespace

/// The one place that reaches into the public classes' shared contents.
struct Access {
  template <typename T, typename Data>
  static T make(std::shared_ptr<const Data> data) {
    T t;
    t.impl_ = std::move(data);
    return t;
  }
  template <typename Data, typename T>
  static const Data& data(const T& t) {
    if (!t.impl_) throw InputError("", "", "an empty (default-constructed) object was used");
    return *static_cast<const Data*>(t.impl_.get());
  }
  template <typename Data, typename T>
  static std::shared_ptr<const Data> shared(const T& t) {
    data<Data>(t);  // the same check
    return std::static_pointer_cast<const Data>(t.impl_);
  }
  /// An Image sharing `img`, which `owner` keeps alive.
  static Image image(std::shared_ptr<const void> owner, const inkmat::Image& img) {
    Image out;
    out.owner_ = std::move(owner);
    out.data_ = img.empty() ? nullptr : img.data().data();
    out.width_ = img.width();
    out.height_ = img.height();
    out.channel_names_ = img.channel_names();
    return out;
  }
};

std::string version() { return INKMAT_VERSION; }

Error::Error(std::string file, std::string json_path, std::string message)
    : std::runtime_error(compose(file, json_path, message)),
      file_(std::move(file)), json_path_(std::move(json_path)), message_(std::move(message)) {}

void set_memory_budget(std::uint64_t bytes) {
  if (bytes == 0 || bytes > (std::uint64_t{1} << 62)) throw InputError("", "memory budget", "expected 1 byte to 2^62 bytes");
  set_resource_budget({static_cast<std::int64_t>(bytes), 0});
}

// --- Image -------------------------------------------------------------------------------------

float Image::at(int x, int y, int channel) const {
  if (data_ == nullptr || x < 0 || y < 0 || x >= width_ || y >= height_ || channel < 0 || channel >= channels())
    throw InputError("", "", "pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") channel " +
                                 std::to_string(channel) + " is outside the " + std::to_string(width_) + "x" +
                                 std::to_string(height_) + "x" + std::to_string(channels()) + " image");
  const std::size_t plane = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  return data_[static_cast<std::size_t>(channel) * plane + static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
               static_cast<std::size_t>(x)];
}

void Image::write(const std::string& path) const {
  guarded([&] {
    if (data_ == nullptr) throw inkmat::InputError(path, "", "the image is empty");
    inkmat::Image copy(width_, height_, channel_names_);
    std::copy(data_, data_ + copy.data().size(), copy.data().begin());
    std::string ext = path.size() >= 4 ? path.substr(path.size() - 4) : "";
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".exr") return write_exr(copy, path);
    if (ext == ".png") return write_png(copy, path);
    throw inkmat::InputError(path, "", "expected a .exr or .png file name");
  });
}

// --- Scene -------------------------------------------------------------------------------------

Scene Scene::from_file(const std::string& path) {
  return guarded([&] { return Access::make<Scene>(std::make_shared<const SceneData>(SceneData{load_scene(path)})); });
}

Scene Scene::from_json(const std::string& json, const std::string& base_dir, const std::string& name) {
  return guarded([&] {
    return Access::make<Scene>(std::make_shared<const SceneData>(SceneData{load_scene_json(json, name, base_dir)}));
  });
}

Scene Scene::from_spec(const SceneSpec& spec) {
  nlohmann::json camera = {{"eye", array3(spec.camera.eye)},
                           {"target", array3(spec.camera.target)},
                           {"up", array3(spec.camera.up)},
                           {"resolution", {spec.camera.width, spec.camera.height}}};
  if (spec.camera.perspective) camera["projection"] = "perspective", camera["fov_deg"] = spec.camera.fov_deg;
  else camera["projection"] = "orthographic", camera["extent"] = spec.camera.extent;
  if (spec.camera.frame) camera["frame"] = "auto";
  nlohmann::json material = nlohmann::json::object();
  if (!spec.material.preset.empty()) material["preset"] = spec.material.preset;
  if (spec.material.rho_d || !spec.material.lobes.empty()) {
    nlohmann::json brdf = {{"model", "lafortune"}, {"form", "ngan"}};
    if (spec.material.rho_d) brdf["rho_d"] = array3(*spec.material.rho_d);
    if (!spec.material.lobes.empty()) {
      brdf["lobes"] = nlohmann::json::array();
      for (const LobeSpec& l : spec.material.lobes) brdf["lobes"].push_back({{"cxy", l.cxy}, {"cz", l.cz}, {"n", l.n}, {"rho_s", l.rho_s}});
    }
    material["brdf"] = brdf;
  }
  if (!spec.material.normal_map.empty()) material["normal_map"] = spec.material.normal_map;
  if (!spec.material.diffuse_map.empty()) material["diffuse_map"] = spec.material.diffuse_map;
  nlohmann::json lights = nlohmann::json::array();
  for (const LightSpec& l : spec.lights) {
    switch (l.type) {
      case LightSpec::Type::sky: lights.push_back({{"type", "environment"}, {"builtin", "sky"}, {"intensity", l.intensity}}); break;
      case LightSpec::Type::studio: lights.push_back({{"type", "environment"}, {"builtin", "studio"}, {"intensity", l.intensity}}); break;
      case LightSpec::Type::environment_file: lights.push_back({{"type", "environment"}, {"file", l.file}, {"intensity", l.intensity}}); break;
      case LightSpec::Type::directional: lights.push_back({{"type", "directional"}, {"to_light", array3(l.direction)}, {"irradiance", l.intensity}}); break;
      case LightSpec::Type::point: lights.push_back({{"type", "point"}, {"position", array3(l.position)}, {"intensity", l.intensity}}); break;
    }
  }
  nlohmann::json scene = {{"camera", camera},
                          {"object", spec.mesh.empty() ? nlohmann::json{{"sphere", nlohmann::json::object()}} : nlohmann::json{{"mesh", spec.mesh}}},
                          {"material", material},
                          {"lights", lights},
                          {"seed", spec.seed}};
  if (!spec.style_json.empty()) scene["style"] = parse_json_text(spec.style_json, "style_json");
  return from_json(scene.dump(), "", "<SceneSpec>");
}

Scene Scene::default_scene() {
  return guarded([&] { return Access::make<Scene>(std::make_shared<const SceneData>(SceneData{inkmat::default_scene()})); });
}

int Scene::width() const { return Access::data<SceneData>(*this).scene.camera.width; }
int Scene::height() const { return Access::data<SceneData>(*this).scene.camera.height; }

Scene Scene::with_resolution(int width, int height) const {
  constexpr int kMaxSide = 8192;  // the scene format's limit (docs/SCENE.md)
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw InputError("", "camera.resolution", "expected 1..8192 pixels a side, found " + std::to_string(width) + "x" + std::to_string(height));
  SceneData copy = Access::data<SceneData>(*this);
  copy.scene.camera.width = width;
  copy.scene.camera.height = height;
  return Access::make<Scene>(std::make_shared<const SceneData>(std::move(copy)));
}

int Scene::part_count() const { return static_cast<int>(Access::data<SceneData>(*this).scene.part_count()); }
std::string Scene::part_name(int k) const {
  const inkmat::Scene& s = Access::data<SceneData>(*this).scene;
  if (k < 0 || k >= static_cast<int>(s.part_count()))
    throw InputError("", "", "part " + std::to_string(k) + " of a scene of " + std::to_string(s.part_count()));
  return s.part(static_cast<std::size_t>(k)).name;
}
std::string Scene::style_json() const { return Access::data<SceneData>(*this).scene.style.dump(); }

// --- render ------------------------------------------------------------------------------------

GBuffer render(const Scene& scene, const RenderOptions& options) {
  return guarded([&] {
    auto data = std::make_shared<GBufferData>();
    data->scene = Access::shared<SceneData>(scene);
    PipelineOptions run;
    run.until = PipelineStop::gbuffer;
    run.supersample = options.supersample;
    data->gbuffer = run_pipeline(data->scene->scene, run).gbuffer;
    return Access::make<GBuffer>(std::shared_ptr<const GBufferData>(std::move(data)));
  });
}

int GBuffer::width() const { return Access::data<GBufferData>(*this).gbuffer.width(); }
int GBuffer::height() const { return Access::data<GBufferData>(*this).gbuffer.height(); }
double GBuffer::exposure() const { return Access::data<GBufferData>(*this).gbuffer.exposure; }
std::vector<std::string> GBuffer::names() const {
  std::vector<std::string> names;
  for (const auto& [name, image] : Access::data<GBufferData>(*this).gbuffer.named()) names.push_back(name);
  return names;
}
Image GBuffer::map(const std::string& name) const {
  const auto data = Access::shared<GBufferData>(*this);
  for (const auto& [n, image] : data->gbuffer.named())
    if (n == name) return Access::image(data, *image);
  throw InputError("", name, "no such G-buffer map (expected one of names())");
}
void GBuffer::write(const std::string& folder) const {
  guarded([&] { write_gbuffer(Access::data<GBufferData>(*this).gbuffer, folder); });
}
Scene GBuffer::scene() const { return Access::make<Scene>(Access::data<GBufferData>(*this).scene); }

// --- analyze -----------------------------------------------------------------------------------

Abstraction analyze(const GBuffer& gbuffer) {
  return guarded([&] {
    const GBufferData& g = Access::data<GBufferData>(gbuffer);
    const inkmat::Scene& scene = g.scene->scene;
    JobEstimate job;  // the analysis alone: the G-buffer is made
    const double px = static_cast<double>(g.gbuffer.width()) * g.gbuffer.height();
    job.add("the analysis of the " + std::to_string(g.gbuffer.width()) + "x" + std::to_string(g.gbuffer.height()) + " view",
            px * 27, 0, "lower the resolution");
    enforce_budget(job, scene.file, "");
    auto data = std::make_shared<AbstractionData>();
    data->abstraction = compute_abstraction(scene, g.gbuffer);
    data->style = scene.style;
    data->style_file = scene.file;
    data->seed = scene.seed;
    return Access::make<Abstraction>(std::shared_ptr<const AbstractionData>(std::move(data)));
  });
}

double Abstraction::exposure() const { return Access::data<AbstractionData>(*this).abstraction.exposure; }
double Abstraction::specular_contrast() const { return Access::data<AbstractionData>(*this).abstraction.contrast.contrast; }
double Abstraction::specular_sharpness() const { return Access::data<AbstractionData>(*this).abstraction.sharpness.sharpness; }
std::optional<double> Abstraction::roughness_px() const { return Access::data<AbstractionData>(*this).abstraction.roughness.roughness_px; }
std::vector<double> Abstraction::dominant_orientations_rad() const {
  return Access::data<AbstractionData>(*this).abstraction.orientations.dominant_orientations_rad;
}
std::vector<std::vector<std::array<double, 2>>> Abstraction::feature_lines() const {
  std::vector<std::vector<std::array<double, 2>>> lines;
  for (const Polyline& line : Access::data<AbstractionData>(*this).abstraction.feature_lines) {
    auto& out = lines.emplace_back();
    for (const Vec2& p : line.points) out.push_back({p.x, p.y});
  }
  return lines;
}
int Abstraction::part_count() const { return static_cast<int>(Access::data<AbstractionData>(*this).abstraction.part_count()); }
std::string Abstraction::to_json() const { return abstraction_to_json(Access::data<AbstractionData>(*this).abstraction).dump(); }

namespace {
std::vector<std::pair<std::string, const inkmat::Image*>> abstraction_maps(const inkmat::Abstraction& a) {
  std::vector<std::pair<std::string, const inkmat::Image*>> maps{
      {"tone", &a.tone}, {"specular_textured", &a.specular_textured}, {"specular_untextured", &a.specular_untextured},
      {"intensity", &a.intensity}, {"mask", &a.mask}, {"normal", &a.normal}, {"uv", &a.uv}};
  if (!a.material_id.empty()) maps.emplace_back("material_id", &a.material_id);
  return maps;
}
}  // namespace

std::vector<std::string> Abstraction::names() const {
  std::vector<std::string> names;
  for (const auto& [name, image] : abstraction_maps(Access::data<AbstractionData>(*this).abstraction)) names.push_back(name);
  return names;
}
Image Abstraction::map(const std::string& name) const {
  const auto data = Access::shared<AbstractionData>(*this);
  for (const auto& [n, image] : abstraction_maps(data->abstraction))
    if (n == name) return Access::image(data, *image);
  throw InputError("", name, "no such abstraction map (expected one of names())");
}
void Abstraction::save(const std::string& folder) const {
  guarded([&] { save_abstraction(Access::data<AbstractionData>(*this).abstraction, folder); });
}
Abstraction Abstraction::load(const std::string& path) {
  return guarded([&] {
    auto data = std::make_shared<AbstractionData>();
    data->abstraction = load_abstraction(path);
    return Access::make<Abstraction>(std::shared_ptr<const AbstractionData>(std::move(data)));
  });
}

// --- draw --------------------------------------------------------------------------------------

Drawing draw(const Abstraction& abstraction, const std::string& style_json, std::optional<std::uint64_t> seed) {
  return guarded([&] {
    const AbstractionData& a = Access::data<AbstractionData>(abstraction);
    nlohmann::json style = a.style;
    std::string file = a.style_file;
    if (!style_json.empty()) {
      style.merge_patch(parse_json_text(style_json, "style"));
      file = "<style>";
    }
    InkStyle ink = parse_style(style, file, "style", a.seed);
    if (seed) ink.seed = *seed;
    JobEstimate job;
    add_drawing_estimate(job, a.abstraction.inputs.view_width, a.abstraction.inputs.view_height, ink);
    enforce_budget(job, file, "style");
    auto data = std::make_shared<DrawingData>();
    data->drawn = std::move(draw_styles(a.abstraction, {ink}).front());
    for (const DrawingLayer& layer : data->drawn.drawing.layers) {
      Drawing::Layer& out = data->layers.emplace_back();
      out.id = layer.id;
      for (const Polyline& s : layer.strokes) {
        auto& points = out.strokes.emplace_back();
        points.reserve(s.points.size());
        for (const Vec2& p : s.points) points.push_back({p.x, p.y});
      }
      out.dots.reserve(layer.dots.size());
      for (const Vec2& p : layer.dots) out.dots.push_back({p.x, p.y});
    }
    return Access::make<Drawing>(std::shared_ptr<const DrawingData>(std::move(data)));
  });
}

int Drawing::width() const { return Access::data<DrawingData>(*this).drawn.drawing.width; }
int Drawing::height() const { return Access::data<DrawingData>(*this).drawn.drawing.height; }
double Drawing::pen_width_px() const { return Access::data<DrawingData>(*this).drawn.stats.pen_width_px; }
const std::vector<Drawing::Layer>& Drawing::layers() const { return Access::data<DrawingData>(*this).layers; }
std::string Drawing::stats_json() const {
  const PipelineDrawing& d = Access::data<DrawingData>(*this).drawn;
  const PlotReport plotted = plot_report(plan_plot(d.drawing, d.style.page, d.style.plotter), d.style.plotter);
  nlohmann::json j = {{"stats", ink_stats_json(d.stats)},
                      {"plot", {{"plotted", plot_report_json(plotted)},
                                {"engine_order", plot_report_json(d.engine_order)},
                                {"optimized", d.style.plotter.optimize}}}};
  return j.dump();
}
std::string Drawing::style_json() const { return style_to_json(Access::data<DrawingData>(*this).drawn.style).dump(); }
std::string Drawing::svg() const {
  const PipelineDrawing& d = Access::data<DrawingData>(*this).drawn;
  return drawing_to_svg(d.drawing, d.style.page);
}
void Drawing::write_svg(const std::string& path) const {
  guarded([&] {
    const PipelineDrawing& d = Access::data<DrawingData>(*this).drawn;
    inkmat::write_svg(d.drawing, d.style.page, path);
  });
}
void Drawing::write_pdf(const std::string& path) const {
  guarded([&] {
    const PipelineDrawing& d = Access::data<DrawingData>(*this).drawn;
    inkmat::write_pdf(d.drawing, d.style.page, path);
  });
}
void Drawing::write_png(const std::string& path, double dpi) const {
  guarded([&] {
    const PipelineDrawing& d = Access::data<DrawingData>(*this).drawn;
    check_png_size(d.drawing.width, d.drawing.height, d.style.page, dpi, path);
    write_drawing_png(d.drawing, d.style.page, path, dpi);
  });
}

std::vector<std::string> material_names() { return material_preset_names(); }

void set_helper_folder(const std::string& folder) { inkmat::set_helper_folder(folder); }

}  // namespace inkmat::api
