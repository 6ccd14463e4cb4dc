#include <inkmat/scene/mesh.h>

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <embree3/rtcore.h>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>

namespace inkmat {

namespace {

// ---------------------------------------------------------------------------------------------
// Building the mesh.
// ---------------------------------------------------------------------------------------------

/// Welding's table: open addressing over source vertex indices, each slot the first source
/// vertex of its class (+1; 0 is empty), hashed and compared through `key(i)`, an array of
/// doubles. Twice the vertices in slots, so it never fills. (std::unordered_map of the keys
/// themselves took 0.5 s and 200 MB for a million triangles, whose OBJ Assimp unindexes.)
template <std::size_t N, typename Key>
class Welder {
 public:
  Welder(std::size_t vertices, Key key) : key_(std::move(key)) {
    std::size_t capacity = 16;
    while (capacity < 2 * vertices) capacity <<= 1;
    slots_.assign(capacity, 0);
    mask_ = capacity - 1;
  }
  /// The first source vertex equal to source vertex i (i itself where it is the first).
  std::uint32_t first_equal(std::uint32_t i) {
    const std::array<double, N> k = key_(i);
    for (std::size_t h = hash(k) & mask_;; h = (h + 1) & mask_) {
      const std::uint32_t slot = slots_[h];
      if (slot == 0) {
        slots_[h] = i + 1;
        return i;
      }
      if (key_(slot - 1) == k) return slot - 1;
    }
  }

 private:
  static std::size_t hash(const std::array<double, N>& k) {
    std::uint64_t h = 0x9E3779B97F4A7C15ull;
    for (const double x : k) h = (h ^ std::bit_cast<std::uint64_t>(x)) * 0xBF58476D1CE4E5B9ull;  // keys hold +0 for -0
    return static_cast<std::size_t>(h ^ (h >> 31));
  }
  Key key_;
  std::vector<std::uint32_t> slots_;
  std::size_t mask_ = 0;
};

/// Sphere mapping of geometry.h about `centre`.
void spherical_uv(const Vec3& p, const Vec3& centre, double& u, double& v) {
  const Vec3 d = normalize(p - centre);
  if (!(length(d) > 0.5)) {
    u = v = 0.5;
    return;
  }
  u = 0.5 + std::atan2(d.x, d.z) / (2 * kPi);
  v = 0.5 + std::asin(std::clamp(d.y, -1.0, 1.0)) / kPi;
}

/// Unwraps automatic u's across the longitude seam so that a triangle spanning it does not
/// interpolate through the whole texture: u's more than 0.5 apart are brought together by +1.
void unwrap_seam(std::array<double, 3>& u) {
  const double lo = std::min({u[0], u[1], u[2]});
  const double hi = std::max({u[0], u[1], u[2]});
  if (hi - lo <= 0.5) return;
  for (double& x : u)
    if (x < 0.5) x += 1.0;
}

Vec3 orthogonal_tangent(const Vec3& t, const Vec3& n) {
  const Vec3 g = t - n * dot(n, t);
  const double len = length(g);
  if (len > 1e-12 * std::max(1.0, length(t)) && std::isfinite(len)) return g / len;
  return Frame::around(n).t;
}

/// A triangle counts as zero-area when its sine is at rounding level.
bool degenerate_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1 = b - a, e2 = c - a;
  const double cr = length(cross(e1, e2));
  return !(cr > 1e-12 * length(e1) * length(e2));
}

}  // namespace

