// The single-pass ray tracer of paper §4.1: one primary ray per pixel (k x k stratified rays
// for the photoreal image when asked), no recursion, no shadows (the paper's scenes are one
// convex-ish object; see docs/ARCHITECTURE.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>
#include <inkmat/render/env_lighting.h>
#include <inkmat/render/gbuffer.h>

namespace inkmat {

std::vector<std::pair<std::string, const Image*>> GBuffer::named() const {
  return {{"mask", &mask},
          {"depth", &depth},
          {"uv", &uv},
          {"normal_geometric", &normal_geometric},
          {"normal_shading", &normal_shading},
          {"tone", &tone},
          {"specular_textured", &specular_textured},
          {"specular_untextured", &specular_untextured},
          {"photoreal", &photoreal},
          {"material_id", &material_id}};
}

namespace {

double hash01(std::uint64_t a, std::uint64_t b) { return unit_double(mix64(a ^ mix64(b))); }

// Reflected radiance split into the part that scales with the diffuse albedo and the lobes.
struct Reflected {
  Vec3 irradiance;  // W/m^2 arriving, cosine-weighted (diffuse radiance = rho_d/pi * this)
  Vec3 lobes;       // radiance reflected by the specular lobes
};

class Shader {
 public:
  Shader(const Scene& scene, const Material& material) : scene_(scene), brdf_(material.brdf) {
    const Camera& cam = scene.camera;
    std::optional<Vec3> fixed_view;
    if (cam.projection == Camera::Projection::orthographic) fixed_view = cam.back();
    for (const auto& light : scene.lights)
      if (const auto* env = std::get_if<EnvironmentLight>(&light))
        envs_.push_back(std::make_unique<EnvironmentIntegrator>(
            env->map, brdf_, fixed_view, cam.right(), cam.true_up(),
            fixed_view ? std::nullopt : std::optional<Vec3>(cam.back())));
  }

  Reflected shade(const Vec3& n, const Vec3& wo, const Vec3& position) const {
    Reflected r;
    for (const auto& env : envs_) {
      r.irradiance += env->irradiance(n);
      if (brdf_.has_lobes()) r.lobes += env->lobe_radiance(n, wo);
    }
    for (const auto& light : scene_.lights) {
      Vec3 to_light, e;
      if (const auto* d = std::get_if<DirectionalLight>(&light)) {
        to_light = d->to_light;
        e = d->irradiance;
      } else if (const auto* p = std::get_if<PointLight>(&light)) {
        const Vec3 v = p->position - position;
        const double d2 = dot(v, v);
        if (d2 <= 0) continue;
        to_light = v / std::sqrt(d2);
        e = p->intensity / d2;
      } else {
        continue;
      }
      const double c = dot(n, to_light);
      if (c <= 0) continue;
      r.irradiance += e * c;
      for (const auto& lobe : brdf_.lobes()) r.lobes += mul(lobe.scaled_power(dot(to_light, lobe.axis_world(n, wo))), e) * c;
    }
    return r;
  }

  Vec3 background(const Vec3& dir) const {
    Vec3 sum;
    for (const auto& light : scene_.lights)
      if (const auto* env = std::get_if<EnvironmentLight>(&light)) sum += env->map->radiance(dir);
    return sum;
  }

 private:
  const Scene& scene_;
  const LafortuneBrdf& brdf_;
  std::vector<std::unique_ptr<EnvironmentIntegrator>> envs_;
};

class Tracer {
 public:
  explicit Tracer(const Scene& scene) {
    if (const auto* m = std::get_if<MeshObject>(&scene.object.shape)) mesh_ = std::make_unique<MeshIntersector>(m->mesh);
    else sphere_ = std::get<Sphere>(scene.object.shape);
  }
  std::optional<SurfaceHit> trace(const Ray& ray) const { return mesh_ ? mesh_->intersect(ray) : intersect(sphere_, ray); }

