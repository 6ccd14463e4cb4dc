// load_mesh_in_process: a model file through Assimp (an OBJ through our own reader,
// obj_reader.cpp, and its .mtl through Assimp) into a MeshSource, then build_mesh (mesh.cpp).
// load_mesh (mesh_isolation.cpp) runs it in a child process.
//
// Every file Assimp opens (the model, an OBJ's .mtl, a glTF's .bin) goes through the input
// gate of core/input_file.h, so a FIFO, a folder or an oversized file is refused by name, and
// a file the model names that cannot be opened is an error rather than a silently plainer model.
#include <inkmat/scene/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <assimp/GltfMaterial.h>
#include <assimp/IOStream.hpp>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <assimp/MemoryIOWrapper.h>
#include <assimp/ObjMaterial.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <inkmat/core/error.h>
#include <inkmat/core/input_file.h>

namespace inkmat {

namespace {

/// A file's bytes, held, as Assimp reads them.
class StringIOStream final : public Assimp::IOStream {
 public:
  explicit StringIOStream(std::string bytes) : bytes_(std::move(bytes)) {}
  std::size_t Read(void* out, std::size_t size, std::size_t count) override {
    if (size == 0) return 0;
    const std::size_t n = std::min(count, (bytes_.size() - pos_) / size);
    std::memcpy(out, bytes_.data() + pos_, n * size);
    pos_ += n * size;
    return n;
  }
  std::size_t Write(const void*, std::size_t, std::size_t) override { return 0; }
  aiReturn Seek(std::size_t offset, aiOrigin origin) override {
    const std::size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? pos_ : bytes_.size();
    if (origin == aiOrigin_END ? offset > bytes_.size() : base + offset > bytes_.size()) return AI_FAILURE;
    pos_ = origin == aiOrigin_END ? bytes_.size() - offset : base + offset;
    return AI_SUCCESS;
  }
  std::size_t Tell() const override { return pos_; }
  std::size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string bytes_;
  std::size_t pos_ = 0;
};

/// Assimp's file access, through our gate. The first file that fails is kept for the message.
/// The model file itself may be stood in for by bytes of ours (an OBJ's stand-in, whose only
/// purpose is its material libraries).
class GatedIOSystem final : public Assimp::IOSystem {
 public:
  bool Exists(const char* file) const override {
    std::error_code ec;
    return file != nullptr && std::filesystem::exists(file, ec);
  }
  char getOsSeparator() const override { return '/'; }

  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (file == nullptr || mode == nullptr || std::strpbrk(mode, "wa+") != nullptr) return nullptr;  // read only
    if (stand_in && file == stand_in_path) return new StringIOStream(*stand_in);
    try {
      return new StringIOStream(read_input_file(file, kMeshFileLimit));
    } catch (const InputError& e) {
      if (!failure) failure = e;
      return nullptr;
    }
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

  std::optional<InputError> failure;  // the first file the model needed and could not have
  std::optional<std::string> stand_in;
  std::string stand_in_path;
};

std::string extension_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Vec3 to_vec3(const aiVector3D& v) { return {static_cast<double>(v.x), static_cast<double>(v.y), static_cast<double>(v.z)}; }
Vec3 to_vec3(const aiColor4D& c) { return {static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b)}; }

/// A texture reference: "*N" for an embedded texture (also when the file names it by its
/// original file name, as FBX does), else the path against the model's folder.
std::string texture_reference(const aiScene& scene, const aiMaterial& m, aiTextureType type, const std::string& folder) {
  aiString file;
  if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &file) != AI_SUCCESS || file.length == 0) return "";
  const std::string name = file.C_Str();
  if (const aiTexture* embedded = scene.GetEmbeddedTexture(file.C_Str())) {
    for (unsigned i = 0; i < scene.mNumTextures; ++i)
      if (scene.mTextures[i] == embedded) return std::string(1, '*').append(std::to_string(i));
  }
  if (name[0] == '*') return name;  // an index Assimp did not resolve: refused when used
  std::string relative = name;
  std::replace(relative.begin(), relative.end(), '\\', '/');  // Windows exporters
  const std::filesystem::path p(relative);
  return p.is_absolute() ? p.string() : (std::filesystem::path(folder) / p).lexically_normal().string();
}

