// Scene file → Scene. Every field is documented in docs/SCENE.md; keep the two in step.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <unistd.h>

#include <inkmat/core/budget.h>
#include <inkmat/core/cache.h>
#include <inkmat/core/error.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/material/presets.h>
#include <inkmat/material/procedural.h>
#include <inkmat/scene/scene.h>
#include <inkmat/scene/builtin_meshes.h>
#include <inkmat/scene/mesh_materials.h>

namespace inkmat {

namespace {

constexpr int kMaxResolution = 8192;  // 8192² needs about 10 GB: --max-memory 12G (SCENE.md)
constexpr int kMaxMapSize = 8192;
// Procedural maps (SCENE.md): the generators' texel operations, measured on the reference
// machine (docs/BENCHMARKS.md "Resource estimates"), and the most one map may take.
constexpr double kSecondsPerTexelOperation = 60e-9;
constexpr double kBuiltinEnvironmentSeconds = 0.2;
constexpr double kMaxProceduralOperations = 2e9;  // one to two minutes
// The largest peak a classic Lafortune lobe may reach (max|C|^n): far above any fit of a real
// material, far below what overflows once multiplied by the lighting.
constexpr int kMaxLobePeakExponent = 30;
constexpr std::size_t kMaxLobes = 64;

/// Decodes texture `index` of the model at `model_path` (an embedded PNG or JPEG, through a
/// private temporary file, or raw BGRA texels).
Image decode_embedded_texture(const TriangleMesh& mesh, const std::string& model_path, std::size_t index,
                              const ImageSizeLimit& limit) {
  if (index >= mesh.embedded_textures.size()) {
    throw InputError(model_path, "", "names embedded texture " + std::to_string(index) + ", but holds " +
                                         std::to_string(mesh.embedded_textures.size()));
  }
  const EmbeddedTexture& t = mesh.embedded_textures[index];
  if (t.extension.empty()) {  // raw texels, BGRA, rows from the top
    if (t.width <= 0 || t.height <= 0 || t.width > limit.max_side_px || t.height > limit.max_side_px ||
        t.bytes.size() != std::size_t(t.width) * std::size_t(t.height) * 4)
      throw InputError(model_path, "embedded texture " + std::to_string(index), "has a bad size");
    Image img = Image::rgb(t.width, t.height);
    for (int y = 0; y < t.height; ++y)
      for (int x = 0; x < t.width; ++x) {
        const auto* texel = reinterpret_cast<const unsigned char*>(t.bytes.data()) + 4 * (std::size_t(y) * t.width + x);
        img.set_rgb(x, y, Vec3{texel[2] / 255.0, texel[1] / 255.0, texel[0] / 255.0});
      }
    return img;
  }
  static int counter = 0;
  std::string ext;
  for (const char c : t.extension)
    if (std::isalnum(static_cast<unsigned char>(c))) ext += c;
  const std::filesystem::path temp = std::filesystem::temp_directory_path() /
      ("inkmat-texture-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) + "." + (ext.empty() ? "bin" : ext));
  struct Remove {
    std::filesystem::path path;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove(path, ec);
    }
  } remove{temp};
  {
    std::ofstream out(temp, std::ios::binary);
    out.write(t.bytes.data(), static_cast<std::streamsize>(t.bytes.size()));
    if (!out) throw InputError(model_path, "embedded texture " + std::to_string(index), "cannot be unpacked to " + temp.string());
  }
  try {
    return read_image(temp.string(), limit);
  } catch (const InputError& e) {
    throw InputError(model_path, "embedded texture " + std::to_string(index), e.expected());
  }
}

struct Reader {
  std::string file;
  std::string base_dir;
  // The model file's mesh, while its materials are read ("MODEL#N" names its embedded textures).
  const TriangleMesh* model_mesh = nullptr;
  std::string model_path;
  // Procedural heights made so far, by their generator's keys: a preset's normal and diffuse
  // maps are often one height (oak's grain), made once.
  mutable std::map<std::string, Image> heights;

  std::string resolve(const std::string& relative) const {
    const std::filesystem::path p(relative);
    if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
    return (std::filesystem::path(base_dir) / p).lexically_normal().string();
  }

