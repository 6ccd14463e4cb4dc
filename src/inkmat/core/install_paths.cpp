#include <inkmat/core/install_paths.h>

#include <dlfcn.h>

#include <algorithm>
#include <mutex>

#ifndef INKMAT_INSTALL_HELPER_DIR
#define INKMAT_INSTALL_HELPER_DIR ""
#endif

namespace inkmat {

namespace {
std::mutex& set_folder_mutex() {
  static std::mutex m;
  return m;
}
std::filesystem::path& set_folder() {  // a function's static: set from other files' static initialisers
  static std::filesystem::path folder;
  return folder;
}
}  // namespace

void set_helper_folder(const std::filesystem::path& folder) {
  const std::lock_guard<std::mutex> lock(set_folder_mutex());
  set_folder() = folder;
}

std::vector<std::filesystem::path> helper_folders() {
  namespace fs = std::filesystem;
  std::vector<fs::path> folders;
  const auto add = [&](const fs::path& p) {
    if (!p.empty() && std::find(folders.begin(), folders.end(), p) == folders.end()) folders.push_back(p);
  };
  {
    const std::lock_guard<std::mutex> lock(set_folder_mutex());
    add(set_folder());
  }
  std::error_code ec;
  fs::path self;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&helper_folders), &info) != 0 && info.dli_fname != nullptr && *info.dli_fname)
    self = fs::weakly_canonical(info.dli_fname, ec);
  if (self.empty() || ec) self = fs::read_symlink("/proc/self/exe", ec);  // (dladdr names the main program "")
  if (!self.empty()) {
    const fs::path folder = self.parent_path();
    add(folder);
    add((folder / ".." / "libexec" / "inkmat").lexically_normal());
  }
  add(INKMAT_INSTALL_HELPER_DIR);
  return folders;
}

}  // namespace inkmat
