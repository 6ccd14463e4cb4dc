#include <inkmat/scene/builtin_meshes.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

namespace inkmat {

namespace {


using Surface = std::function<Vec3(double s, double t)>;  // s, t in [0, 1]

struct Grid {
  int segments_s, segments_t;  // quads along s and t
  double repeats_u, repeats_v; // texture units over the whole of s and of t
};

Vec3 rotate_x(const Vec3& p, double deg) {
  const double a = deg * kPi / 180, c = std::cos(a), s = std::sin(a);
  return {p.x, c * p.y - s * p.z, s * p.y + c * p.z};
}

/// Mean length of the surface's curves of constant t (along s), or of constant s (along t).
double mean_curve_length(const Surface& f, bool along_s) {
  double total = 0;
  const int curves = 16, steps = 256;
  for (int c = 0; c < curves; ++c) {
    const double fixed = (c + 0.5) / curves;
    Vec3 prev = along_s ? f(0, fixed) : f(fixed, 0);
    for (int i = 1; i <= steps; ++i) {
      const double x = static_cast<double>(i) / steps;
      const Vec3 p = along_s ? f(x, fixed) : f(fixed, x);
      total += length(p - prev);
      prev = p;
    }
  }
  return total / curves;
}

/// Texture units over a parameter: the sphere's density (2 pi per unit of u, pi per unit of
/// v), rounded to whole repeats where the surface closes on itself so that no seam shows.
double repeats(double curve_length, double per_unit, bool closed) {
  const double r = curve_length / per_unit;
  return closed ? std::max(1.0, std::round(r)) : r;
}

/// Triangulates the surface on a (segments_s + 1) x (segments_t + 1) vertex grid. Seam
/// vertices are duplicated (their UVs differ) but share the analytic normal, so nothing creases.
TriangleMesh tessellate(const Surface& f, const Grid& grid) {
  TriangleMesh m;
  const int ns = grid.segments_s, nt = grid.segments_t;
  const double h = 1e-5;
  for (int j = 0; j <= nt; ++j) {
    for (int i = 0; i <= ns; ++i) {
      const double s = static_cast<double>(i) / ns, t = static_cast<double>(j) / nt;
      // Derivatives are taken a little inside the ends, where a pole would make them vanish.
      const double sd = std::clamp(s, 1e-3, 1 - 1e-3), td = std::clamp(t, 1e-3, 1 - 1e-3);
      const Vec3 ps = (f(sd + h, td) - f(sd - h, td)) / (2 * h);
      const Vec3 pt = (f(sd, td + h) - f(sd, td - h)) / (2 * h);
      const Vec3 n = normalize(cross(ps, pt));
      m.positions.push_back(f(s, t));
      m.normals.push_back(n);
      m.us.push_back(s * grid.repeats_u);
      m.vs.push_back(t * grid.repeats_v);
      const Vec3 tangent = normalize(ps - n * dot(n, ps));
      m.tangents.push_back(tangent);
      m.tangent_signs.push_back(dot(cross(n, tangent), pt) < 0 ? -1.0 : 1.0);
    }
  }
  const auto index = [&](int i, int j) { return static_cast<std::uint32_t>(j * (ns + 1) + i); };
  for (int j = 0; j < nt; ++j) {
    for (int i = 0; i < ns; ++i) {
      m.indices.insert(m.indices.end(), {index(i, j), index(i + 1, j), index(i + 1, j + 1)});
      m.indices.insert(m.indices.end(), {index(i, j), index(i + 1, j + 1), index(i, j + 1)});
    }
  }
  // The parametrisations do not all run the same way round: make the normals point outwards
  // (positive enclosed volume by the divergence theorem) and the winding agree with them.
  double volume = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    const Vec3& a = m.positions[m.indices[k]];
    const Vec3& b = m.positions[m.indices[k + 1]];
    const Vec3& c = m.positions[m.indices[k + 2]];
    volume += dot(a, cross(b, c));
  }
  if (volume < 0)
    for (std::size_t k = 0; k < m.indices.size(); k += 3) std::swap(m.indices[k + 1], m.indices[k + 2]);
  double agreement = 0;
  for (std::size_t k = 0; k < m.indices.size(); k += 3) {
    const Vec3& a = m.positions[m.indices[k]];
    agreement += dot(cross(m.positions[m.indices[k + 1]] - a, m.positions[m.indices[k + 2]] - a), m.normals[m.indices[k]]);
  }
  if (agreement < 0) {
    // The analytic normals point inwards: flip them (and so the bitangents).
    for (std::size_t v = 0; v < m.normals.size(); ++v) {
      m.normals[v] = -m.normals[v];
      m.tangent_signs[v] = -m.tangent_signs[v];
    }
  }
  m.triangle_materials.assign(m.triangle_count(), 0);  // one part, its material the scene's
  m.materials.push_back(MeshMaterial{});
  return m;
}

TriangleMesh torus() {
  const double major = 0.7, minor = 0.3;
  const Surface f = [=](double s, double t) {
    const double a = 2 * kPi * s, b = 2 * kPi * t;
    const double r = major + minor * std::cos(b);
    // Ring in the xz plane, tilted 55 degrees towards a camera on +z so that the hole shows.
    return rotate_x({r * std::cos(a), minor * std::sin(b), -r * std::sin(a)}, 55);
  };
  return tessellate(f, {192, 64, repeats(mean_curve_length(f, true), 2 * kPi, true),
                        repeats(mean_curve_length(f, false), kPi, true)});
}

TriangleMesh vase() {
  // Profile radius along the height, from the foot (t = 0) to the lip (t = 1); both ends close
  // to a point so the solid has no hole. A belly, a waist and a flared lip give the shape
  // changes of curvature that a drawing must show.
  const auto radius = [](double t) {
    const double belly = 0.33 * std::exp(-std::pow((t - 0.38) / 0.3, 2));
    const double lip = 0.15 * std::exp(-std::pow((t - 0.95) / 0.08, 2));
    // The last 3% at either end rounds over into a flat foot and a flat mouth (a quarter ellipse).
    const double edge = std::min(t, 1 - t) / 0.03;
    const double closing = edge >= 1 ? 1 : std::sqrt(std::max(0.0, 1 - (1 - edge) * (1 - edge)));
    return (0.18 + belly + lip) * closing;
  };
  const Surface f = [=](double s, double t) {
    const double a = 2 * kPi * s, r = radius(t);
    return Vec3{r * std::sin(a), -0.95 + 1.9 * t, r * std::cos(a)};
  };
  return tessellate(f, {160, 160, repeats(mean_curve_length(f, true), 2 * kPi, true),
                        repeats(mean_curve_length(f, false), kPi, false)});
}

TriangleMesh knot() {
  // (p, q) = (2, 3) torus knot, scaled to fit [-1, 1] with its tube, and a Frenet frame along
  // it (its curvature never vanishes, so the frame is smooth and closes on itself).
  const double scale = 0.82 / 3, tube = 0.16;  // the curve reaches radius 3: 0.82 + 0.16 < 1
  const auto curve = [=](double phi) {
    const double r = 2 + std::cos(3 * phi);
    return rotate_x(Vec3{r * std::cos(2 * phi), r * std::sin(2 * phi), -std::sin(3 * phi)} * scale, -20);
  };
  const Surface f = [=](double s, double t) {
    const double phi = 2 * kPi * s, th = 2 * kPi * t, h = 1e-4;
    const Vec3 c = curve(phi);
    const Vec3 d1 = (curve(phi + h) - curve(phi - h)) / (2 * h);
    const Vec3 d2 = (curve(phi + h) - c * 2 + curve(phi - h)) / (h * h);
    const Vec3 tangent = normalize(d1);
    const Vec3 normal = normalize(d2 - tangent * dot(d2, tangent));
    const Vec3 binormal = cross(tangent, normal);
    return c + (normal * std::cos(th) + binormal * std::sin(th)) * tube;
  };
  return tessellate(f, {384, 48, repeats(mean_curve_length(f, true), 2 * kPi, true),
                        repeats(mean_curve_length(f, false), kPi, true)});
}

}  // namespace

std::vector<std::string> builtin_mesh_names() { return {"torus", "vase", "knot"}; }

TriangleMesh make_builtin_mesh(const std::string& name) {
  if (name == "torus") return torus();
  if (name == "vase") return vase();
  if (name == "knot") return knot();
  throw std::invalid_argument("unknown built-in mesh '" + name + "'");
}

}  // namespace inkmat
