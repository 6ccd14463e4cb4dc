#pragma once
// The one parallel-for of inkmat (STYLE practice 8), on oneTBB's shared thread pool: loops
// nested in loops (a render's stages inside the gallery's concurrent renders) share the same
// threads instead of starting their own. Work is split into FIXED chunks of `grain` items
// whatever the thread count, so per-chunk results reduced in chunk order, and so every
// output, are the same at any thread count.
#include <cstddef>
#include <functional>

namespace inkmat {

/// Threads the loops may use: the machine's cores, or fewer if INKMAT_THREADS (read once, at
/// the first parallel call) or a tbb::global_control in force says so.
int thread_count();

/// Upper bound (exclusive) of the `thread` index a body sees: size per-thread scratch by it.
/// It may exceed thread_count() when a limit is in force.
int thread_slot_count();

/// Calls body(begin, end, thread) once per chunk [c * grain, min(n, (c + 1) * grain)) of
/// [0, n), chunks running concurrently. `thread` is in [0, thread_slot_count()) and no two
/// chunks running at the same time share it: use it for scratch only, never to collect
/// results (which chunk a thread gets depends on timing). An exception from a body stops
/// handing out chunks and the first one reaches the caller.
void parallel_for(std::size_t n, std::size_t grain,
                  const std::function<void(std::size_t begin, std::size_t end, int thread)>& body);

/// Rows of a width x height image in tiles of `rows_per_tile` rows: body(y0, y1, thread).
inline void parallel_for_rows(int height, int rows_per_tile,
                              const std::function<void(int y0, int y1, int thread)>& body) {
  parallel_for(static_cast<std::size_t>(height), static_cast<std::size_t>(rows_per_tile),
               [&](std::size_t b, std::size_t e, int t) { body(static_cast<int>(b), static_cast<int>(e), t); });
}

/// Runs `first` and `second` side by side on the same pool; returns when both are done. An
/// exception from either reaches the caller (the first one, if both throw).
void parallel_invoke(const std::function<void()>& first, const std::function<void()>& second);

}  // namespace inkmat