TriangleMesh build_mesh(const std::string& path, MeshSource source) {
  const std::size_t nv = source.positions.size();
  const bool file_normals = !source.normals.empty();
  const bool file_uvs = !source.us.empty();
  if ((file_normals && source.normals.size() != nv) || (file_uvs && (source.us.size() != nv || source.vs.size() != nv)) ||
      source.indices.size() % 3 != 0 || source.triangle_materials.size() != source.indices.size() / 3) {
    throw InputError(path, "", "inconsistent vertex or face arrays");
  }
  if (source.indices.empty()) throw InputError(path, "", "the mesh has no triangles");
  if (source.materials.empty()) source.materials.push_back(MeshMaterial{});
  for (const std::uint32_t i : source.indices)
    if (i >= nv) throw InputError(path, "", "face vertex index " + std::to_string(i + 1) + " is out of range");
  for (const std::uint32_t m : source.triangle_materials)
    if (m >= source.materials.size()) throw InputError(path, "", "material index " + std::to_string(m) + " is out of range");

  // Weld: one output vertex per distinct (position, file normal, file UV), and one position id
  // per distinct position, over which the smooth normals are summed (so UV seams and the
  // boundaries between a file's meshes do not crease them).
  TriangleMesh mesh;
  mesh.automatic_normals = !file_normals;
  mesh.automatic_uvs = !file_uvs;
  // Every used source vertex is checked once, in the order the triangles first use them.
  std::vector<std::uint32_t> vertex_of(nv, std::numeric_limits<std::uint32_t>::max());  // source -> output
  for (const std::uint32_t i : source.indices) {
    if (vertex_of[i] != std::numeric_limits<std::uint32_t>::max()) continue;
    vertex_of[i] = 0;
    const Vec3& p = source.positions[i];
    if (!all_finite(p)) throw InputError(path, "", "non-finite vertex coordinate (vertex " + std::to_string(i + 1) + ")");
    if (!(std::fabs(p.x) <= kMaxPositionMagnitude && std::fabs(p.y) <= kMaxPositionMagnitude &&
          std::fabs(p.z) <= kMaxPositionMagnitude)) {
      throw InputError(path, "", "vertex " + std::to_string(i + 1) +
                                     " is too far out (at most 1e18 in magnitude, the ray tracer's range)");
    }
    if (file_normals && !all_finite(source.normals[i]))
      throw InputError(path, "", "non-finite normal (vertex " + std::to_string(i + 1) + ")");
    if (file_uvs && (!std::isfinite(source.us[i]) || !std::isfinite(source.vs[i])))
      throw InputError(path, "", "non-finite texture coordinate (vertex " + std::to_string(i + 1) + ")");
  }
  const auto vertex_key = [&](std::uint32_t i) {
    const Vec3& p = source.positions[i];
    const Vec3 n = file_normals ? source.normals[i] : Vec3{};
    const double u = file_uvs ? source.us[i] : 0, v = file_uvs ? source.vs[i] : 0;
    return std::array<double, 8>{p.x == 0 ? 0.0 : p.x, p.y == 0 ? 0.0 : p.y, p.z == 0 ? 0.0 : p.z, n.x == 0 ? 0.0 : n.x,
                                 n.y == 0 ? 0.0 : n.y, n.z == 0 ? 0.0 : n.z, u == 0 ? 0.0 : u, v == 0 ? 0.0 : v};
  };
  const auto position_key = [&](std::uint32_t i) {
    const Vec3& p = source.positions[i];
    return std::array<double, 3>{p.x == 0 ? 0.0 : p.x, p.y == 0 ? 0.0 : p.y, p.z == 0 ? 0.0 : p.z};
  };
  Welder<8, decltype(vertex_key)> vertices(nv, vertex_key);
  Welder<3, decltype(position_key)> positions(nv, position_key);
  std::vector<std::uint32_t> position_id(nv, std::numeric_limits<std::uint32_t>::max());  // per source position class
  std::vector<std::uint32_t> position_of;  // per output vertex: its position id
  std::vector<Vec3> file_normal;
  std::vector<double> file_u, file_v;
  std::size_t position_count = 0;
  std::fill(vertex_of.begin(), vertex_of.end(), std::numeric_limits<std::uint32_t>::max());
  for (const std::uint32_t i : source.indices) {
    if (vertex_of[i] != std::numeric_limits<std::uint32_t>::max()) continue;
    const std::uint32_t first = vertices.first_equal(i);
    if (first != i) {
      vertex_of[i] = vertex_of[first];
      continue;
    }
    const std::uint32_t first_position = positions.first_equal(i);
    if (position_id[first_position] == std::numeric_limits<std::uint32_t>::max())
      position_id[first_position] = static_cast<std::uint32_t>(position_count++);
    vertex_of[i] = static_cast<std::uint32_t>(mesh.positions.size());
    position_of.push_back(position_id[first_position]);
    mesh.positions.push_back(source.positions[i]);
    file_normal.push_back(file_normals ? source.normals[i] : Vec3{});
    file_u.push_back(file_uvs ? source.us[i] : 0);
    file_v.push_back(file_uvs ? source.vs[i] : 0);
  }
  mesh.indices.reserve(source.indices.size());
  for (const std::uint32_t i : source.indices) mesh.indices.push_back(vertex_of[i]);
  // Only the materials some triangle uses are kept (glTF files come with Assimp's default
  // material besides their own), in the file's order.
  std::vector<std::uint32_t> kept_as(source.materials.size(), std::numeric_limits<std::uint32_t>::max());
  for (const std::uint32_t k : source.triangle_materials) kept_as[k] = 0;
  for (std::size_t k = 0; k < source.materials.size(); ++k) {
    if (kept_as[k] == 0) {
      kept_as[k] = static_cast<std::uint32_t>(mesh.materials.size());
      mesh.materials.push_back(std::move(source.materials[k]));
    }
  }
  mesh.triangle_materials.reserve(source.triangle_materials.size());
  for (const std::uint32_t k : source.triangle_materials) mesh.triangle_materials.push_back(kept_as[k]);
  mesh.embedded_textures = std::move(source.embedded_textures);
  mesh.cameras = std::move(source.cameras);
  const std::size_t vertex_count = mesh.positions.size();
  const std::size_t tri_count = mesh.indices.size() / 3;

  // Smooth area-weighted normals per position; the cross product's length is twice the area,
  // which is the weight.
  std::vector<Vec3> smooth(position_count);
  std::vector<Vec3> best_face(position_count);  // fallback where the sum cancels
  std::vector<double> best_area(position_count, 0.0);
  bool any_area = false;
  for (std::size_t t = 0; t < tri_count; ++t) {
    const std::uint32_t* idx = &mesh.indices[3 * t];
    const Vec3& a = mesh.positions[idx[0]];
    const Vec3& b = mesh.positions[idx[1]];
    const Vec3& c = mesh.positions[idx[2]];
    if (degenerate_triangle(a, b, c)) continue;
    any_area = true;
    const Vec3 w = cross(b - a, c - a);
    const double area = length(w);
    for (int k = 0; k < 3; ++k) {
      const auto p = static_cast<std::size_t>(position_of[idx[k]]);
      smooth[p] += w;
      if (area > best_area[p]) {
        best_area[p] = area;
        best_face[p] = w / area;
      }
    }
  }
  if (!any_area) throw InputError(path, "", "the mesh is degenerate: every triangle has zero area");

  mesh.normals.resize(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    const auto p = static_cast<std::size_t>(position_of[i]);
    Vec3 n = normalize(smooth[p]);
    if (!(length(n) > 0.5)) n = best_area[p] > 0 ? best_face[p] : Vec3{0, 1, 0};
    if (file_normals) {
      const Vec3 fn = normalize(file_normal[i]);
      if (length(fn) > 0.5) n = fn;  // a zero file normal keeps the smooth one
    }
    mesh.normals[i] = n;
  }

  // Texture coordinates.
  mesh.us.resize(vertex_count);
  mesh.vs.resize(vertex_count);
  if (file_uvs) {
    mesh.us = std::move(file_u);
    mesh.vs = std::move(file_v);
  } else {
    Vec3 lo = mesh.positions[0], hi = mesh.positions[0];
    for (const Vec3& p : mesh.positions) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 centre = (lo + hi) * 0.5;
    for (std::size_t i = 0; i < vertex_count; ++i) spherical_uv(mesh.positions[i], centre, mesh.us[i], mesh.vs[i]);
  }

  // Tangents: per-triangle dP/du and dP/dv from the UV deltas (Lengyel), summed per vertex.
  std::vector<Vec3> tan_sum(vertex_count), bitan_sum(vertex_count);
  for (std::size_t t = 0; t < tri_count; ++t) {
    const std::uint32_t* idx = &mesh.indices[3 * t];
    std::array<double, 3> u{mesh.us[idx[0]], mesh.us[idx[1]], mesh.us[idx[2]]};
    if (mesh.automatic_uvs) unwrap_seam(u);
    const Vec3 e1 = mesh.positions[idx[1]] - mesh.positions[idx[0]];
    const Vec3 e2 = mesh.positions[idx[2]] - mesh.positions[idx[0]];
    const double du1 = u[1] - u[0], du2 = u[2] - u[0];
    const double dv1 = mesh.vs[idx[1]] - mesh.vs[idx[0]], dv2 = mesh.vs[idx[2]] - mesh.vs[idx[0]];
    const double det = du1 * dv2 - du2 * dv1;
    if (det == 0 || !std::isfinite(det)) continue;  // UVs collapse: no derivative
    const Vec3 dpdu = (e1 * dv2 - e2 * dv1) / det;
    const Vec3 dpdv = (e2 * du1 - e1 * du2) / det;
    if (!all_finite(dpdu) || !all_finite(dpdv)) continue;
    for (int k = 0; k < 3; ++k) {
      tan_sum[idx[k]] += dpdu;
      bitan_sum[idx[k]] += dpdv;
    }
  }
  mesh.tangents.resize(vertex_count);
  mesh.tangent_signs.resize(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    const Vec3& n = mesh.normals[i];
    const Vec3 t = orthogonal_tangent(tan_sum[i], n);
    mesh.tangents[i] = t;
    mesh.tangent_signs[i] = dot(cross(n, t), bitan_sum[i]) < 0 ? -1.0 : 1.0;
  }
  return mesh;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Embree.
// ---------------------------------------------------------------------------------------------

[[noreturn]] void embree_failed(RTCDevice device, const char* what) {
  const RTCError code = rtcGetDeviceError(device);
  throw std::runtime_error(std::string("Embree: ") + what + " failed (error code " +
                           std::to_string(static_cast<int>(code)) + ")");
}

}  // namespace

