// Model files through Assimp (scene/mesh.h: load_mesh): the formats, node transforms, several
// materials, what the file's materials say, and broken files. Real models come from Debian's
// assimp-testmodels (/usr/share/assimp/models); tests that need it skip with a message where
// it is absent. Small models the tests write themselves.
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/error.h>
#include <inkmat/scene/mesh.h>

#include "test_support.h"

namespace inkmat {
namespace {

using testing::TempDir;
using testing::write_text;

const std::string kModels = "/usr/share/assimp/models";

#define REQUIRE_TESTMODELS()                                                                        \
  do {                                                                                              \
    if (!std::filesystem::is_directory(kModels))                                                    \
      GTEST_SKIP() << kModels << " is absent (Debian package assimp-testmodels): skipping this test"; \
  } while (0)

/// What load_mesh promises of every mesh it returns.
void expect_valid(const TriangleMesh& m, const std::string& label) {
  SCOPED_TRACE(label);
  ASSERT_GT(m.triangle_count(), 0u);
  ASSERT_EQ(m.triangle_materials.size(), m.triangle_count());
  ASSERT_FALSE(m.materials.empty());
  const std::size_t nv = m.positions.size();
  ASSERT_EQ(m.normals.size(), nv);
  ASSERT_EQ(m.us.size(), nv);
  ASSERT_EQ(m.tangents.size(), nv);
  for (const std::uint32_t i : m.indices) ASSERT_LT(i, nv);
  for (const std::uint32_t k : m.triangle_materials) ASSERT_LT(k, m.materials.size());
  for (std::size_t i = 0; i < nv; ++i) {
    ASSERT_TRUE(all_finite(m.positions[i]));
    ASSERT_NEAR(length(m.normals[i]), 1.0, 1e-6);
    ASSERT_NEAR(length(m.tangents[i]), 1.0, 1e-6);
    ASSERT_TRUE(std::isfinite(m.us[i]) && std::isfinite(m.vs[i]));
  }
}

TriangleMesh load(const std::string& relative) { return load_mesh(kModels + "/" + relative); }

TEST(AssimpTestModels, EveryFormatLoads) {
  REQUIRE_TESTMODELS();
  // One real model per format the issue names, with what each must hold.
  struct Case {
    std::string file;
    std::size_t min_triangles;
  };
  const std::vector<Case> cases = {
      {"OBJ/spider.obj", 1000},                                           // OBJ + MTL with textures
      {"glTF2/BoxTextured-glTF/BoxTextured.gltf", 12},                    // external .bin and .png
      {"glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf", 12},           // data: URIs
      {"glTF2/BoxTextured-glTF-Binary/BoxTextured.glb", 12},              // .glb
      {"PLY/cube.ply", 12},
      {"STL/Spider_ascii.stl", 1000},
      {"STL/Spider_binary.stl", 1000},
      {"FBX/box.fbx", 12},
      {"Collada/duck.dae", 1000},
      {"3DS/fels.3ds", 100},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const TriangleMesh m = load(c.file);
    expect_valid(m, c.file);
    EXPECT_GE(m.triangle_count(), c.min_triangles);
  }
}

TEST(AssimpTestModels, EveryModelOfTheSetLoadsOrIsAnInputError) {
  REQUIRE_TESTMODELS();
  // Every model of the formats we name, the broken ones included: a valid mesh or an
  // InputError that names a file, never a crash or another exception.
  const std::vector<std::string> extensions = {".obj", ".gltf", ".glb", ".ply", ".stl", ".fbx", ".dae", ".3ds"};
  int loaded = 0, refused = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kModels)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) continue;
    const std::string path = entry.path().string();
    try {
      expect_valid(load_mesh(path), path);
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_FALSE(e.file().empty()) << path;
      EXPECT_FALSE(e.expected().empty()) << path;
      ++refused;
    }
  }
  std::printf("assimp-testmodels: %d models loaded, %d refused with a message\n", loaded, refused);
  EXPECT_GE(loaded, 80);
}

