// libFuzzer target: the scene reader (scene/scene.h) — JSON, presets merged under the scene's
// material keys, procedural and file maps, meshes, light probes — and the job estimate made
// from the scene before any rendering (pipeline.h).
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>

#include <inkmat/core/error.h>
#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat_fuzz::apply_fuzz_budget();
  // The files the seed scenes name (tests/fuzz/corpus/scene/*.json), small and valid.
  const std::string& dir = inkmat_fuzz::scratch_dir();
  inkmat::Image normals = inkmat::Image::rgb(16, 16);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) normals.set_rgb(x, y, {0.5 + 0.02 * (x % 4), 0.5, 1.0});
  inkmat::write_png(normals, dir + "/normal.png");
  inkmat::write_png(inkmat::Image::gray(8, 8, 0.6f), dir + "/diffuse.png");
  inkmat::write_exr(inkmat::Image::rgb(32, 16), dir + "/probe.exr");
  std::ofstream(dir + "/mesh.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 0\nvt 0 1\n"
                                      "f 1/1 2/2 3/3\nf 1/1 2/2 4/3\nf 1/1 3/2 4/3\nf 2/1 3/2 4/3\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const inkmat::Scene scene = inkmat::load_scene_json(text, "scene.json", inkmat_fuzz::scratch_dir());
    // The job's estimate is made from any scene the reader accepts: finite and positive.
    const inkmat::JobEstimate job = inkmat::estimate_pipeline(scene, {});
    if (!(job.bytes() > 0 && std::isfinite(job.bytes()) && job.seconds() >= 0 && std::isfinite(job.seconds()))) __builtin_trap();
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