MeshMaterial read_material(const aiScene& scene, const aiMaterial& m, const std::string& folder) {
  MeshMaterial out;
  aiString name;
  if (m.Get(AI_MATKEY_NAME, name) == AI_SUCCESS) out.name = name.C_Str();
  aiColor4D colour;
  float value = 0;
  if (m.Get(AI_MATKEY_METALLIC_FACTOR, value) == AI_SUCCESS) {  // glTF 2.0 metallic-roughness
    out.model = MeshMaterial::Model::metallic_roughness;
    out.metallic = static_cast<double>(value);
    if (m.Get(AI_MATKEY_ROUGHNESS_FACTOR, value) == AI_SUCCESS) out.roughness = static_cast<double>(value);
    if (m.Get(AI_MATKEY_BASE_COLOR, colour) == AI_SUCCESS || m.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS)
      out.base_color = to_vec3(colour);
    out.diffuse_texture = texture_reference(scene, m, aiTextureType_BASE_COLOR, folder);
    if (out.diffuse_texture.empty()) out.diffuse_texture = texture_reference(scene, m, aiTextureType_DIFFUSE, folder);
    if (m.Get(AI_MATKEY_GLTF_TEXTURE_SCALE(aiTextureType_NORMALS, 0), value) == AI_SUCCESS)
      out.normal_scale = static_cast<double>(value);
  } else {  // Phong: MTL, FBX, Collada, 3DS
    if (m.Get(AI_MATKEY_COLOR_DIFFUSE, colour) == AI_SUCCESS) out.diffuse = to_vec3(colour);
    if (m.Get(AI_MATKEY_COLOR_SPECULAR, colour) == AI_SUCCESS) out.specular = to_vec3(colour);
    if (m.Get(AI_MATKEY_SHININESS, value) == AI_SUCCESS) out.shininess = static_cast<double>(value);
    out.diffuse_texture = texture_reference(scene, m, aiTextureType_DIFFUSE, folder);
    if (m.Get(AI_MATKEY_OBJ_BUMPMULT_HEIGHT(0), value) == AI_SUCCESS) out.bump_scale = static_cast<double>(value);
  }
  out.normal_texture = texture_reference(scene, m, aiTextureType_NORMALS, folder);
  out.height_texture = texture_reference(scene, m, aiTextureType_HEIGHT, folder);
  return out;
}

/// A PLY header, checked before Assimp reads the file: its PLY reader loops for ever on some
/// malformed headers (found by fuzz_mesh). Every line up to end_header must be one of the
/// header's statements, with known types.
void check_ply_header(const std::string& path, const std::string& text) {
  const std::vector<std::string> types = {"char", "uchar", "short", "ushort", "int", "uint", "float", "double",
                                          "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
  const auto is_type = [&](const std::string& t) { return std::find(types.begin(), types.end(), t) != types.end(); };
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> words;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      const std::size_t start = i;
      while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
      if (i > start) words.push_back(line.substr(start, i - start));
    }
    const std::string where = "header line " + std::to_string(line_no);
    if (line_no == 1) {
      if (words.size() != 1 || words[0] != "ply") throw InputError(path, where, "expected 'ply'");
      continue;
    }
    if (words.empty()) throw InputError(path, where, "an empty line in the PLY header");
    const std::string& key = words[0];
    if (key == "end_header") return;
    if (key == "comment" || key == "obj_info") continue;
    bool ok = false;
    if (key == "format") {
      ok = words.size() == 3 && (words[1] == "ascii" || words[1] == "binary_little_endian" || words[1] == "binary_big_endian");
    } else if (key == "element") {
      ok = words.size() == 3 && words[2].size() <= 10 && words[2].find_first_not_of("0123456789") == std::string::npos;
    } else if (key == "property") {
      ok = (words.size() == 3 && is_type(words[1])) ||
           (words.size() == 5 && words[1] == "list" && is_type(words[2]) && is_type(words[3]));
    }
    if (!ok) throw InputError(path, where, "expected a PLY header statement (format, element, property, comment, end_header), found '" +
                                               line.substr(0, 80) + "'");
    if (line_no > 10000) break;
  }
  throw InputError(path, "", "the PLY header has no end_header");
}

