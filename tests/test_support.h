#pragma once
// Shared helpers for the test suite: where ../shared/data is, temporary folders, running the CLI.
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <inkmat/core/image.h>

namespace inkmat::testing {

/// ../shared/data beside the clone, or "" when absent.
std::string shared_data_dir();

/// Path of a file under ../shared/data; calls GTEST_SKIP (via the macro below) when absent.
#define INKMAT_REQUIRE_SHARED(var, relative)                                                  \
  const std::string var = ::inkmat::testing::shared_data_dir().empty()                        \
                              ? std::string()                                                 \
                              : ::inkmat::testing::shared_data_dir() + "/" + (relative);      \
  if (var.empty() || !std::filesystem::exists(var)) {                                         \
    GTEST_SKIP() << "../shared/data/" << (relative) << " is absent: skipping this test";       \
  }                                                                                           \
  static_assert(true, "")

/// A fresh, empty temporary directory, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};
/// Runs the built inkmat CLI with the given argument string (shell syntax).
CommandResult run_cli(const std::string& args);

/// A small XML well-formedness check: every tag closes in order, attribute quotes balance.
/// On failure `why` says what is wrong.
bool well_formed_xml(const std::string& text, std::string& why);

/// Mean and maximum absolute difference between horizontally (or vertically) adjacent pixels
/// of `h`: over the interior pairs, and over the wrap-around pairs (last column/row to the
/// first) — a tileable map's seam looks like its interior. With `period` > 1, interior pairs
/// are only those across every period-th line, and interior_mean is the largest mean over
/// those lines: the seam of a weave lies between two threads, where the height drops at their
/// (jittered) edges, so it is compared with the other boundaries between threads, not the
/// thread tops.
struct EdgeStats {
  double interior_mean = 0, interior_max = 0, wrap_mean = 0, wrap_max = 0;
};
EdgeStats neighbour_differences(const Image& h, bool horizontal, int period = 1);

/// Uniform doubles in [0, 1) from mt19937_64 (fully specified by the standard; the conversion is
/// ours, so the numbers are the same on every platform).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1p-53; }

 private:
  std::mt19937_64 g_;
};

/// Expects load_scene_json(scene_text) to throw InputError naming `file_label`, at JSON path
/// `where`, with every fragment in its message.
void expect_scene_input_error(const std::string& scene_text, const std::string& file_label, const std::string& where,
                              const std::vector<std::string>& fragments);

/// |a - b| folded into [0, period / 2]: the distance between two orientations (period pi) or
/// directions (2 pi).
double angle_diff_mod(double a, double b, double period = 3.14159265358979323846);

/// True when the suite runs under ASan/UBSan (tests that are slow there use smaller sizes).
bool sanitized();

}  // namespace inkmat::testing
