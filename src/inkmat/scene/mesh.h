#pragma once
// Triangle meshes: any common 3D file through Assimp (OBJ+MTL, glTF 2.0, PLY, STL, FBX,
// Collada, 3DS ...), intersected with Embree 3.
//
// Loading rules (documented in docs/SCENE.md):
//  * every mesh the file's node graph places forms one object, each with its node's transform
//    applied (a mesh placed twice is there twice); polygons are triangulated; points and lines
//    are left out; the file's cameras are kept, placed by their nodes;
//  * an OBJ file is read by our own strict reader (numbers, indices, face corners), so that its
//    errors name the line; its .mtl goes through Assimp like every other format's materials;
//  * vertex normals from the file when every mesh has them, else smooth area-weighted normals
//    over all triangles that share a position;
//  * UVs from the file when every mesh has them, else an automatic spherical mapping about
//    the bounding-box centre, the same formula as the sphere (geometry.h), so that a material
//    looks the same on a sphere and on a mesh; `TriangleMesh::automatic_uvs` says which;
//  * per-vertex tangents from the UV derivatives (accumulated per triangle, Gram-Schmidt
//    against the normal), bitangent sign from the UV handedness;
//  * each triangle keeps the index of its material in the file (MeshMaterial: what the file
//    says, mapped to the paper's inputs by the scene reader);
//  * a file with no triangles, indices out of range, non-finite coordinates, a material library
//    or buffer that is missing, is an InputError naming the file and the part.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <inkmat/scene/geometry.h>

namespace inkmat {

/// One material as the file gives it; scene/mesh_materials.h maps it onto a Lafortune BRDF and
/// maps. Texture references are file paths resolved against the model's folder, or "*N" for the
/// file's embedded texture N (TriangleMesh::embedded_textures).
struct MeshMaterial {
  enum class Model { phong, metallic_roughness };
  std::string name;
  Model model = Model::phong;
  // Phong (OBJ's MTL, FBX, Collada, 3DS): Kd, Ks, Ns.
  Vec3 diffuse{0.6, 0.6, 0.6};
  Vec3 specular{0, 0, 0};
  double shininess = 0;
  // glTF 2.0 metallic-roughness.
  Vec3 base_color{1, 1, 1};
  double metallic = 1, roughness = 1;
  // Textures ("" = none): a colour map, a tangent-space normal map, a height (bump) map.
  std::string diffuse_texture, normal_texture, height_texture;
  double normal_scale = 1;  // glTF normalTexture.scale
  double bump_scale = 1;    // MTL -bm
};

/// A texture stored inside the model file (glTF .glb, FBX): either the bytes of a PNG or JPEG
/// file (extension "png", "jpg" ...; width = height = 0), or raw 8-bit BGRA texels, rows from
/// the top (extension "", width x height x 4 bytes).
struct EmbeddedTexture {
  std::string extension;
  std::string bytes;
  int width = 0, height = 0;
};

/// A camera stored in the model file (world space, its node's transform applied), for
/// `camera.from_file`.
struct MeshCamera {
  std::string name;
  Vec3 position, direction{0, 0, -1}, up{0, 1, 0};
  bool orthographic = false;
  double horizontal_fov_rad = 0;       // perspective
  double orthographic_half_width = 0;  // orthographic
  double aspect = 0;                   // width / height as the file says (0: not given)
};

struct TriangleMesh {
  std::vector<Vec3> positions;   // per vertex
  std::vector<Vec3> normals;     // per vertex, unit
  std::vector<double> us, vs;    // per vertex texture coordinates
  std::vector<Vec3> tangents;    // per vertex, unit, orthogonal to the normal
  std::vector<double> tangent_signs;  // +1 or -1: bitangent = sign * cross(normal, tangent)
  std::vector<std::uint32_t> indices;  // 3 per triangle
  std::vector<std::uint32_t> triangle_materials;  // per triangle: index into materials
  std::vector<MeshMaterial> materials;            // at least one (a default where the file has none)
  std::vector<EmbeddedTexture> embedded_textures;
  std::vector<MeshCamera> cameras;
  bool automatic_uvs = false;
  bool automatic_normals = false;
  std::size_t triangle_count() const { return indices.size() / 3; }
};

/// Reads any file Assimp reads (the format told from its content and extension). Throws
/// InputError(path, part, what) on any problem: part is "line N" for an OBJ, the mesh or
/// material's name, or "" for the whole file; path is the file at fault (a .mtl or .bin the
/// model names is named itself).
/// The model is read by a separate program (inkmat_mesh_reader, beside the executable or where
/// the build put it): a crash of the reader, or a reader that does not finish within 60 s +
/// 1 s per 16 MiB, is an InputError naming the file.
TriangleMesh load_mesh(const std::string& path);
/// The same in this process, unprotected from the reader's own faults: for the fuzzer, which
/// must see them, and the reader program.
TriangleMesh load_mesh_in_process(const std::string& path);
/// The reader program's work: load_mesh_in_process, the mesh or the error written to `fd` for
/// load_mesh to decode. Returns the program's exit code.
int serve_mesh_reply(int fd, const std::string& path);

/// What a mesh is built from: triangles indexing per-vertex arrays (normals and uvs empty when
/// the file lacks them). build_mesh welds equal vertices, makes the missing normals, UVs and
/// tangents, and checks what load_mesh promises; `path` is named in its errors.
struct MeshSource {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;                   // empty, or one per position
  std::vector<double> us, vs;                  // empty, or one per position
  std::vector<std::uint32_t> indices;          // 3 per triangle
  std::vector<std::uint32_t> triangle_materials;  // one per triangle
  std::vector<MeshMaterial> materials;
  std::vector<EmbeddedTexture> embedded_textures;
  std::vector<MeshCamera> cameras;
};
TriangleMesh build_mesh(const std::string& path, MeshSource source);

/// Embree treats a vertex beyond ±FLT_LARGE (1.844e18) as invalid and silently drops its
/// triangles, so positions are held to a round bound below it.
inline constexpr double kMaxPositionMagnitude = 1e18;

/// An OBJ file's text as our reader (obj_reader.cpp) reads it: strict, line by line, every
/// error an InputError(path, "line N", what). Faces are fanned into triangles of corners that
/// index the file's own arrays (zero-based, kNone where a corner names no texcoord or
/// normal), so a million triangles are never unindexed; each triangle keeps its `usemtl`
/// group (one per distinct name; group 0: the faces before any usemtl). The mtllib lines and
/// each group's usemtl statement (its comment left out) are kept for Assimp to say which
/// materials they mean.
struct ObjText {
  static constexpr std::uint32_t kNone = 0xffffffffu;
  struct Corner {
    std::uint32_t v = kNone, vt = kNone, vn = kNone;
  };
  std::vector<Vec3> positions, normals;
  std::vector<double> us, vs;                 // the vt lines (v = 0 where a line gives only u)
  std::vector<Corner> corners;                // 3 per triangle
  std::vector<std::uint32_t> triangle_groups;  // per triangle: index into usemtl_lines
  std::vector<std::string> usemtl_lines;      // each group's "usemtl NAME" ("" for group 0)
  std::string material_libraries;             // the mtllib statements, one per line
  bool every_corner_has_uv = true;
  bool every_corner_has_normal = true;
};
ObjText read_obj_text(const std::string& path, const std::string& text);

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