struct MeshIntersector::EmbreeState {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  Vec3 lo, hi;  // the mesh's bounding box
  ~EmbreeState() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

MeshIntersector::MeshIntersector(std::shared_ptr<const TriangleMesh> mesh)
    : mesh_(std::move(mesh)), state_(std::make_unique<EmbreeState>()) {
  INKMAT_CHECK(mesh_ != nullptr, "MeshIntersector needs a mesh");
  const TriangleMesh& m = *mesh_;
  const std::size_t nv = m.positions.size();
  INKMAT_CHECK(m.indices.size() % 3 == 0, m.indices.size() << " indices");
  INKMAT_CHECK(m.normals.size() == nv && m.us.size() == nv && m.vs.size() == nv && m.tangents.size() == nv &&
                   m.tangent_signs.size() == nv,
               "per-vertex arrays of different sizes");
  for (const std::uint32_t i : m.indices) INKMAT_CHECK(i < nv, "index " << i << " of " << nv << " vertices");

  state_->device = rtcNewDevice(nullptr);
  if (!state_->device) embree_failed(nullptr, "rtcNewDevice");
  state_->scene = rtcNewScene(state_->device);
  if (!state_->scene) embree_failed(state_->device, "rtcNewScene");
  // Robust mode: watertight traversal, so rays through shared edges do not slip between triangles.
  rtcSetSceneFlags(state_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(state_->scene, RTC_BUILD_QUALITY_HIGH);

  RTCGeometry geom = rtcNewGeometry(state_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  if (!geom) embree_failed(state_->device, "rtcNewGeometry");
  // rtcSetNewGeometryBuffer pads the allocation as Embree's SIMD loads require.
  auto* vertices = static_cast<float*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), nv));
  auto* indices = static_cast<std::uint32_t*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(std::uint32_t), m.triangle_count()));
  if (!vertices || !indices) {
    rtcReleaseGeometry(geom);
    embree_failed(state_->device, "rtcSetNewGeometryBuffer");
  }
  state_->lo = state_->hi = m.positions.empty() ? Vec3{} : m.positions[0];
  for (const Vec3& p : m.positions) {
    state_->lo = {std::min(state_->lo.x, p.x), std::min(state_->lo.y, p.y), std::min(state_->lo.z, p.z)};
    state_->hi = {std::max(state_->hi.x, p.x), std::max(state_->hi.y, p.y), std::max(state_->hi.z, p.z)};
  }
  {  // padded, so that rays grazing the box's faces in rounding are still traced
    const double far = std::max({std::fabs(state_->lo.x), std::fabs(state_->lo.y), std::fabs(state_->lo.z),
                                 std::fabs(state_->hi.x), std::fabs(state_->hi.y), std::fabs(state_->hi.z)});
    const double pad = 1e-5 * length(state_->hi - state_->lo) + 1e-6 * far + 1e-12;
    state_->lo = state_->lo - Vec3{pad, pad, pad};
    state_->hi = state_->hi + Vec3{pad, pad, pad};
  }
  for (std::size_t i = 0; i < nv; ++i) {
    vertices[3 * i + 0] = static_cast<float>(m.positions[i].x);
    vertices[3 * i + 1] = static_cast<float>(m.positions[i].y);
    vertices[3 * i + 2] = static_cast<float>(m.positions[i].z);
  }
  std::copy(m.indices.begin(), m.indices.end(), indices);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(state_->scene, geom);
  rtcReleaseGeometry(geom);  // the scene holds its own reference
  rtcCommitScene(state_->scene);
  if (rtcGetDeviceError(state_->device) != RTC_ERROR_NONE) embree_failed(state_->device, "building the scene");
}

