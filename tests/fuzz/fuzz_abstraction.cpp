// libFuzzer target: the saved-abstraction reader (abstraction/abstraction.h: load_abstraction)
// and the ink engine on whatever it accepts. The input is abstraction.json; beside it lie the
// EXR maps of a real 48x48 abstraction of the default scene, made once at start-up, which the
// seed corpus names (tests/fuzz/corpus/abstraction/).
#include <cstdint>
#include <filesystem>
#include <string>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/error.h>
#include <inkmat/ink/engine.h>
#include <inkmat/pipeline/pipeline.h>
#include <inkmat/scene/scene.h>

#include "fuzz_support.h"

namespace {
std::string abstraction_dir() { return inkmat_fuzz::scratch_dir() + "/abstraction"; }
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat::Scene scene = inkmat::default_scene();
  scene.camera.width = scene.camera.height = 48;
  inkmat::PipelineOptions options;
  options.until = inkmat::PipelineStop::abstraction;
  inkmat::save_abstraction(inkmat::run_pipeline(scene, options).abstraction, abstraction_dir());
  std::filesystem::remove(abstraction_dir() + "/abstraction.json");
  inkmat_fuzz::apply_fuzz_budget();  // after the set-up, which renders the default scene
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  inkmat_fuzz::write_scratch_file("abstraction/abstraction.json", data, size);
  try {
    const inkmat::Abstraction a = inkmat::load_abstraction(abstraction_dir());
    (void)inkmat::draw_ink(a, inkmat::InkStyle{});
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