  // Reads an image a field names (its size checked against `limit` before it is decoded); a
  // failure, or a value that is not finite, becomes an error at that field.
  Image read_named_image(const JsonNode& node, std::string& resolved, const ImageSizeLimit& limit) const {
    const std::string name = node.as_string();
    if (name.empty()) node.fail("expected a file name, got an empty string");
    resolved = resolve(name);
    try {
      const std::string embedded_prefix = model_path + "#";
      Image img = model_mesh && resolved.rfind(embedded_prefix, 0) == 0 && resolved.size() > embedded_prefix.size() && resolved.size() < embedded_prefix.size() + 10 &&
                          resolved.find_first_not_of("0123456789", embedded_prefix.size()) == std::string::npos
                      ? decode_embedded_texture(*model_mesh, model_path, std::stoul(resolved.substr(embedded_prefix.size())), limit)
                      : read_image(resolved, limit);
      for (float v : img.data())
        if (!std::isfinite(v)) node.fail("image '" + resolved + "' holds NaN or infinite values (expected finite ones)");
      return img;
    } catch (const InputError& e) {
      if (e.file() == file) throw;
      node.fail("cannot read image '" + resolved + "': " + e.expected());
    }
  }

  /// `camera.frame`: "auto" or {"margin": m}; the margin, or nothing where the camera is as given.
  std::optional<double> framing(const JsonNode& n) const {
    const auto f = n.get("frame");
    if (!f) return std::nullopt;
    if (f->raw().is_string()) {
      f->as_enum({"auto"});
      return 0.05;
    }
    if (!f->is_object()) f->fail("expected \"auto\" or {\"margin\": FRACTION}, got " + describe_json(f->raw()));
    const double margin = f->number_or("margin", 0.05, NumberRange::closed(0, 10));
    f->finish();
    return margin;
  }

  /// Fits the object in the view (camera.frame): the camera keeps its viewing direction (eye
  /// minus target) and up, looks at the centre of the object's bounding sphere, and sees the
  /// sphere, enlarged by the margin, whole in both width and height.
  static void frame_camera(Camera& c, const Object& object, double margin) {
    Vec3 centre;
    double radius = 1;
    if (const auto* sp = std::get_if<Sphere>(&object.shape)) {
      centre = sp->center;
      radius = sp->radius;
    } else {
      const TriangleMesh& m = *std::get<MeshObject>(object.shape).mesh;
      Vec3 lo = m.positions.front(), hi = lo;
      for (const Vec3& p : m.positions) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
      }
      centre = (lo + hi) * 0.5;
      radius = 0;
      for (const Vec3& p : m.positions) radius = std::max(radius, length(p - centre));
      radius = std::max(radius, 1e-9 * std::max(1.0, length(centre)));
    }
    const double r = radius * (1 + margin);
    const double aspect = static_cast<double>(c.width) / c.height;
    const Vec3 back = normalize(c.eye - c.target);
    c.target = centre;
    if (c.projection == Camera::Projection::orthographic) {
      c.extent = 2 * r / std::min(1.0, aspect);  // the visible height
      c.eye = centre + back * (4 * r);
    } else {
      const double tan_half = std::tan(c.fov_deg * kPi / 360) * std::min(1.0, aspect);  // the narrower half-angle
      c.eye = centre + back * (r / std::sin(std::atan(tan_half)));
    }
  }

  /// Takes the view of the model file's camera `name` (camera.from_file): its position,
  /// direction, up and field of view (the file's horizontal one, made vertical by the view's
  /// aspect), or its orthographic width.
  static void camera_from_file(Camera& c, const TriangleMesh& mesh, const JsonNode& node) {
    const std::string name = node.as_string();
    std::vector<std::string> names;
    for (const MeshCamera& m : mesh.cameras) names.push_back(m.name);
    const auto found = std::find(names.begin(), names.end(), name);
    if (found == names.end()) {
      if (names.empty()) node.fail("the model file has no camera");
      const std::string close = closest_match(name, names);
      node.fail("the model file has no camera \"" + name + "\" (" +
                (close.empty() ? "it has: " + join_names(names) : "did you mean \"" + close + "\"?") + ")");
    }
    const MeshCamera& m = mesh.cameras[static_cast<std::size_t>(found - names.begin())];
    if (!all_finite(m.position) || !(length(m.direction) > 0.5) || !(length(cross(m.up, m.direction)) > 1e-6))
      node.fail("the model file's camera \"" + name + "\" has no usable position, direction or up");
    const double aspect = static_cast<double>(c.width) / c.height;
    c.eye = m.position;
    c.target = m.position + m.direction;
    c.up = m.up;
    if (m.orthographic) {
      c.projection = Camera::Projection::orthographic;
      c.extent = 2 * m.orthographic_half_width / aspect;
    } else {
      c.projection = Camera::Projection::perspective;
      const double vertical = 2 * std::atan(std::tan(m.horizontal_fov_rad / 2) / aspect);
      if (!(vertical > 0 && vertical < kPi)) node.fail("the model file's camera \"" + name + "\" has no usable field of view");
      c.fov_deg = vertical * 180 / kPi;
    }
  }

