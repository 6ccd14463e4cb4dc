// libFuzzer target: one image reader (core/image_io.h: read_image), the format chosen at build
// time by INKMAT_FUZZ_EXTENSION ("png", "jpg", "exr", "hdr"): the header check against the size
// limit and the budget, then the decode through the codec module (OpenImageIO).
#include <cmath>
#include <cstdint>
#include <string>

#include <inkmat/core/error.h>
#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  inkmat_fuzz::init_fuzz_process();
  inkmat_fuzz::apply_fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = inkmat_fuzz::write_scratch_file("input." INKMAT_FUZZ_EXTENSION, data, size);
  try {
    // The limit of a scene's maps (SCENE.md: 8192 per side).
    const inkmat::Image img = inkmat::read_image(path, {8192, std::int64_t{8192} * 8192});
    if (img.width() < 1 || img.height() < 1 || img.channels() < 1) __builtin_trap();
  } catch (const inkmat::InputError&) {
  }
  return 0;
}
