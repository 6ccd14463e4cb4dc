#include <inkmat/core/parallel.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <inkmat/core/error.h>

namespace inkmat {

namespace {

// INKMAT_THREADS caps the pool for the rest of the process. The control is never destroyed:
// it must outlive every parallel call, those run from static destructors included.
void apply_thread_limit() {
  static const tbb::global_control* const limit = []() -> const tbb::global_control* {
    const char* env = std::getenv("INKMAT_THREADS");
    if (env == nullptr || *env == '\0') return nullptr;
    // Digits only, 1 .. kMaxThreads: "abc" or "-2" is the user's mistake, not "no limit".
    constexpr int kMaxThreads = 1024;
    const std::string text(env);
    int n = 0;
    const bool digits = text.size() <= 4 && text.find_first_not_of("0123456789") == std::string::npos;
    if (digits) n = std::stoi(text);
    if (!digits || n < 1 || n > kMaxThreads)
      throw InputError("INKMAT_THREADS", "", "expected a whole number of threads from 1 to " + std::to_string(kMaxThreads) +
                                                 " (the environment variable), got '" + text + "'");
    return new tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(n));
  }();
  static_cast<void>(limit);
}

}  // namespace

int thread_count() {
  apply_thread_limit();
  const std::size_t allowed = tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism);
  return static_cast<int>(std::min(allowed, static_cast<std::size_t>(tbb::this_task_arena::max_concurrency())));
}

int thread_slot_count() {
  apply_thread_limit();
  return tbb::this_task_arena::max_concurrency();
}

void parallel_for(std::size_t n, std::size_t grain,
                  const std::function<void(std::size_t, std::size_t, int)>& body) {
  if (n == 0) return;
  apply_thread_limit();
  grain = std::max<std::size_t>(1, grain);
  const std::size_t chunks = (n + grain - 1) / grain;
  // The range is of chunk indices, split by simple_partitioner down to single chunks, so the
  // chunk bounds are multiples of `grain` (callers index per-chunk results by begin / grain)
  // and never depend on the thread count. Isolation: while a thread waits for this loop's
  // chunks it only runs this loop's tasks (and those nested in them), never a task of an
  // enclosing loop, which could reenter the caller's per-thread scratch or stall this loop
  // behind a whole unrelated render.
  tbb::this_task_arena::isolate([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, chunks, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          const int thread = tbb::this_task_arena::current_thread_index();
          for (std::size_t c = r.begin(); c < r.end(); ++c) body(c * grain, std::min(n, c * grain + grain), thread);
        },
        tbb::simple_partitioner());
  });
}

void parallel_invoke(const std::function<void()>& first, const std::function<void()>& second) {
  apply_thread_limit();
  tbb::this_task_arena::isolate([&] { tbb::parallel_invoke(first, second); });
}

}  // namespace inkmat
