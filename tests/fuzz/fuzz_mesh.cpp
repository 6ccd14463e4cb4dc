// libFuzzer target: the mesh reader (scene/mesh.h: load_mesh_in_process: an OBJ through our reader and
// its .mtl through Assimp, glTF, PLY and STL through Assimp) and the Embree scene built on what it returns.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <inkmat/core/error.h>
#include <inkmat/scene/mesh.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat_fuzz::apply_fuzz_budget();
  return 0;
}

/// The file name the input is written under, by its first bytes, so that one target drives
/// Assimp's glTF, binary glTF, PLY and STL readers as well as the OBJ check and reader.
std::string name_for(const std::uint8_t* data, std::size_t size) {
  const std::string head(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 8));
  if (head.rfind("{", 0) == 0) return "input.gltf";
  if (head.rfind("glTF", 0) == 0) return "input.glb";
  if (head.rfind("ply", 0) == 0) return "input.ply";
  if (head.rfind("solid", 0) == 0 || head.rfind("STL", 0) == 0) return "input.stl";
  return "input.obj";
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = inkmat_fuzz::write_scratch_file(name_for(data, size), data, size);
  try {
    const inkmat::TriangleMesh mesh = inkmat::load_mesh_in_process(path);
    // What the reader promises (mesh.h): indices in range, unit normals, finite positions.
    if (mesh.triangle_count() == 0) __builtin_trap();
    for (std::uint32_t i : mesh.indices)
      if (i >= mesh.positions.size()) __builtin_trap();
    for (const inkmat::Vec3& n : mesh.normals)
      if (!(std::abs(inkmat::length(n) - 1) < 1e-3)) __builtin_trap();
    const inkmat::MeshIntersector intersector(std::make_shared<inkmat::TriangleMesh>(mesh));
    const inkmat::Vec3 at = mesh.positions[mesh.indices[0]];
    (void)intersector.intersect({at + inkmat::Vec3{0, 0, 10}, {0, 0, -1}});
    (void)intersector.intersect({at + inkmat::Vec3{1e30, 0, 1e30}, {-1, 0, -1}});  // beyond Embree's range
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
