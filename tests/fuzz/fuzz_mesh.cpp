// libFuzzer target: the mesh reader (scene/mesh.h: load_mesh, an OBJ through the text check and Assimp) and the Embree scene built on
// what it returns.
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

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = inkmat_fuzz::write_scratch_file("input.obj", data, size);
  try {
    const inkmat::TriangleMesh mesh = inkmat::load_mesh(path);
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