/// A mesh as one node places it.
struct Placement {
  unsigned mesh = 0;
  aiMatrix4x4 transform;  // the node's, composed with its parents'
};

constexpr std::size_t kMaxPlacedVertices = 50'000'000;  // ~3.6 GB as the mesh holds them
constexpr std::size_t kMaxNodes = 1'000'000;

/// Every (mesh, transform) the node graph places, depth first, without recursion (a graph may
/// be deep); a graph that visits more than kMaxNodes nodes (a cycle, or an explosion of
/// instances) is refused.
std::vector<Placement> placed_meshes(const std::string& path, const aiScene& scene) {
  std::vector<Placement> out;
  if (scene.mRootNode == nullptr) return out;
  std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene.mRootNode, scene.mRootNode->mTransformation}};
  std::size_t visited = 0;
  while (!stack.empty()) {
    const auto [node, transform] = stack.back();
    stack.pop_back();
    if (++visited > kMaxNodes) throw InputError(path, "", "the node graph visits more than a million nodes (a cycle?)");
    for (unsigned i = 0; i < node->mNumMeshes; ++i) {
      if (node->mMeshes[i] >= scene.mNumMeshes) throw InputError(path, "node '" + std::string(node->mName.C_Str()) + "'", "places a mesh that does not exist");
      out.push_back({node->mMeshes[i], transform});
    }
    for (unsigned c = node->mNumChildren; c-- > 0;)
      if (node->mChildren[c]) stack.emplace_back(node->mChildren[c], transform * node->mChildren[c]->mTransformation);
  }
  return out;
}

/// The file's cameras, placed by their nodes (world space), for camera.from_file.
void source_cameras(const aiScene& scene, MeshSource& source) {
  for (unsigned i = 0; i < scene.mNumCameras; ++i) {
    const aiCamera& c = *scene.mCameras[i];
    aiMatrix4x4 transform;
    const aiNode* node = scene.mRootNode ? scene.mRootNode->FindNode(c.mName) : nullptr;
    for (const aiNode* n = node; n; n = n->mParent) transform = n->mTransformation * transform;
    const aiMatrix3x3 rotation(transform);
    // The position is relative to the node, but Assimp's glTF reader also copies the node's
    // own translation into it: counted once.
    aiVector3D relative = c.mPosition;
    if (node && relative == aiVector3D(node->mTransformation.a4, node->mTransformation.b4, node->mTransformation.c4))
      relative = aiVector3D(0, 0, 0);
    MeshCamera cam;
    cam.name = c.mName.C_Str();
    cam.position = to_vec3(transform * relative);
    cam.direction = normalize(to_vec3(rotation * c.mLookAt));
    cam.up = normalize(to_vec3(rotation * c.mUp));
    cam.aspect = static_cast<double>(c.mAspect);
    cam.orthographic = c.mHorizontalFOV == 0 && c.mOrthographicWidth > 0;
    cam.horizontal_fov_rad = static_cast<double>(c.mHorizontalFOV);
    cam.orthographic_half_width = static_cast<double>(c.mOrthographicWidth);
    source.cameras.push_back(cam);
  }
}

