#pragma once
// The one parallel-for of inkmat (STYLE practice 8). Work is split into contiguous chunks
// handed out dynamically to a fixed set of threads (both cores of the target machine);
// results never depend on the thread count, so every output stays deterministic.
#include <cstddef>
#include <functional>

namespace inkmat {

/// Number of worker threads used (hardware concurrency, or INKMAT_THREADS if set).
int thread_count();

/// Calls body(begin, end, thread_index) over [0, n) in chunks of about `grain` items.
/// The std::function is invoked once per chunk, not per item.
void parallel_for(std::size_t n, std::size_t grain,
                  const std::function<void(std::size_t begin, std::size_t end, int thread)>& body);

/// Rows of a width x height image in tiles of `rows_per_tile` rows: body(y0, y1, thread).
inline void parallel_for_rows(int height, int rows_per_tile,
                              const std::function<void(int y0, int y1, int thread)>& body) {
  parallel_for(static_cast<std::size_t>(height), static_cast<std::size_t>(rows_per_tile),
               [&](std::size_t b, std::size_t e, int t) { body(static_cast<int>(b), static_cast<int>(e), t); });
}

}  // namespace inkmat