MeshIntersector::~MeshIntersector() = default;

std::optional<SurfaceHit> MeshIntersector::intersect(const Ray& ray, double t_min) const {
  if (!all_finite(ray.origin) || !all_finite(ray.direction) || !(dot(ray.direction, ray.direction) > 0)) {
    return std::nullopt;
  }
  // Embree asserts that a ray's origin and direction lie within ±FLT_LARGE (1.844e18): the ray
  // is given to it with a unit direction, starting where it enters the mesh's bounding box
  // (slightly before), and its distance is added back here.
  const double direction_length = length(ray.direction);
  if (!(direction_length > 0) || !std::isfinite(direction_length)) return std::nullopt;
  const Vec3 dir = ray.direction / direction_length;
  const double t_near_unit = std::max(0.0, t_min) * direction_length;  // t_min in unit-direction distance
  double t_enter = t_near_unit, t_exit = std::numeric_limits<double>::infinity();
  int entry_axis = -1;  // the box face the ray enters through (-1: it starts inside, or at t_min)
  double entry_face = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double o = ray.origin[axis], d = dir[axis], lo = state_->lo[axis], hi = state_->hi[axis];
    if (d == 0) {
      if (o < lo || o > hi) return std::nullopt;
      continue;
    }
    const double near_face = d > 0 ? lo : hi, far_face = d > 0 ? hi : lo;
    const double t0 = (near_face - o) / d, t1 = (far_face - o) / d;
    if (t0 > t_enter) t_enter = t0, entry_axis = axis, entry_face = near_face;
    t_exit = std::min(t_exit, t1);
  }
  if (!(t_enter <= t_exit)) return std::nullopt;
  // The entry point, with its entry coordinate set exactly on the face: from a distant origin
  // o + d t loses the digits that place it against a small mesh.
  Vec3 entry = ray.origin + dir * t_enter;
  if (entry_axis == 0) entry.x = entry_face;
  if (entry_axis == 1) entry.y = entry_face;
  if (entry_axis == 2) entry.z = entry_face;
  const double margin = entry_axis < 0 ? 0.0 : 1e-3 * length(state_->hi - state_->lo) + 1e-9;
  const double shift = t_enter - margin;  // from where Embree starts, in unit-direction distance
  const Vec3 start = entry - dir * margin;
  constexpr double kEmbreeLargest = 1.8e18;
  if (!(std::fabs(start.x) < kEmbreeLargest && std::fabs(start.y) < kEmbreeLargest && std::fabs(start.z) < kEmbreeLargest))
    return std::nullopt;
  // A context per call: rtcIntersect1 on a committed scene is then safe from many threads.
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(start.x);
  rh.ray.org_y = static_cast<float>(start.y);
  rh.ray.org_z = static_cast<float>(start.z);
  rh.ray.dir_x = static_cast<float>(dir.x);
  rh.ray.dir_y = static_cast<float>(dir.y);
  rh.ray.dir_z = static_cast<float>(dir.z);
  rh.ray.tnear = static_cast<float>(std::max(0.0, t_near_unit - shift));  // nothing nearer than t_min
  rh.ray.tfar = std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(state_->scene, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;

  const TriangleMesh& m = *mesh_;
  const std::uint32_t* idx = &m.indices[3 * static_cast<std::size_t>(rh.hit.primID)];
  const std::uint32_t i0 = idx[0], i1 = idx[1], i2 = idx[2];
  const double b1 = static_cast<double>(rh.hit.u);
  const double b2 = static_cast<double>(rh.hit.v);
  const double b0 = 1.0 - b1 - b2;
  const auto lerp = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return a * b0 + b * b1 + c * b2; };

  SurfaceHit hit;
  // Embree's t is single precision; re-intersect the hit triangle's plane in double.
  const Vec3& p0 = m.positions[i0];
  const Vec3 ng = cross(m.positions[i1] - p0, m.positions[i2] - p0);
  const double denom = dot(ng, ray.direction);
  double t = (shift + static_cast<double>(rh.ray.tfar)) / direction_length;
  if (denom != 0) {
    const double refined = dot(p0 - ray.origin, ng) / denom;
    if (std::isfinite(refined) && refined > t_min) t = refined;
  }
  hit.t = t;
  hit.position = ray.origin + ray.direction * t;

  Vec3 n = normalize(lerp(m.normals[i0], m.normals[i1], m.normals[i2]));
  if (!(length(n) > 0.5)) n = normalize(ng);  // opposite vertex normals cancelled
  hit.normal = n;

  std::array<double, 3> u{m.us[i0], m.us[i1], m.us[i2]};
  if (m.automatic_uvs) unwrap_seam(u);
  hit.u = u[0] * b0 + u[1] * b1 + u[2] * b2;
  if (m.automatic_uvs) hit.u -= std::floor(hit.u);  // back into [0, 1) after unwrapping
  hit.v = m.vs[i0] * b0 + m.vs[i1] * b1 + m.vs[i2] * b2;

  hit.tangent = orthogonal_tangent(lerp(m.tangents[i0], m.tangents[i1], m.tangents[i2]), n);
  const double sign = m.tangent_signs[i0] * b0 + m.tangent_signs[i1] * b1 + m.tangent_signs[i2] * b2;
  hit.bitangent = cross(n, hit.tangent) * (sign < 0 ? -1.0 : 1.0);
  if (!m.triangle_materials.empty()) hit.part = m.triangle_materials[rh.hit.primID];
  return hit;
}

}  // namespace inkmat
