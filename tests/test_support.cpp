#include "test_support.h"

#include <inkmat/core/error.h>
#include <inkmat/scene/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>

#include <string>
#include <vector>

namespace inkmat::testing {

std::string shared_data_dir() {
  if (const char* env = std::getenv("INKMAT_SHARED_DATA")) return env;
  const std::filesystem::path p = INKMAT_SHARED_DATA;
  return std::filesystem::is_directory(p) ? p.lexically_normal().string() : std::string();
}

TempDir::TempDir() {
  std::random_device rd;
  const auto base = std::filesystem::temp_directory_path();
  for (;;) {
    path_ = base / ("inkmat-test-" + std::to_string(rd()));
    if (std::filesystem::create_directory(path_)) break;
  }
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

CommandResult run_cli(const std::string& args) {
  CommandResult result;
  const std::string command = std::string("'") + INKMAT_CLI + "' " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer{};
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) result.output.append(buffer.data(), n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

bool sanitized() { return std::getenv("INKMAT_SANITIZED") != nullptr; }

bool well_formed_xml(const std::string& text, std::string& why) {
  std::vector<std::string> open;
  std::size_t i = 0;
  while ((i = text.find('<', i)) != std::string::npos) {
    const std::size_t end = text.find('>', i);
    if (end == std::string::npos) { why = "unclosed '<'"; return false; }
    std::string tag = text.substr(i + 1, end - i - 1);
    i = end + 1;
    if (tag.starts_with("?") || tag.starts_with("!--")) continue;
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) { why = "unbalanced quotes in <" + tag + ">"; return false; }
    const bool closing = tag.starts_with("/");
    const bool self = tag.ends_with("/");
    std::string name = tag.substr(closing ? 1 : 0);
    name = name.substr(0, name.find_first_of(" /"));
    if (closing) {
      if (open.empty() || open.back() != name) { why = "mismatched </" + name + ">"; return false; }
      open.pop_back();
    } else if (!self) {
      open.push_back(name);
    }
  }
  if (!open.empty()) { why = "unclosed <" + open.back() + ">"; return false; }
  return true;
}

EdgeStats neighbour_differences(const Image& h, bool horizontal, int period) {
  const int w = h.width(), ht = h.height();
  EdgeStats s;
  std::size_t interior_count = 0, wrap_count = 0;
  for (int y = 0; y < ht; ++y)
    for (int x = 0; x < w; ++x) {
      const bool wraps = horizontal ? x == w - 1 : y == ht - 1;
      if (!wraps && ((horizontal ? x : y) + 1) % period != 0) continue;
      const int x1 = horizontal ? (x + 1) % w : x, y1 = horizontal ? y : (y + 1) % ht;
      const double d = std::fabs(static_cast<double>(h.at(x1, y1) - h.at(x, y)));
      if (wraps) {
        s.wrap_mean += d;
        s.wrap_max = std::max(s.wrap_max, d);
        ++wrap_count;
      } else {
        s.interior_mean += d;
        s.interior_max = std::max(s.interior_max, d);
        ++interior_count;
      }
    }
  s.interior_mean /= static_cast<double>(interior_count);
  s.wrap_mean /= static_cast<double>(wrap_count);
  if (period > 1) {
    s.interior_mean = 0;
    const int lines = horizontal ? w : ht, along = horizontal ? ht : w;
    for (int p = period - 1; p + 1 < lines; p += period) {
      double m = 0;
      for (int q = 0; q < along; ++q)
        m += horizontal ? std::fabs(static_cast<double>(h.at(p + 1, q) - h.at(p, q)))
                        : std::fabs(static_cast<double>(h.at(q, p + 1) - h.at(q, p)));
      s.interior_mean = std::max(s.interior_mean, m / along);
    }
  }
  return s;
}

double angle_diff_mod(double a, double b, double period) {
  const double d = std::fmod(std::fabs(a - b), period);
  return std::min(d, period - d);
}

void expect_scene_input_error(const std::string& scene_text, const std::string& file_label, const std::string& where,
                              const std::vector<std::string>& fragments) {
  try {
    load_scene_json(scene_text, file_label, "");
    ADD_FAILURE() << "accepted: " << scene_text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file_label) << e.what();
    EXPECT_EQ(e.where(), where) << e.what();
    const std::string what = e.what();
    for (const std::string& f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  }
}

}  // namespace inkmat::testing
