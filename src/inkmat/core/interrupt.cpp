#include <inkmat/core/interrupt.h>

#include <atomic>
#include <csignal>
#include <cstddef>
#include <cstring>

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace inkmat {

namespace {

// Fixed slots, so that the handler touches no allocator and no lock (async-signal-safe: it only
// reads these and calls unlink and _exit).
constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kArmedFile = 2, kArmedFolder = 3 };
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kPathBytes];

// Removes everything inside the open folder `dir` (and closes it), then nothing else. Only
// system calls: opendir/readdir allocate, so the entries are read with getdents64 into a
// buffer on the stack. Depth is bounded (our staged folders are two or three levels deep).
struct LinuxDirent64Header {  // then the name, NUL-terminated
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
};
constexpr std::size_t kDirentNameOffset = offsetof(LinuxDirent64Header, d_type) + 1;
void empty_folder(int dir, int depth) {
  alignas(8) char buffer[4096];
  // Entries removed while reading may shift the listing, so passes repeat from the start
  // until one removes nothing.
  for (bool removed_any = true; removed_any;) {
    removed_any = false;
    ::lseek(dir, 0, SEEK_SET);
    for (long n; (n = ::syscall(SYS_getdents64, dir, buffer, sizeof buffer)) > 0;) {
      for (long at = 0; at < n;) {
        const auto* entry = reinterpret_cast<const LinuxDirent64Header*>(buffer + at);
        const char* name = buffer + at + kDirentNameOffset;
        at += entry->d_reclen;
        if (name[0] == '.' && (name[1] == 0 || (name[1] == '.' && name[2] == 0))) continue;
        if (::unlinkat(dir, name, 0) == 0) {
          removed_any = true;
          continue;
        }
        if (depth >= 16) continue;
        const int child = ::openat(dir, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
        if (child < 0) continue;
        empty_folder(child, depth + 1);
        if (::unlinkat(dir, name, AT_REMOVEDIR) == 0) removed_any = true;
      }
    }
  }
  ::close(dir);
}

extern "C" void remove_temporaries_and_exit(int signal_number) {
  for (int i = 0; i < kSlots; ++i) {
    const int state = g_state[i].load(std::memory_order_acquire);
    if (state == kArmedFile) {
      ::unlink(g_path[i]);
    } else if (state == kArmedFolder) {
      const int dir = ::open(g_path[i], O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
      if (dir >= 0) empty_folder(dir, 0);
      ::rmdir(g_path[i]);
    }
  }
  ::_exit(128 + signal_number);
}

}  // namespace

void install_interrupt_cleanup() {
  static const bool installed = [] {
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_exit;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return true;
  }();
  (void)installed;
}

RemoveOnInterrupt::RemoveOnInterrupt(const std::string& path, Kind kind) {
  if (path.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_state[i].compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) {
      std::memcpy(g_path[i], path.c_str(), path.size() + 1);
      g_state[i].store(kind == Kind::folder ? kArmedFolder : kArmedFile, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

RemoveOnInterrupt::~RemoveOnInterrupt() {
  if (slot_ >= 0) g_state[slot_].store(kFree, std::memory_order_release);
}

}  // namespace inkmat