  Camera camera(const JsonNode& n, std::optional<double>& frame_margin) const {
    Camera c;
    const std::string proj = n.enum_or("projection", "orthographic", {"orthographic", "perspective"});
    c.projection = proj == "orthographic" ? Camera::Projection::orthographic : Camera::Projection::perspective;
    if (c.projection == Camera::Projection::orthographic) {
      c.extent = n.number_or("extent", c.extent, NumberRange::positive());
      if (n.has("fov_deg")) n.at("fov_deg").fail("'fov_deg' applies to a perspective camera; this one is orthographic (use 'extent')");
    } else {
      c.fov_deg = n.number_or("fov_deg", c.fov_deg, {0, 180, true, true});
      if (n.has("extent")) n.at("extent").fail("'extent' applies to an orthographic camera; this one is perspective (use 'fov_deg')");
    }
    c.eye = n.vec3_or("eye", c.eye);
    c.target = n.vec3_or("target", c.target);
    if (length(c.eye - c.target) < 1e-12) n.at(n.has("target") ? "target" : "eye").fail("expected 'eye' and 'target' to differ");
    if (const auto up = n.get("up")) {
      c.up = up->as_direction();
      if (length(cross(c.up, normalize(c.eye - c.target))) < 1e-6) up->fail("expected 'up' not parallel to the viewing direction");
    }
    if (const auto res = n.get("resolution")) {
      if (!res->raw().is_array() || res->raw().size() != 2) res->fail("expected [width, height], got " + describe_json(res->raw()));
      c.width = res->element(0).as_int(1, kMaxResolution);
      c.height = res->element(1).as_int(1, kMaxResolution);
    }
    frame_margin = framing(n);
    if (const auto f = n.get("from_file")) f->as_string();  // applied once the object is read
    n.finish();
    return c;
  }

  Object object(const JsonNode& n, std::shared_ptr<TriangleMesh>& loaded) const {
    Object o;
    n.require_object();
    const bool sphere = n.has("sphere"), mesh = n.has("mesh");
    if (sphere == mesh) n.fail(sphere ? "expected exactly one of 'sphere' or 'mesh', got both" : "expected one of 'sphere' or 'mesh'");
    if (sphere) {
      const JsonNode s = n.at("sphere");
      Sphere sp;
      sp.center = s.vec3_or("center", sp.center);
      sp.radius = s.number_or("radius", sp.radius, NumberRange::positive());
      s.finish();
      o.shape = sp;
    } else {
      const JsonNode m = n.at("mesh");
      MeshObject mo;
      if (m.is_object()) {
        // {"builtin": NAME}: a generated mesh (scene/builtin_meshes.h), no file needed.
        const std::string name = m.at("builtin").as_enum({"torus", "vase", "knot"});  // builtin_mesh_names()
        m.finish();
        mo.path = "builtin:" + name;
        mo.mesh = std::make_shared<TriangleMesh>(make_builtin_mesh(name));
      } else {
        if (!m.raw().is_string()) m.fail("expected a model file name (OBJ, glTF, PLY, STL, FBX, Collada, 3DS ...) or {\"builtin\": NAME}, got " + describe_json(m.raw()));
        const std::string name = m.as_string();
        if (name.empty()) m.fail("expected a model file name, got an empty string");
        mo.path = resolve(name);
        try {
          loaded = std::make_shared<TriangleMesh>(load_mesh(mo.path));
          mo.mesh = loaded;
        } catch (const InputError& e) {
          m.fail("cannot load mesh '" + mo.path + "'" + (e.where().empty() ? "" : " (" + e.where() + ")") + ": " + e.expected());
        }
      }
      o.shape = mo;
    }
    n.finish();
    return o;
  }

