#pragma once
// Stopping cleanly on SIGINT and SIGTERM: the temporaries of files being written are removed
// and the process exits at once with 128 + the signal (130, 143), leaving nothing at any output
// path (a target is only ever replaced by renaming a finished temporary onto it).
#include <string>

namespace inkmat {

/// Installs the handlers (once per process; later calls do nothing). The CLI calls it first.
void install_interrupt_cleanup();

/// While it lives, `path` is removed if the process is interrupted (write_atomically holds one
/// for each temporary, a staged output folder one for the folder). A folder is removed with
/// everything in it. At most 256 at a time; past that a path is simply not guarded.
class RemoveOnInterrupt {
 public:
  enum class Kind { file, folder };
  explicit RemoveOnInterrupt(const std::string& path, Kind kind = Kind::file);
  ~RemoveOnInterrupt();
  RemoveOnInterrupt(const RemoveOnInterrupt&) = delete;
  RemoveOnInterrupt& operator=(const RemoveOnInterrupt&) = delete;

 private:
  int slot_ = -1;
};

}  // namespace inkmat
