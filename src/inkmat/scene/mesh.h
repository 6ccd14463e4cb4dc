#pragma once
// Triangle meshes: Wavefront OBJ through tinyobjloader, intersected with Embree 3.
//
// Loading rules (documented in docs/SCENE.md):
//  * all shapes/groups of the file form one object; polygons are triangulated;
//  * vertex normals from the file when every face has them, else smooth area-weighted normals;
//  * UVs from the file when every face has them, else an automatic spherical mapping about
//    the bounding-box centre, the same formula as the sphere (geometry.h), so that a material
//    looks the same on a sphere and on a mesh; `TriangleMesh::automatic_uvs` says which;
//  * per-vertex tangents from the UV derivatives (accumulated per triangle, Gram-Schmidt
//    against the normal), bitangent sign from the UV handedness;
//  * a file with no triangles, indices out of range, or non-finite coordinates is an InputError.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <inkmat/scene/geometry.h>

namespace inkmat {

struct TriangleMesh {
  std::vector<Vec3> positions;   // per vertex
  std::vector<Vec3> normals;     // per vertex, unit
  std::vector<double> us, vs;    // per vertex texture coordinates
  std::vector<Vec3> tangents;    // per vertex, unit, orthogonal to the normal
  std::vector<double> tangent_signs;  // +1 or -1: bitangent = sign * cross(normal, tangent)
  std::vector<std::uint32_t> indices;  // 3 per triangle
  bool automatic_uvs = false;
  bool automatic_normals = false;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

/// Throws InputError(path, "line N" or "", what) on any problem.
TriangleMesh load_obj(const std::string& path);

/// Builds the Embree scene once; intersect() is thread-safe.
class MeshIntersector {
 public:
  explicit MeshIntersector(std::shared_ptr<const TriangleMesh> mesh);
  ~MeshIntersector();
  MeshIntersector(const MeshIntersector&) = delete;
  MeshIntersector& operator=(const MeshIntersector&) = delete;

  std::optional<SurfaceHit> intersect(const Ray& ray, double t_min = 1e-6) const;
  const TriangleMesh& mesh() const { return *mesh_; }

 private:
  struct EmbreeState;
  std::shared_ptr<const TriangleMesh> mesh_;
  std::unique_ptr<EmbreeState> state_;
};

}  // namespace inkmat