  LafortuneBrdf brdf(const JsonNode& n) const {
    n.at("model").as_enum({"lafortune"});
    LafortuneParams p;
    const std::string form = n.at("form").as_enum({"classic", "ngan"});
    p.form = form == "classic" ? LafortuneForm::classic : LafortuneForm::ngan;
    p.rho_d = n.color_or("rho_d", Vec3{0, 0, 0}, NumberRange::unit());
    if (const auto lobes = n.get("lobes")) {
      // Each lobe costs about 0.3 s of lighting precomputation and gloss analysis; fits of
      // measured materials use one to three.
      if (lobes->raw().is_array() && lobes->raw().size() > kMaxLobes)
        lobes->fail("expected at most " + std::to_string(kMaxLobes) + " lobes (each adds about 0.3 s), got " +
                    std::to_string(lobes->raw().size()));
      for (const JsonNode& l : lobes->elements()) {
        l.require_object();
        LafortuneLobeParams lp;
        // Coefficients bounded so that nothing downstream squares them past a double.
        const NumberRange coefficient = NumberRange::closed(-1e6, 1e6);
        lp.n = l.at("n").as_number({0, 1e6, false, false});
        if (p.form == LafortuneForm::classic) {
          lp.cxy = l.at("cxy").as_color(coefficient);
          lp.cz = l.at("cz").as_color(coefficient);
          if (l.has("rho_s")) l.at("rho_s").fail("'rho_s' belongs to the \"ngan\" form; a \"classic\" lobe's strength is in its coefficients");
          // A classic lobe peaks at max|C|^n: validate the product, not only each value.
          double c = 0;
          for (int k = 0; k < 3; ++k) c = std::max({c, std::abs(lp.cxy[k]), std::abs(lp.cz[k])});
          if (c > 1 && lp.n * std::log10(c) > kMaxLobePeakExponent)
            l.fail("the lobe's peak value max(|cxy|, |cz|)^n is 10^" + std::to_string(static_cast<long long>(lp.n * std::log10(c))) +
                   " (expected at most 10^" + std::to_string(kMaxLobePeakExponent) + ": lower n or the coefficients)");
        } else {
          const double cxy = l.at("cxy").as_number(coefficient), cz = l.at("cz").as_number(coefficient);
          if (std::max(std::abs(cxy), std::abs(cz)) == 0) l.at("cz").fail("expected 'cxy' and 'cz' not both zero (the lobe has no direction)");
          lp.cxy = {cxy, cxy, cxy};
          lp.cz = {cz, cz, cz};
          lp.rho_s = l.at("rho_s").as_color(NumberRange::closed(0, 100));
        }
        l.finish();
        p.lobes.push_back(lp);
      }
    }
    n.finish();
    return LafortuneBrdf(p);
  }

