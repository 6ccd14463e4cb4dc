#include <inkmat/core/interrupt.h>

#include <atomic>
#include <csignal>
#include <cstring>

#include <unistd.h>

namespace inkmat {

namespace {

// Fixed slots, so that the handler touches no allocator and no lock (async-signal-safe: it only
// reads these and calls unlink and _exit).
constexpr int kSlots = 256;
constexpr std::size_t kPathBytes = 4096;
enum SlotState : int { kFree = 0, kFilling = 1, kArmed = 2 };
std::atomic<int> g_state[kSlots];
char g_path[kSlots][kPathBytes];

extern "C" void remove_temporaries_and_exit(int signal_number) {
  for (int i = 0; i < kSlots; ++i)
    if (g_state[i].load(std::memory_order_acquire) == kArmed) ::unlink(g_path[i]);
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

RemoveOnInterrupt::RemoveOnInterrupt(const std::string& path) {
  if (path.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_state[i].compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) {
      std::memcpy(g_path[i], path.c_str(), path.size() + 1);
      g_state[i].store(kArmed, std::memory_order_release);
      slot_ = i;
      return;
    }
  }
}

RemoveOnInterrupt::~RemoveOnInterrupt() {
  if (slot_ >= 0) g_state[slot_].store(kFree, std::memory_order_release);
}

}  // namespace inkmat