/// A binary glTF's header and chunk lengths against the file's size, before Assimp reads it:
/// its reader allocates a chunk at its declared length first (a 32-byte file claiming a
/// 1.2 GB JSON chunk, found by fuzz_mesh).
void check_glb_header(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[28] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const auto got = static_cast<std::size_t>(in.gcount());
  const auto u32 = [&](std::size_t at) {
    return std::uint32_t{h[at]} | std::uint32_t{h[at + 1]} << 8 | std::uint32_t{h[at + 2]} << 16 | std::uint32_t{h[at + 3]} << 24;
  };
  if (got < 20 || std::memcmp(h, "glTF", 4) != 0) throw InputError(path, "header", "not a binary glTF (no 'glTF' header)");
  if (u32(8) > size) throw InputError(path, "header", "declares " + std::to_string(u32(8)) + " bytes; the file has " + std::to_string(size));
  const std::uint64_t json = u32(12);
  if (20 + json > size) throw InputError(path, "JSON chunk", "declares " + std::to_string(json) + " bytes, more than the file holds");
  const std::uint64_t bin_at = 20 + ((json + 3) & ~std::uint64_t{3});
  if (bin_at + 8 <= size && bin_at + 8 <= sizeof h) {
    // (the BIN chunk's length is checked when its header lies in what was read)
    if (bin_at + 8 + u32(static_cast<std::size_t>(bin_at)) > size) throw InputError(path, "BIN chunk", "declares more bytes than the file holds");
  } else if (bin_at + 8 <= size) {
    in.clear();
    in.seekg(static_cast<std::streamoff>(bin_at));
    unsigned char b[4] = {};
    in.read(reinterpret_cast<char*>(b), 4);
    const std::uint64_t bin = std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24;
    if (in.gcount() == 4 && bin_at + 8 + bin > size) throw InputError(path, "BIN chunk", "declares " + std::to_string(bin) + " bytes, more than the file holds");
  }
}

/// Assimp's messages for a file that holds no triangles, said in our words.
std::string plain_reason(const std::string& assimp_message) {
  if (assimp_message.find("No meshes remaining") != std::string::npos ||
      assimp_message.find("contains no faces") != std::string::npos ||
      assimp_message.find("has no faces") != std::string::npos)
    return "the file has no triangles (only points or lines, or nothing): " + assimp_message;
  return assimp_message;
}

/// Assimp's reading of `path` through our gate (`stand_in`: bytes read in place of the model
/// file), with its failures said as InputErrors naming the file at fault.
const aiScene& read_with_assimp(Assimp::Importer& importer, const std::string& path, unsigned flags,
                                std::optional<std::string> stand_in = std::nullopt) {
  auto* io = new GatedIOSystem;  // the importer owns and deletes it
  importer.SetIOHandler(io);
  io->stand_in = std::move(stand_in);
  io->stand_in_path = path;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (io->failure && io->failure->file() != path) {
    throw InputError(io->failure->file(), io->failure->where(),
                     io->failure->expected() + " (named by '" + path + "')");
  }
  if (io->failure) throw *io->failure;
  if (scene == nullptr) throw InputError(path, "", plain_reason(importer.GetErrorString()));
  return *scene;
}

/// An OBJ's materials, as Assimp reads its material libraries (so that MTL is read by the
/// same reader and mapped by the same read_material as every other format's materials), and
/// the material of each usemtl group. Assimp is given a stand-in model: the file's mtllib
/// lines, then one triangle per group after that group's usemtl statement, at x = the group's
/// number, by which its mesh tells the group back. The faces before any usemtl (group 0) have
/// no material: the default one (Assimp would give them the library's last).
struct ObjMaterials {
  std::vector<MeshMaterial> materials;
  std::vector<std::uint32_t> of_group;
};
ObjMaterials obj_materials(const std::string& path, const ObjText& obj) {
  ObjMaterials out;
  out.of_group.assign(obj.usemtl_lines.size(), ObjText::kNone);
  if (!obj.material_libraries.empty() || obj.usemtl_lines.size() > 1) {
    std::string stand_in = obj.material_libraries;
    for (std::size_t k = 1; k < obj.usemtl_lines.size(); ++k) {
      const std::string x = std::to_string(k);
      stand_in += obj.usemtl_lines[k] + "\nv " + x + " 0 0\nv " + x + " 1 0\nv " + x + " 0 1\nf -3 -2 -1\n";
    }
    if (obj.usemtl_lines.size() == 1) stand_in += "v 0 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n";  // the libraries read all the same
    Assimp::Importer importer;
    const aiScene& scene = read_with_assimp(importer, path, aiProcess_ValidateDataStructure, std::move(stand_in));
    const std::string folder = std::filesystem::path(path).parent_path().string();
    for (unsigned i = 0; i < scene.mNumMaterials; ++i) out.materials.push_back(read_material(scene, *scene.mMaterials[i], folder));
    for (unsigned i = 0; i < scene.mNumMeshes; ++i) {
      const aiMesh& m = *scene.mMeshes[i];
      for (unsigned f = 0; f < m.mNumFaces; ++f) {
        if (m.mFaces[f].mNumIndices == 0 || m.mMaterialIndex >= out.materials.size()) continue;
        const auto k = static_cast<std::size_t>(std::lround(static_cast<double>(m.mVertices[m.mFaces[f].mIndices[0]].x)));
        if (k >= 1 && k < out.of_group.size()) out.of_group[k] = m.mMaterialIndex;
      }
    }
  }
  for (std::uint32_t& m : out.of_group) {  // group 0, or a group Assimp did not place: the default
    if (m != ObjText::kNone) continue;
    m = static_cast<std::uint32_t>(out.materials.size());
    out.materials.emplace_back().name = AI_DEFAULT_MATERIAL_NAME;
  }
  return out;
}

