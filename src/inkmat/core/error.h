#pragma once
// Two kinds of failure (STYLE practice 5):
//  * InputError — the user's input is wrong. It names the file, the place inside it (a JSON
//    path such as `material.brdf.lobes[0].n`, or a line of an OBJ file) and what was expected.
//    The CLI prints it and exits with code 2.
//  * INKMAT_CHECK — a broken invariant of our own code; always on, prints both sides.
#include <sstream>
#include <stdexcept>
#include <string>

namespace inkmat {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, std::string what)
      : std::runtime_error(compose(file, where, what)),
        file_(std::move(file)), where_(std::move(where)), what_(std::move(what)) {}
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& expected() const { return what_; }

 private:
  static std::string compose(const std::string& file, const std::string& where, const std::string& what) {
    // A message without a file (a flag, a budget) starts at its place.
    std::string s = file;
    if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
    return s.empty() ? what : s + ": " + what;
  }
  std::string file_, where_, what_;
};

[[noreturn]] void check_failed(const char* expr, const char* file, int line, const std::string& detail);

}  // namespace inkmat

#define INKMAT_CHECK(cond, detail)                                                 \
  do {                                                                             \
    if (!(cond)) {                                                                 \
      std::ostringstream inkmat_check_os_;                                         \
      inkmat_check_os_ << detail;                                                  \
      ::inkmat::check_failed(#cond, __FILE__, __LINE__, inkmat_check_os_.str());   \
    }                                                                              \
  } while (0)