 private:
  Sphere sphere_;
  std::unique_ptr<MeshIntersector> mesh_;
};

struct SurfaceSample {
  Vec3 geometric, shading;  // world space unit normals
  Vec3 albedo;              // rho_d times the diffuse map
};

SurfaceSample surface(const Material& m, const SurfaceHit& hit) {
  SurfaceSample s;
  s.geometric = hit.normal;
  s.shading = hit.normal;
  const double u = hit.u * m.uv_scale_u, v = hit.v * m.uv_scale_v;
  if (m.normal_map) {
    const Vec3 t = m.normal_map->sample_rgb_wrap(u, v);
    const Vec3 n = normalize(hit.tangent * t.x + hit.bitangent * t.y + hit.normal * t.z);
    if (length(n) > 0) s.shading = n;
  }
  s.albedo = m.brdf.rho_d();
  if (m.diffuse_map) s.albedo = mul(s.albedo, m.diffuse_map->sample_rgb_wrap(u, v));
  return s;
}

// The luminance of a pixel as the float image stores it, whether or not it is stored: the
// automatic exposure must not depend on which maps a render keeps. Not inlined: inlined into
// the render loop, GCC 12 at -O3 gave values one float step off in some pixels (cause not
// found), and the exposure then differed from the one computed from the stored image.
[[gnu::noinline]] float stored_luminance(float r, float g, float b) { return static_cast<float>(luminance(Vec3{r, g, b})); }

constexpr double kDiffuseWhite = 0.8;  // tone of the brightest diffuse light under automatic exposure

/// One thread's values, alone on its cache lines: the threads append to their lists at every
/// pixel, and two lists' ends on one line made the cores trade it at each append (8% of a
/// 4096² render).
struct alignas(64) ThreadValues {
  std::vector<float> values;
};

/// The p-quantile of the values of all the lists, merged into the first (which has the
/// room: each was reserved for every pixel), the others freed as they are.
double percentile(std::vector<ThreadValues> parts, double p) {
  if (parts.empty()) return 0;
  std::vector<float>& values = parts.front().values;
  for (std::size_t k = 1; k < parts.size(); ++k) {
    values.insert(values.end(), parts[k].values.begin(), parts[k].values.end());
    std::vector<float>().swap(parts[k].values);
  }
  if (values.empty()) return 0;
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

}  // namespace

GBuffer render_gbuffer(const Scene& scene, const RenderOptions& options) {
  NullProgress null_progress;
  Progress& progress = options.progress ? *options.progress : null_progress;
  const Camera& cam = scene.camera;
  const int W = cam.width, H = cam.height;
  const int k = options.supersample > 0 ? options.supersample : scene.render.supersample;

  StageTimer timer(options.timings);
  progress.report("preparing lighting", 0.0);
  const Tracer tracer(scene);
  // One shader per part: each precomputes the environment's lighting for its own BRDF.
  std::vector<std::unique_ptr<Shader>> shaders;
  for (std::size_t part = 0; part < scene.part_count(); ++part) shaders.push_back(std::make_unique<Shader>(scene, scene.part(part)));
  const Shader& background = *shaders.front();
  // A hit's part, held to the parts there are (a mesh not made by the scene reader has one).
  const auto part_of = [&](const SurfaceHit& h) { return h.part < shaders.size() ? h.part : 0u; };
  progress.report("preparing lighting", 1.0);
  timer.lap("render: lighting precomputation");

  const bool all = options.maps == GBufferMaps::all;
  const bool photoreal = options.maps != GBufferMaps::drawing;
  GBuffer g;
  g.mask = Image::gray(W, H);
  g.uv = Image(W, H, {"U", "V"});
  g.normal_geometric = Image(W, H, {"X", "Y", "Z"});
  g.tone = Image::gray(W, H, 1.0f);  // the raw tone until the exposure is known
  g.specular_textured = Image::gray(W, H);
  g.specular_untextured = Image::gray(W, H);
  if (all || scene.part_count() > 1) g.material_id = Image::gray(W, H);
  if (all) {
    g.depth = Image::gray(W, H);
    g.normal_shading = Image(W, H, {"X", "Y", "Z"});
  }
  if (photoreal) g.photoreal = Image::rgb(W, H);
  // The object's photoreal and diffusely reflected luminances, for the exposure, collected per
  // thread: a percentile does not depend on the order of its values.
  const bool automatic_exposure = !scene.render.exposure;
  std::vector<ThreadValues> photo_lums(automatic_exposure ? thread_slot_count() : 0);
  std::vector<ThreadValues> diffuse_lums(photo_lums.size());
  // Room for every pixel in each: reserved address space, resident only as far as written, and
  // never copied as it grows (the lists are up to 8 bytes an object pixel).
  for (std::size_t t = 0; t < photo_lums.size(); ++t) {
    photo_lums[t].values.reserve(g.mask.pixel_count());
    diffuse_lums[t].values.reserve(g.mask.pixel_count());
  }

  const Camera::Rays rays = cam.rays();
  const Vec3 view_axis = -rays.back;
  ProgressCounter counter(progress, "rendering", static_cast<std::size_t>(H));
  parallel_for_rows(H, 4, [&](int y0, int y1, int thread) {
    for (int y = y0; y < y1; ++y) {
      for (int x = 0; x < W; ++x) {
        const Ray ray = rays.ray(x + 0.5, y + 0.5);
        const auto hit = tracer.trace(ray);
        Vec3 photo;
        if (hit) {
          const std::uint32_t part = part_of(*hit);
          const Shader& shader = *shaders[part];
          const SurfaceSample s = surface(scene.part(part), *hit);
          const Vec3 wo = -ray.direction;
          const Reflected rg = shader.shade(s.geometric, wo, hit->position);
          // Without a normal map the two normals are one: shade once.
          const Reflected rs = s.shading == s.geometric ? rg : shader.shade(s.shading, wo, hit->position);
          g.mask.at(x, y) = 1;
          if (!g.material_id.empty()) g.material_id.at(x, y) = static_cast<float>(part);
          if (all) g.depth.at(x, y) = static_cast<float>(dot(hit->position - cam.eye, view_axis));
          g.uv.at(x, y, 0) = static_cast<float>(hit->u);
          g.uv.at(x, y, 1) = static_cast<float>(hit->v);
          const Vec3 ng = rays.to_camera(s.geometric);
          for (int c = 0; c < 3; ++c) g.normal_geometric.at(x, y, c) = static_cast<float>(ng[c]);
          if (all) {
            const Vec3 ns = rays.to_camera(s.shading);
            for (int c = 0; c < 3; ++c) g.normal_shading.at(x, y, c) = static_cast<float>(ns[c]);
          }
          g.tone.at(x, y) = static_cast<float>(luminance(mul(s.albedo, rg.irradiance) / kPi + rg.lobes));
          g.specular_untextured.at(x, y) = static_cast<float>(luminance(rg.lobes));
          g.specular_textured.at(x, y) = static_cast<float>(luminance(rs.lobes));
          photo = mul(s.albedo, rs.irradiance) / kPi + rs.lobes;
          if (automatic_exposure)
            diffuse_lums[static_cast<std::size_t>(thread)].values.push_back(static_cast<float>(luminance(mul(s.albedo, rs.irradiance) / kPi)));
        } else if (photoreal) {
          photo = background.background(ray.direction);
        }
        // The exposure reads the centre ray's photoreal luminance whatever k is, so that a
        // scene's maps, and its drawing, are the same with the photoreal image supersampled
        // (gallery, photoreal) or not (render, batch).
        if (hit && automatic_exposure)
          photo_lums[static_cast<std::size_t>(thread)].values.push_back(
              stored_luminance(static_cast<float>(photo.x), static_cast<float>(photo.y), static_cast<float>(photo.z)));
        if (k > 1 && photoreal) {
          // Stratified k x k jittered rays for the image; the centre ray above feeds the
          // G-buffer and the exposure.
          photo = {};
          const std::uint64_t pixel = (static_cast<std::uint64_t>(y) << 32) | static_cast<std::uint32_t>(x);
          for (int j = 0; j < k * k; ++j) {
            const double jx = ((j % k) + hash01(scene.seed * 2 + 1, pixel * 64 + static_cast<std::uint64_t>(j) * 2)) / k;
            const double jy = ((j / k) + hash01(scene.seed * 2 + 1, pixel * 64 + static_cast<std::uint64_t>(j) * 2 + 1)) / k;
            const Ray r = rays.ray(x + jx, y + jy);
            if (const auto h = tracer.trace(r)) {
              const std::uint32_t part = part_of(*h);
              const SurfaceSample s = surface(scene.part(part), *h);
              const Reflected rs = shaders[part]->shade(s.shading, -r.direction, h->position);
              photo += mul(s.albedo, rs.irradiance) / kPi + rs.lobes;
            } else {
              photo += background.background(r.direction);
            }
          }
          photo = photo / static_cast<double>(k * k);
        }
        if (photoreal) g.photoreal.set_rgb(x, y, photo);
      }
      counter.add(1);
    }
  });
  counter.done();
  timer.lap("render: ray tracing and shading");

  // One exposure for every map (docs/ARCHITECTURE.md, "Exposure"): the 99.5th percentile of
  // the diffusely reflected luminance maps to 0.8, or the 95th percentile of the photoreal
  // luminance to 1, whichever needs the smaller exposure. The first keeps a matte object's
  // shading in range and leaves headroom so that highlights stay the only paper-white; the
  // second keeps a mirror-like object (little diffuse light) from going black, while a small
  // sun highlight, which a drawing leaves white anyway, does not darken everything else.
  if (!automatic_exposure) {
    g.exposure = *scene.render.exposure;
  } else {
    // The two percentiles on the two cores (each a selection over every object pixel).
    double diffuse_p = 0, photo_p = 0;
    parallel_invoke([&] { diffuse_p = percentile(std::move(diffuse_lums), 0.995); },
                    [&] { photo_p = percentile(std::move(photo_lums), 0.95); });
    const double p = std::max(diffuse_p / kDiffuseWhite, photo_p);
    g.exposure = p > 0 ? 1.0 / p : 1.0;
  }
  const auto e = static_cast<float>(g.exposure);
  const std::size_t count = g.tone.pixel_count();
  parallel_for(count, 1 << 16, [&](std::size_t b, std::size_t end, int) {
    if (photoreal)
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = b; i < end; ++i) g.photoreal.plane(c)[i] *= e;
    for (std::size_t i = b; i < end; ++i) {
      g.specular_textured.data()[i] *= e;
      g.specular_untextured.data()[i] *= e;
      if (g.mask.data()[i] > 0) g.tone.data()[i] = std::clamp(g.tone.data()[i] * e, 0.0f, 1.0f);
    }
  });
  timer.lap("render: exposure");
  return g;
}

}  // namespace inkmat