/// An OBJ: the geometry from our reader, the corners welded by their (v, vt, vn) triple.
TriangleMesh load_obj(const std::string& path) {
  const ObjText obj = read_obj_text(path, read_input_file(path, kMeshFileLimit));
  ObjMaterials materials = obj_materials(path, obj);
  MeshSource source;
  source.materials = std::move(materials.materials);
  const bool uvs = obj.every_corner_has_uv, normals = obj.every_corner_has_normal;
  // One source vertex per distinct triple: a chain per position index of the triples seen
  // with it (a handful at most: the UV seams and creases through that position).
  struct Seen {
    std::uint32_t vt, vn, next;
  };
  std::vector<Seen> seen;
  std::vector<std::uint32_t> first_seen(obj.positions.size(), ObjText::kNone);
  source.indices.reserve(obj.corners.size());
  for (const ObjText::Corner& c : obj.corners) {
    const std::uint32_t vt = uvs ? c.vt : ObjText::kNone, vn = normals ? c.vn : ObjText::kNone;
    std::uint32_t k = first_seen[c.v];
    while (k != ObjText::kNone && (seen[k].vt != vt || seen[k].vn != vn)) k = seen[k].next;
    if (k == ObjText::kNone) {
      if (seen.size() >= kMaxPlacedVertices)
        throw InputError(path, "", "the model has more than " + std::to_string(kMaxPlacedVertices) + " vertices");
      k = static_cast<std::uint32_t>(seen.size());
      seen.push_back({vt, vn, first_seen[c.v]});
      first_seen[c.v] = k;
      source.positions.push_back(obj.positions[c.v]);
      if (normals) source.normals.push_back(obj.normals[vn]);
      if (uvs) source.us.push_back(obj.us[vt]), source.vs.push_back(obj.vs[vt]);
    }
    source.indices.push_back(k);
  }
  source.triangle_materials.reserve(obj.triangle_groups.size());
  for (const std::uint32_t g : obj.triangle_groups) source.triangle_materials.push_back(materials.of_group[g]);
  return build_mesh(path, std::move(source));
}

}  // namespace

