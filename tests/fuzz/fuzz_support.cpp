#include "fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <inkmat/core/budget.h>
#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>

namespace inkmat_fuzz {

namespace {
struct ScratchDir {
  std::string path;
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "inkmat-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a scratch folder in " + tmpl);
    path = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};
}  // namespace

const std::string& scratch_dir() {
  static const ScratchDir dir;
  return dir.path;
}

std::string write_scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
  return path;
}

void init_fuzz_process() {
  // Before anything starts oneTBB's workers: with them, LeakSanitizer's exit-time scan now and
  // then crashes its own tracer (seen in fork mode, where every job exits).
  setenv("INKMAT_THREADS", "1", 1);
  // The image codec module loads on first use (about 0.5 s instrumented): load it now, so that
  // the first input of a process is timed for itself.
  const std::string probe = scratch_dir() + "/codec-warm-up.png";
  inkmat::write_png(inkmat::Image::gray(2, 2, 0.5f), probe);
  (void)inkmat::read_image(probe);
  std::filesystem::remove(probe);
}

void apply_fuzz_budget() {
  // 256 MB and 0.05 s of estimated work (optimised, on the reference machine; instrumented it
  // runs about ten times slower, within the run's 1 s timeout): an input that needs more is
  // refused by the same checks that refuse a user's job over --max-memory.
  inkmat::set_resource_budget({std::int64_t{256} << 20, 0.05});
}

}  // namespace inkmat_fuzz