  // Either a file name or {"procedural": kind, ...} (SCENE.md lists the kinds).
  Image map_image(const JsonNode& n, bool normal_map, std::string& source) const {
    if (n.raw().is_string()) {
      Image img = read_named_image(n, source, {kMaxMapSize, std::int64_t{kMaxMapSize} * kMaxMapSize});
      if (normal_map && img.channels() < 3) n.fail("a normal map needs 3 channels (RGB); '" + source + "' has 1");
      return img;
    }
    if (!n.is_object()) n.fail("expected a file name or a {\"procedural\": ...} object, got " + describe_json(n.raw()));
    if (normal_map && n.has("height_map")) {
      // A height (bump) map file: its luminance, in [0, 1], turned into normals as the
      // procedural maps are (SCENE.md).
      const Image img = read_named_image(n.at("height_map"), source, {kMaxMapSize, std::int64_t{kMaxMapSize} * kMaxMapSize});
      source = "height:" + source;
      const double amplitude = n.number_or("amplitude", 2, NumberRange::closed(0, 100));
      n.finish();
      Image height = Image::gray(img.width(), img.height());
      for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x)
          height.at(x, y) = static_cast<float>(img.channels() >= 3 ? luminance(img.rgb_at(x, y)) : static_cast<double>(img.at(x, y)));
      return normals_from_height(height, amplitude);
    }
    const std::string kind = n.at("procedural").as_enum({"fbm", "bumps", "flat", "grain", "weave", "scratches"});
    source = "procedural:" + kind;
    const int size = n.int_or("size", 512, 8, kMaxMapSize);
    const std::uint64_t seed = n.get("seed") ? n.at("seed").as_uint64() : 1;
    const double texels = static_cast<double>(size) * size;
    // The map's cost, checked against the budget (core/budget.h) before it is made: its planes
    // (the height, then three normals or colours: 4 floats a texel, with what the generator and
    // normals_from_height hold meanwhile, 8), and the generator's work in texel operations.
    const auto check_cost = [&](double operations, const std::string& lower) {
      JobEstimate job;
      job.add("the " + std::to_string(size) + "x" + std::to_string(size) + " procedural " + kind + " map",
              texels * 8 * sizeof(float), operations * kSecondsPerTexelOperation, lower);
      enforce_budget(job, file, n.path());
    };
    nlohmann::json generator = n.raw();
    for (const char* key : {"amplitude", "low", "high"}) generator.erase(key);
    const std::string generator_key = generator.dump();
    // Made once per load (a material's normal and diffuse maps share their height), and kept
    // in the cache that renders share (core/cache.h). Version 1: bump it when a generator of
    // material/procedural.h changes its output.
    const auto made = [&](auto&& make) -> Image {
      const auto found = heights.find(generator_key);
      if (found != heights.end()) return found->second;
      const CacheKey key = CacheKeyBuilder("procedural-height", 1).add(generator_key).key();
      Image height = std::move(cached_images(key, [&] { return std::vector<Image>{make()}; }).at(0));
      return heights.emplace(generator_key, std::move(height)).first->second;
    };
    Image height;
    if (kind == "fbm") {
      const int freq = n.int_or("frequency", 8, 1, size);
      const int octaves = n.int_or("octaves", 4, 1, 12);
      const double gain = n.number_or("gain", 0.5, NumberRange::closed(0, 1));
      check_cost(texels * octaves, "lower 'size' or 'octaves'");
      height = made([&] { return fbm_noise(size, freq, octaves, gain, seed); });
    } else if (kind == "bumps") {
      const int count = n.int_or("count", 200, 1, 1000000);
      const double radius = n.number_or("radius_px", 12, {0.5, static_cast<double>(size), false, true});
      // Each dome visits the square round its largest radius, 1.4 x radius_px (procedural.cpp).
      const double reach = 2 * std::ceil(1.4 * radius) + 1;
      const double operations = texels + count * reach * reach;
      if (operations > kMaxProceduralOperations)
        n.fail("expected count x (2.8 x radius_px)^2 at most " + std::to_string(static_cast<long long>(kMaxProceduralOperations)) +
               " texel visits (one to two minutes), got " + std::to_string(static_cast<long long>(operations)) +
               ": lower 'count' or 'radius_px'");
      check_cost(operations, "lower 'count', 'radius_px' or 'size'");
      height = made([&] { return dome_bumps(size, count, radius, seed); });
    } else if (kind == "grain") {
      const int ridges = n.int_or("ridges", std::min(24, size / 4), 1, size / 4);
      const double angle = n.number_or("angle_deg", 90, NumberRange::any());
      const double waviness = n.number_or("waviness", 0.8, NumberRange::closed(0, 10));
      const int octaves = n.int_or("octaves", 3, 1, 12);
      check_cost(texels * (4.0 * octaves + 14), "lower 'size' or 'octaves'");  // four fbm fields, twelve waves
      height = made([&] { return grain_height(size, ridges, angle, waviness, octaves, seed); });
    } else if (kind == "weave") {
      const int threads = n.int_or("threads", std::min(32, size / 4) / 2 * 2, 2, size / 4);
      if (threads % 2 != 0)
        n.at("threads").fail("expected an even integer (a plain weave repeats every 2 threads), got " + std::to_string(threads));
      const double gap = n.number_or("gap", 0.15, NumberRange::closed(0, 0.9));
      const double irregularity = n.number_or("irregularity", 0.3, NumberRange::closed(0, 1));
      const double fuzz = n.number_or("fuzz", 0.15, NumberRange::closed(0, 1));
      check_cost(texels * 10, "lower 'size'");
      height = made([&] { return weave_height(size, threads, gap, irregularity, fuzz, seed); });
    } else if (kind == "scratches") {
      const int density = n.int_or("density", 400, 1, 1000000);
      const double angle = n.number_or("angle_deg", 0, NumberRange::any());
      // Each scratch walks up to the map's size along itself and about 10 texels across.
      const double operations = texels * 4 + static_cast<double>(density) * size * 10;
      if (operations > kMaxProceduralOperations)
        n.fail("expected density x size x 10 at most " + std::to_string(static_cast<long long>(kMaxProceduralOperations)) +
               " texel visits (one to two minutes), got " + std::to_string(static_cast<long long>(operations)) +
               ": lower 'density' or 'size'");
      check_cost(operations, "lower 'density' or 'size'");
      height = made([&] { return scratches_height(size, density, angle, seed); });
    } else {
      check_cost(texels, "lower 'size'");
      height = Image::gray(size, size, 0.5f);
    }
    Image out;
    if (normal_map) {
      const double amplitude = n.number_or("amplitude", 8, NumberRange::non_negative());
      out = normals_from_height(height, amplitude);
    } else {
      const Vec3 low = n.color_or("low", Vec3{0.3, 0.3, 0.3}, NumberRange::unit());
      const Vec3 high = n.color_or("high", Vec3{0.9, 0.9, 0.9}, NumberRange::unit());
      out = Image::rgb(size, size);
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
          const double t = height.at(x, y);
          out.set_rgb(x, y, low * (1 - t) + high * t);
        }
    }
    n.finish();
    return out;
  }

  // Decodes a normal-map image to unit tangent-space vectors in the OpenGL convention.
  static Image decode_normals(const Image& img, bool stored_raw, bool directx, double strength) {
    Image n(img.width(), img.height(), {"X", "Y", "Z"});
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) {
        Vec3 v = img.rgb_at(x, y);
        if (!stored_raw) v = v * 2.0 - Vec3{1, 1, 1};
        if (directx) v.y = -v.y;
        v.x *= strength;
        v.y *= strength;
        v.z = std::max(v.z, 1e-3);
        v = normalize(v);
        n.at(x, y, 0) = static_cast<float>(v.x);
        n.at(x, y, 1) = static_cast<float>(v.y);
        n.at(x, y, 2) = static_cast<float>(v.z);
      }
    return n;
  }

  Material material(const JsonNode& given) const {
    given.require_object();
    // A preset is a material section of its own; the scene's keys override it (merge patch).
    nlohmann::json merged = given.raw();
    std::string preset;
    if (given.has("preset")) {
      preset = given.at("preset").as_string();
      const MaterialPreset* p = find_material_preset(preset);
      if (!p) {
        std::string msg = "unknown preset \"" + preset + "\"";
        const std::string s = closest_match(preset, material_preset_names());
        msg += s.empty() ? "; `inkmat materials` lists them" : " (did you mean \"" + s + "\"?)";
        given.at("preset").fail(msg);
      }
      merged = p->material;
      nlohmann::json overrides = given.raw();
      overrides.erase("preset");
      merged.merge_patch(overrides);
      merged["preset"] = preset;
    }
    const JsonNode n(merged, file, given.path());
    Material m;
    m.preset = preset;
    if (n.has("preset")) n.at("preset");
    m.brdf = brdf(n.at("brdf"));
    m.normal_map_convention = n.enum_or("normal_map_convention", "opengl", {"opengl", "directx"});
    m.normal_strength = n.number_or("normal_strength", 1.0, NumberRange::closed(0, 100));
    if (const auto uv = n.get("uv_scale")) {
      if (uv->raw().is_array()) {
        if (uv->raw().size() != 2) uv->fail("expected a positive number or [u, v], got " + describe_json(uv->raw()));
        m.uv_scale_u = uv->element(0).as_number(NumberRange::positive());
        m.uv_scale_v = uv->element(1).as_number(NumberRange::positive());
      } else {
        m.uv_scale_u = m.uv_scale_v = uv->as_number(NumberRange::positive());
      }
    }
    if (const auto nm = n.get("normal_map")) {
      const Image img = map_image(*nm, true, m.normal_map_source);
      const bool procedural = m.normal_map_source.rfind("procedural:", 0) == 0 || m.normal_map_source.rfind("height:", 0) == 0;
      const std::string ext = std::filesystem::path(m.normal_map_source).extension().string();
      const bool raw = procedural || ext == ".exr" || ext == ".EXR" || ext == ".hdr" || ext == ".HDR";
      m.normal_map = decode_normals(img, raw, !procedural && m.normal_map_convention == "directx", m.normal_strength);
    }
    if (const auto dm = n.get("diffuse_map")) {
      Image img = map_image(*dm, false, m.diffuse_map_source);
      if (m.diffuse_map_source.rfind("procedural:", 0) != 0) decode_srgb(img);
      for (float v : img.data())
        if (!std::isfinite(v) || v < 0) dm->fail("expected diffuse values in [0, 1], the image has negative or non-finite values");
      for (float& v : img.data()) v = std::min(v, 1.0f);
      m.diffuse_map = std::move(img);
    }
    n.finish();
    return m;
  }

  // The object's materials (SCENE.md, "Materials from the model file"). The scene's `material`
  // covers every part; without it a model file's own materials are used, mapped onto the
  // paper's inputs (scene/mesh_materials.h). Either way `materials: {NAME: {...}}` merges over
  // one named part, or replaces it where it names a `preset`. Parts that end up alike are not
  // merged: each keeps its own place in the mesh's triangle_materials, which this rewrites to
  // index the scene's parts.
  void materials(const JsonNode& root, const std::shared_ptr<TriangleMesh>& mesh, Scene& s) {
    const auto overrides = root.get("materials");
    const bool from_file = mesh && !root.has("material");
    if (!mesh || (root.has("material") && !overrides)) {
      if (overrides) overrides->fail("'materials' names the parts of a model file; this object has none (use 'material')");
      s.material = material(root.at("material"));
      if (mesh) std::fill(mesh->triangle_materials.begin(), mesh->triangle_materials.end(), 0u);
      return;
    }
    std::vector<std::string> names;
    for (const MeshMaterial& m : mesh->materials) names.push_back(m.name);
    if (overrides) {
      overrides->require_object();
      for (const auto& [name, value] : overrides->raw().items()) {
        if (std::find(names.begin(), names.end(), name) == names.end()) {
          std::string msg = "the model has no material \"" + name + "\"";
          const std::string close = closest_match(name, names);
          msg += close.empty() ? " (it has: " + join_names(names) + ")" : " (did you mean \"" + close + "\"?)";
          overrides->at(name).fail(msg);
        }
        (void)value;
      }
    }
    model_mesh = mesh.get();
    model_path = std::get<MeshObject>(s.object.shape).path;
    std::vector<Material> parts;
    for (std::size_t k = 0; k < mesh->materials.size(); ++k) {
      const std::string& name = mesh->materials[k].name;
      const std::string label = "material '" + (name.empty() ? std::to_string(k) : name) + "' of " + model_path;
      nlohmann::json base = from_file ? material_json_from_file(mesh->materials[k], model_path) : root.at("material").raw();
      std::string path = from_file ? label : root.at("material").path();
      if (overrides && overrides->has(name)) {
        const JsonNode o = overrides->at(name);
        o.require_object();
        if (o.has("preset")) {
          base = o.raw();  // a preset replaces what the file says
        } else {
          base.merge_patch(o.raw());
        }
        path = o.path();
      }
      Material m = material(JsonNode(base, file, path));
      m.name = name;
      parts.push_back(std::move(m));
    }
    model_mesh = nullptr;
    s.material = std::move(parts.front());
    for (std::size_t k = 1; k < parts.size(); ++k) s.further_parts.push_back(std::move(parts[k]));
  }

  static std::string join_names(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
    return out;
  }

  Light light(const JsonNode& n) const {
    const std::string type = n.at("type").as_enum({"directional", "point", "environment"});
    Light result;
    if (type == "directional") {
      DirectionalLight d;
      d.to_light = n.at("to_light").as_direction();
      d.irradiance = n.color_or("irradiance", d.irradiance, NumberRange::non_negative());
      result = d;
    } else if (type == "point") {
      PointLight p;
      p.position = n.at("position").as_vec3();
      p.intensity = n.color_or("intensity", p.intensity, NumberRange::non_negative());
      result = p;
    } else {
      EnvironmentLight e;
      const bool has_file = n.has("file"), has_builtin = n.has("builtin");
      if (has_file == has_builtin) n.fail(has_file ? "expected one of 'file' or 'builtin', got both" : "expected 'file' (an .hdr or .exr image) or 'builtin' (\"sky\" or \"studio\")");
      const std::string mapping = n.enum_or("mapping", "latlong", {"latlong", "angular"});
      const double rotation = n.number_or("rotation_deg", 0.0);
      const double intensity = n.number_or("intensity", 1.0, NumberRange::non_negative());
      // The lookup pyramid is cached (core/cache.h) by what it is made from: the probe file's
      // bytes or the built-in's parameters, the mapping and the intensity (the rotation applies
      // at lookup). The views of a batch decode and resample a probe once; with a cache folder,
      // other processes need not even load the image codec. A failed check is never cached.
      CacheKeyBuilder key("environment-pyramid", 1);
      key.add(mapping).add(intensity);
      bool cacheable = true;
      std::function<Image()> load;
      if (has_file) {
        if (n.has("to_sun")) n.at("to_sun").fail("'to_sun' applies only to the built-in sky (\"builtin\": \"sky\"), not to an image");
        const std::string named = resolve(n.at("file").as_string());
        std::error_code ec;
        cacheable = std::filesystem::is_regular_file(named, ec) && key.add_file_contents(named);
        e.source = named;
        load = [&] {
          Image img = read_named_image(n.at("file"), e.source, ImageSizeLimit{});
          if (mapping == "latlong" && img.width() != 2 * img.height())
            n.at("file").fail("a lat-long map must be twice as wide as it is high; '" + e.source + "' is " +
                              std::to_string(img.width()) + "x" + std::to_string(img.height()) + " (is it an angular map? say \"mapping\": \"angular\")");
          if (mapping == "angular" && img.width() != img.height())
            n.at("file").fail("an angular map must be square; '" + e.source + "' is " + std::to_string(img.width()) + "x" +
                              std::to_string(img.height()));
          for (float v : img.data())
            if (!std::isfinite(v) || v < 0) n.at("file").fail("expected non-negative finite radiance in '" + e.source + "'");
          return img;
        };
      } else {
        const std::string builtin = n.at("builtin").as_enum({"sky", "studio"});
        if (mapping != "latlong") n.at("mapping").fail("built-in environments are lat-long");
        {
          // Made at 512 x 256 texels, 4 x 4 samples each (about 0.2 s on the reference machine).
          JobEstimate job;
          job.add("the built-in " + builtin, 512.0 * 256 * 3 * sizeof(float), kBuiltinEnvironmentSeconds,
                  "use a directional light or a light-probe file");
          enforce_budget(job, file, n.path());
        }
        key.add(builtin);
        if (builtin == "sky") {
          SkyParams sky;
          if (const auto sun = n.get("to_sun")) sky.to_sun = sun->as_direction();
          key.add(&sky.to_sun, sizeof sky.to_sun);
          load = [sky] { return make_sky_image(sky); };
        } else {
          if (n.has("to_sun"))
            n.at("to_sun").fail("'to_sun' applies only to the built-in sky; the studio's soft boxes stay where they are "
                                "(turn the whole studio with 'rotation_deg')");
          load = [] { return make_studio_image(); };
        }
        e.source = "builtin:" + builtin;
      }
      auto make = [&] {
        Image img = load();
        if (img.channels() < 3) {
          Image rgb = Image::rgb(img.width(), img.height());
          for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) rgb.set_rgb(x, y, img.rgb_at(x, y));
          img = std::move(rgb);
        }
        return EnvironmentMap(img, mapping == "latlong" ? EnvMapping::latlong : EnvMapping::angular, 0, intensity).pyramid();
      };
      e.map = std::make_shared<EnvironmentMap>(cacheable ? cached_images(key.key(), make) : make(), rotation);
      result = e;
    }
    n.finish();
    return result;
  }

  RenderSettings render(const JsonNode& n) const {
    RenderSettings r;
    if (const auto e = n.get("exposure")) {
      if (e->raw().is_string()) e->as_enum({"auto"});
      else r.exposure = e->as_number(NumberRange::positive());
    }
    r.supersample = n.int_or("supersample", 1, 1, 16);
    n.finish();
    return r;
  }

  Scene scene(const nlohmann::json& root) {
    const JsonNode n(root, file, "");
    n.require_object();
    Scene s;
    s.file = file;
    s.base_dir = base_dir;
    std::optional<double> frame_margin;
    s.camera = camera(n.at("camera"), frame_margin);
    const auto from_file = n.at("camera").get("from_file");
    std::shared_ptr<TriangleMesh> mesh;
    s.object = object(n.at("object"), mesh);
    materials(n, mesh, s);
    if (from_file) {
      if (!mesh) from_file->fail("'from_file' names a camera of the model file; this object is not read from one");
      if (frame_margin) n.at("camera").at("frame").fail("expected 'frame' or 'from_file', not both");
      camera_from_file(s.camera, *mesh, *from_file);
    }
    if (frame_margin) frame_camera(s.camera, s.object, *frame_margin);
    const JsonNode lights = n.at("lights");
    if (lights.size() == 0) lights.fail("expected at least one light");
    for (const JsonNode& l : lights.elements()) s.lights.push_back(light(l));
    if (const auto r = n.get("render")) s.render = render(*r);
    if (const auto a = n.get("analysis")) analysis_table().read(*a, s.analysis);
    if (const auto st = n.get("style")) {
      st->require_object();
      s.style = st->raw();
    }
    if (const auto seed = n.get("seed")) s.seed = seed->as_uint64();
    n.finish();
    return s;
  }
};

}  // namespace

Scene load_scene_json(const std::string& text, const std::string& file_label, const std::string& base_dir) {
  const nlohmann::json root = parse_json_text(text, file_label);
  return Reader{file_label, base_dir, nullptr, "", {}}.scene(root);
}

Scene load_scene(const std::string& path) {
  const nlohmann::json root = parse_json_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return Reader{path, dir, nullptr, "", {}}.scene(root);
}

}  // namespace inkmat