TriangleMesh load_mesh_in_process(const std::string& path) {
  const std::uintmax_t bytes = check_input_file(path, kMeshFileLimit);  // the model itself, before Assimp touches it
  const std::string ext = extension_of(path);
  if (ext == ".obj") return load_obj(path);
  if (ext == ".glb") check_glb_header(path, bytes);
  if (ext == ".ply") {  // the header alone: its first megabyte at most
    std::ifstream in(path, std::ios::binary);
    std::string head(1 << 20, '\0');
    in.read(head.data(), static_cast<std::streamsize>(head.size()));
    head.resize(static_cast<std::size_t>(in.gcount()));
    check_ply_header(path, head);
  }

  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // Leave out points and lines, and check every index against its array before we read one.
  // The node graph is walked here (placed_meshes), not flattened by Assimp, so that cameras
  // keep their names. Polygons are triangulated here (below), not by Assimp's step, whose
  // assertion aborts the process on a malformed PLY face (found by fuzz_mesh in CI).
  const aiScene* scene = &read_with_assimp(importer, path, aiProcess_SortByPType | aiProcess_ValidateDataStructure);
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0) {
    throw InputError(path, "", "the file has no triangles (only points or lines, or nothing)");
  }

  const std::string folder = std::filesystem::path(path).parent_path().string();
  MeshSource source;
  for (unsigned i = 0; i < scene->mNumMaterials; ++i) source.materials.push_back(read_material(*scene, *scene->mMaterials[i], folder));
  for (unsigned i = 0; i < scene->mNumTextures; ++i) {
    const aiTexture& t = *scene->mTextures[i];
    EmbeddedTexture e;
    if (t.mHeight == 0) {  // compressed: mWidth bytes of a PNG or JPEG file
      e.extension = t.achFormatHint;
      e.bytes.assign(reinterpret_cast<const char*>(t.pcData), t.mWidth);
    } else {  // raw texels, BGRA 8 bits each
      e.width = static_cast<int>(t.mWidth);
      e.height = static_cast<int>(t.mHeight);
      e.bytes.assign(reinterpret_cast<const char*>(t.pcData), std::size_t{t.mWidth} * t.mHeight * sizeof(aiTexel));
    }
    source.embedded_textures.push_back(std::move(e));
  }

  // Every mesh placed by a node, with the node's transform (its parents' composed): a mesh
  // placed twice is kept twice. Normals and UVs are taken from the file only when every
  // placed mesh has them.
  const std::vector<Placement> placements = placed_meshes(path, *scene);
  bool all_normals = true, all_uvs = true;
  std::size_t vertex_total = 0;
  for (const Placement& pl : placements) {
    const aiMesh& m = *scene->mMeshes[pl.mesh];
    all_normals = all_normals && m.HasNormals();
    all_uvs = all_uvs && m.HasTextureCoords(0);
    vertex_total += m.mNumVertices;
  }
  if (placements.empty()) throw InputError(path, "", "the file has no triangles (no node places a mesh)");
  if (vertex_total > kMaxPlacedVertices)
    throw InputError(path, "", "the model places " + std::to_string(vertex_total) + " vertices (at most " +
                                   std::to_string(kMaxPlacedVertices) + ")");
  source.positions.reserve(vertex_total);
  if (all_normals) source.normals.reserve(vertex_total);
  if (all_uvs) source.us.reserve(vertex_total), source.vs.reserve(vertex_total);
  for (const Placement& pl : placements) {
    const aiMesh& m = *scene->mMeshes[pl.mesh];
    const auto base = static_cast<std::uint32_t>(source.positions.size());
    // Normals go by the inverse transpose; a mirroring transform keeps them outward because
    // the winding flips with it (build_mesh's smooth normals follow the winding).
    aiMatrix3x3 normal_matrix(pl.transform);
    normal_matrix.Inverse().Transpose();
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      source.positions.push_back(to_vec3(pl.transform * m.mVertices[v]));
      if (all_normals) source.normals.push_back(to_vec3(normal_matrix * m.mNormals[v]));
      if (all_uvs) {
        source.us.push_back(static_cast<double>(m.mTextureCoords[0][v].x));
        source.vs.push_back(static_cast<double>(m.mTextureCoords[0][v].y));
      }
    }
    if (m.mMaterialIndex >= source.materials.size()) {
      throw InputError(path, "mesh '" + std::string(m.mName.C_Str()) + "'", "its material index is out of range");
    }
    const bool mirrored = pl.transform.Determinant() < 0;
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3 || face.mIndices == nullptr) continue;  // a point or line left by a lenient importer
      for (unsigned c = 0; c < face.mNumIndices; ++c) {
        if (face.mIndices[c] >= m.mNumVertices) {
          throw InputError(path, "mesh '" + std::string(m.mName.C_Str()) + "'", "a face index is out of range");
        }
      }
      // A polygon as a fan from its first corner (exact for convex ones, which exporters write;
      // a concave polygon's fan may fold over).
      for (unsigned c = 1; c + 1 < face.mNumIndices; ++c) {
        source.indices.push_back(base + face.mIndices[0]);
        source.indices.push_back(base + face.mIndices[mirrored ? c + 1 : c]);
        source.indices.push_back(base + face.mIndices[mirrored ? c : c + 1]);
        source.triangle_materials.push_back(m.mMaterialIndex);
      }
    }
  }
  source_cameras(*scene, source);
  return build_mesh(path, std::move(source));
}

}  // namespace inkmat