TEST(AssimpTestModels, BrokenFilesAreRefusedByName) {
  REQUIRE_TESTMODELS();
  struct Case {
    std::string file;
    std::string message;  // a fragment of the message
  };
  const std::vector<Case> cases = {
      {"invalid/empty.obj", "no triangles"},
      {"invalid/malformed.obj", "line"},
      {"invalid/empty.ply", "empty"},
      {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", ""},
      {"glTF2/MissingBin/BoxTextured.gltf", "BoxTextured0.bin"},
      {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "non-finite"},
      {"glTF2/wrongTypes/badArray.gltf", "primitives"},
      {"glTF2/TestNoRootNode/NoScene.gltf", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    try {
      load(c.file);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
}

TEST(AssimpTestModels, GltfMaterialsAndTexturesAreRead) {
  REQUIRE_TESTMODELS();
  const TriangleMesh m = load("glTF2/BoxTextured-glTF/BoxTextured.gltf");
  ASSERT_EQ(m.materials.size(), 1u);
  const MeshMaterial& mat = m.materials[0];
  EXPECT_EQ(mat.model, MeshMaterial::Model::metallic_roughness);
  EXPECT_NEAR(mat.metallic, 0.0, 1e-6);  // the file's metallicFactor
  EXPECT_NEAR(mat.roughness, 1.0, 1e-6);
  EXPECT_TRUE(std::filesystem::is_regular_file(mat.diffuse_texture)) << mat.diffuse_texture;

  const TriangleMesh glb = load("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb");
  ASSERT_EQ(glb.embedded_textures.size(), 1u);
  EXPECT_EQ(glb.materials[0].diffuse_texture, "*0");
  EXPECT_EQ(glb.embedded_textures[0].extension, "png");
  EXPECT_EQ(glb.embedded_textures[0].bytes.substr(1, 3), "PNG");
}

// ---------------------------------------------------------------------------------------------
// Models the tests write.
// ---------------------------------------------------------------------------------------------

/// Two unit squares side by side in z = 0, the left one in material "red", the right in "blue".
std::string two_part_obj(const std::string& mtllib) {
  return "mtllib " + mtllib +
         "\n"
         "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
         "usemtl red\nf 1 2 3 4\n"
         "usemtl blue\nf 2 5 6 3\n";
}
const std::string kTwoPartMtl =
    "newmtl red\nKd 0.8 0.1 0.1\nKs 0.2 0.2 0.2\nNs 50\n"
    "newmtl blue\nKd 0.1 0.1 0.7\nKs 0.5 0.5 0.5\nNs 400\nmap_Kd wood.png\nmap_Bump -bm 2 bumps.png\n";

TEST(LoadMesh, ObjMaterialsArePerTriangleAndReadFromTheMtl) {
  TempDir dir;
  write_text(dir.file("parts.mtl"), kTwoPartMtl);
  write_text(dir.file("parts.obj"), two_part_obj("parts.mtl"));
  const TriangleMesh m = load_mesh(dir.file("parts.obj"));
  expect_valid(m, "parts.obj");
  ASSERT_EQ(m.triangle_count(), 4u);
  std::map<std::string, const MeshMaterial*> by_name;
  for (const MeshMaterial& mat : m.materials) by_name[mat.name] = &mat;
  ASSERT_TRUE(by_name.count("red") && by_name.count("blue"));
  const MeshMaterial& red = *by_name["red"];
  const MeshMaterial& blue = *by_name["blue"];
  EXPECT_EQ(red.model, MeshMaterial::Model::phong);
  EXPECT_NEAR(red.diffuse.x, 0.8, 1e-6);
  EXPECT_NEAR(red.specular.y, 0.2, 1e-6);
  EXPECT_NEAR(red.shininess, 50, 1e-6);
  EXPECT_NEAR(blue.shininess, 400, 1e-6);
  EXPECT_EQ(blue.diffuse_texture, dir.file("wood.png"));
  EXPECT_EQ(blue.height_texture, dir.file("bumps.png"));
  EXPECT_NEAR(blue.bump_scale, 2, 1e-6);
  // Each triangle keeps its part's material: the left square's triangles lie at x < 1.
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    double cx = 0;
    for (int k = 0; k < 3; ++k) cx += m.positions[m.indices[3 * t + k]].x / 3;
    EXPECT_EQ(m.materials[m.triangle_materials[t]].name, cx < 1 ? "red" : "blue") << "triangle " << t;
  }
  // The two parts share the edge x = 1, and with no file normals they are smoothed across it.
  EXPECT_TRUE(m.automatic_normals);
}

// Our OBJ reader keeps the geometry, Assimp says what each usemtl group means: the groups in
// any order, repeated, with spaces in a name or a comment after it, unknown to the library,
// or before any usemtl.
TEST(LoadMesh, ObjGroupsKeepTheirMaterialsInTheLibrarysOrder) {
  TempDir dir;
  write_text(dir.file("groups.mtl"), "newmtl b\nKd 0.1 0.2 0.3\nnewmtl a\nKd 0.4 0.5 0.6\nnewmtl two words\nKd 0.7 0.8 0.9\n");
  // Triangle t lies at x = t (its centroid's x = t + 1/3), so each is told apart by its place.
  std::string obj = "mtllib groups.mtl\n";
  for (int t = 0; t < 6; ++t) obj += "v " + std::to_string(t) + " 0 0\nv " + std::to_string(t + 1) + " 0 0\nv " + std::to_string(t) + " 1 0\n";
  const auto face = [](int t) { return "f " + std::to_string(3 * t + 1) + " " + std::to_string(3 * t + 2) + " " + std::to_string(3 * t + 3) + "\n"; };
  obj += face(0) + "usemtl a\n" + face(1) + "usemtl b  # a comment\n" + face(2) + "usemtl a\n" + face(3) +
         "usemtl two words\n" + face(4) + "usemtl nowhere\n" + face(5);
  write_text(dir.file("groups.obj"), obj);
  const TriangleMesh m = load_mesh(dir.file("groups.obj"));
  expect_valid(m, "groups.obj");
  ASSERT_EQ(m.triangle_count(), 6u);
  const std::vector<std::string> expected{"DefaultMaterial", "a", "b", "a", "two words", "nowhere"};
  std::vector<std::string> names;
  for (std::size_t t = 0; t < 6; ++t) {
    const std::uint32_t i = m.indices[3 * t];
    const auto place = static_cast<std::size_t>(std::lround(m.positions[i].x));
    ASSERT_LT(place, 6u);
    EXPECT_EQ(m.materials[m.triangle_materials[t]].name, expected[place]) << "triangle at x = " << place;
  }
  for (const MeshMaterial& mat : m.materials) names.push_back(mat.name);
  // The library's order (b before a), as Assimp lists the materials, whatever order they are used in.
  const auto at = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
  EXPECT_LT(at("b"), at("a"));
  EXPECT_LT(at("a"), at("two words"));
  for (const MeshMaterial& mat : m.materials) {
    if (mat.name == "a") {
      EXPECT_NEAR(mat.diffuse.y, 0.5, 1e-6);
    }
    if (mat.name == "two words") {
      EXPECT_NEAR(mat.diffuse.z, 0.9, 1e-6);
    }
  }
}

// The reader keeps the file's numbers in double precision, and corners that repeat a
// (v, vt, vn) triple share one vertex while a position with two UVs (a seam) gives two.
TEST(LoadMesh, ObjCornersWeldByTheirTripleAndKeepDoublePrecision) {
  TempDir dir;
  write_text(dir.file("seam.obj"),
             "v 0 0 0\nv 1.6575 0 0\nv 0 1 0\nv 1.6575 1 0.1234567890123\n"
             "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0.5\n"
             "vn 0 0 1\n"
             "f 1/1/1 2/2/1 3/3/1\nf 2/2/1 4/4/1 3/3/1\nf 2/5/1 4/4/1 3/3/1\n");
  const TriangleMesh m = load_mesh(dir.file("seam.obj"));
  // Triples: 1/1, 2/2, 3/3, 4/4, 2/5: five vertices for nine corners.
  EXPECT_EQ(m.positions.size(), 5u);
  bool found = false;
  for (const Vec3& p : m.positions) found = found || (p.x == 1.6575 && p.z == 0.1234567890123);
  EXPECT_TRUE(found) << "the file's decimal values, as doubles";
  EXPECT_FALSE(m.automatic_uvs);
  EXPECT_FALSE(m.automatic_normals);
}

TEST(LoadMesh, MtlBumpAndNormKeywordsNameTheirMaps) {
  TempDir dir;
  write_text(dir.file("maps.mtl"), "newmtl a\nKd 0.5 0.5 0.5\nbump height.png\nnewmtl b\nKd 0.5 0.5 0.5\nnorm normals.png\n");
  write_text(dir.file("maps.obj"), "mtllib maps.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                   "usemtl a\nf 1 2 3\nusemtl b\nf 1 3 4\n");
  const TriangleMesh m = load_mesh(dir.file("maps.obj"));
  ASSERT_EQ(m.materials.size(), 2u);
  const MeshMaterial& a = m.materials[0].name == "a" ? m.materials[0] : m.materials[1];
  const MeshMaterial& b = m.materials[0].name == "b" ? m.materials[0] : m.materials[1];
  EXPECT_EQ(a.height_texture, dir.file("height.png"));
  EXPECT_EQ(a.normal_texture, "");
  EXPECT_EQ(b.normal_texture, dir.file("normals.png"));
}

TEST(LoadMesh, AMissingOrUnreadableMaterialLibraryIsNamed) {
  TempDir dir;
  write_text(dir.file("parts.obj"), two_part_obj("absent.mtl"));
  try {
    load_mesh(dir.file("parts.obj"));
    ADD_FAILURE() << "loaded without its .mtl";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("absent.mtl")) << e.what();
    EXPECT_NE(std::string(e.what()).find("parts.obj"), std::string::npos) << e.what();
  }
  // A FIFO as the library: refused at once, not read (which would block).
  ASSERT_EQ(mkfifo(dir.file("fifo.mtl").c_str(), 0600), 0);
  write_text(dir.file("fifo.obj"), two_part_obj("fifo.mtl"));
  try {
    load_mesh(dir.file("fifo.obj"));
    ADD_FAILURE() << "loaded with a FIFO as its .mtl";
  } catch (const InputError& e) {
    EXPECT_NE(e.expected().find("FIFO"), std::string::npos) << e.what();
  }
}

TEST(LoadMesh, Utf16ObjIsRefusedWithAClearMessage) {
  TempDir dir;
  std::string text = "\xff\xfe";
  for (const char c : std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")) text += c, text += '\0';
  write_text(dir.file("utf16.obj"), text);
  try {
    load_mesh(dir.file("utf16.obj"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(e.expected().find("UTF-16"), std::string::npos) << e.what();
  }
}

/// A glTF 2.0 file with one triangle in an embedded buffer (a data: URI), placed by a node
/// that translates by (10, 0, 0) and scales by 2 under a parent that translates by (0, 5, 0).
std::string translated_triangle_gltf() {
  // Buffer: 3 float positions (0,0,0) (1,0,0) (0,1,0), then 3 uint16 indices 0 1 2 (+2 pad).
  const std::string base64 = "AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA=";
  return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
  "nodes": [{"translation": [0, 5, 0], "children": [1]}, {"mesh": 0, "translation": [10, 0, 0], "scale": [2, 2, 2]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
  "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
         base64 + R"("}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})";
}

TEST(LoadMesh, NodeTransformsAreApplied) {
  TempDir dir;
  write_text(dir.file("moved.gltf"), translated_triangle_gltf());
  const TriangleMesh m = load_mesh(dir.file("moved.gltf"));
  expect_valid(m, "moved.gltf");
  ASSERT_EQ(m.triangle_count(), 1u);
  Vec3 lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  for (const Vec3& p : m.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  // (0,0,0) (1,0,0) (0,1,0), scaled by 2, then moved by (10, 5, 0).
  EXPECT_NEAR(lo.x, 10, 1e-6);
  EXPECT_NEAR(hi.x, 12, 1e-6);
  EXPECT_NEAR(lo.y, 5, 1e-6);
  EXPECT_NEAR(hi.y, 7, 1e-6);
  EXPECT_TRUE(m.automatic_normals);  // the file has none: made from the triangle
  EXPECT_NEAR(std::fabs(m.normals[0].z), 1.0, 1e-9);
}

TEST(LoadMesh, GltfWithAMissingBufferNamesIt) {
  TempDir dir;
  std::string text = translated_triangle_gltf();
  const auto at = text.find("data:application");
  const auto end = text.find('"', at);
  text.replace(at, end - at, "triangle.bin");
  write_text(dir.file("external.gltf"), text);
  try {
    load_mesh(dir.file("external.gltf"));
    ADD_FAILURE() << "loaded without its buffer";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle.bin"), std::string::npos) << e.what();
  }
}

TEST(LoadMesh, AMalformedPlyHeaderIsRefusedBeforeAssimpReadsIt) {
  // Found by fuzz_mesh: Assimp's PLY reader never returns on this header (a property line
  // with a name but no type, then body lines before any end_header).
  TempDir dir;
  write_text(dir.file("hang.ply"),
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_iv\r\nv 0 1 0\r\nf 2 2 3\r\n 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  try {
    load_mesh(dir.file("hang.ply"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "header line 9") << e.what();
    EXPECT_NE(e.expected().find("PLY header statement"), std::string::npos) << e.what();
  }
  write_text(dir.file("endless.ply"), "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  try {
    load_mesh(dir.file("endless.ply"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(e.expected().find("no end_header"), std::string::npos) << e.what();
  }
}

TEST(LoadMesh, AReaderThatCrashesOrHangsIsAnInputError) {
  // The model is read in a child process: a crash there, or a reader that never ends, is an
  // error naming the file (faults injected into the child, docs/RELIABILITY.md).
  TempDir dir;
  write_text(dir.file("t.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  struct Env {
    const char* name;
    ~Env() { unsetenv(name); }
  };
  {
    setenv("INKMAT_MESH_READER_FAULT", "crash", 1);
    const Env restore{"INKMAT_MESH_READER_FAULT"};
    try {
      load_mesh(dir.file("t.obj"));
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), dir.file("t.obj"));
      EXPECT_NE(e.expected().find("crashed"), std::string::npos) << e.what();
    }
  }
  {
    setenv("INKMAT_MESH_READER_FAULT", "hang", 1);
    setenv("INKMAT_MESH_READER_SECONDS", "1", 1);
    const Env restore{"INKMAT_MESH_READER_FAULT"}, restore_seconds{"INKMAT_MESH_READER_SECONDS"};
    try {
      load_mesh(dir.file("t.obj"));
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      EXPECT_NE(e.expected().find("longer than 1 s"), std::string::npos) << e.what();
    }
  }
  // Without a fault, the child's mesh is the one read here, bit for bit.
  const TriangleMesh isolated = load_mesh(dir.file("t.obj")), here = load_mesh_in_process(dir.file("t.obj"));
  EXPECT_EQ(isolated.positions.size(), here.positions.size());
  for (std::size_t i = 0; i < here.positions.size(); ++i) {
    EXPECT_EQ(isolated.positions[i].x, here.positions[i].x);
    EXPECT_EQ(isolated.normals[i].z, here.normals[i].z);
    EXPECT_EQ(isolated.tangents[i].x, here.tangents[i].x);
  }
  EXPECT_EQ(isolated.indices, here.indices);
  EXPECT_EQ(isolated.triangle_materials, here.triangle_materials);
}

TEST(LoadMesh, AMalformedPlyFaceDoesNotAbortTheReader) {
  // Found by fuzz_mesh in CI: on this face line Assimp's triangulation step failed its
  // assertion and aborted the process; polygons are now triangulated by us.
  TempDir dir;
  write_text(dir.file("face.ply"),
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n[3 0 1 2*");
  try {
    const TriangleMesh m = load_mesh_in_process(dir.file("face.ply"));
    expect_valid(m, "face.ply");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir.file("face.ply"));
  }
}

TEST(LoadMesh, AGlbChunkLongerThanTheFileIsRefusedBeforeItIsAllocated) {
  // Found by fuzz_mesh: a 32-byte .glb whose JSON chunk claims 1.2 GB, which Assimp allocated.
  TempDir dir;
  const std::string glb("glTF\x02\0\0\0\x4c\x02\0\0\x04\x02\0\x4aJSON{\"assplety\nf", 32);
  write_text(dir.file("big.glb"), glb);
  try {
    load_mesh_in_process(dir.file("big.glb"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "header") << e.what();  // its total length (588) is past the file's 32 bytes too
  }
}

TEST(LoadMesh, PointsAndLinesOnlyHaveNoTriangles) {
  TempDir dir;
  write_text(dir.file("points.ply"),
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  try {
    load_mesh(dir.file("points.ply"));
    ADD_FAILURE() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(e.expected().find("no triangles"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace inkmat
