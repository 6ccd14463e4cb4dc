#pragma once
// A bucket grid of points for the hatchers' minimum-distance tests (hatch.cpp, flow_hatch.cpp):
// square cells of `cell` px, grouped in blocks of 8 x 8 cells whose counts let a search skip
// empty stretches whole (light tones search wide and find little).
//
//   input:  entries of any type T added at a position (drawing px)
//   output: a search over the cells near a point, nearest-first pruning left to the caller
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

template <typename T>
class BlockPointGrid {
 public:
  BlockPointGrid(int width, int height, double cell)
      : cell_(cell), gw_(std::max(1, static_cast<int>(std::ceil(width / cell)))),
        gh_(std::max(1, static_cast<int>(std::ceil(height / cell)))),
        cells_(static_cast<std::size_t>(gw_) * static_cast<std::size_t>(gh_)), bw_((gw_ + kBlock - 1) / kBlock),
        blocks_(static_cast<std::size_t>(bw_) * static_cast<std::size_t>((gh_ + kBlock - 1) / kBlock), 0) {}

  /// Adds `entry` at p; returns its cell, for pop().
  std::size_t add(const Vec2& p, const T& entry) {
    const int cx = clampx(static_cast<int>(std::floor(p.x / cell_))), cy = clampy(static_cast<int>(std::floor(p.y / cell_)));
    const std::size_t c = static_cast<std::size_t>(cy) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(cx);
    cells_[c].push_back(entry);
    ++blocks_[block_of(cx, cy)];
    return c;
  }
  /// Removes the last entry added to cell c.
  void pop(std::size_t c) {
    cells_[c].pop_back();
    const int cx = static_cast<int>(c % static_cast<std::size_t>(gw_)), cy = static_cast<int>(c / static_cast<std::size_t>(gw_));
    --blocks_[block_of(cx, cy)];
  }

  /// Calls visit(entries) for every non-empty cell within `reach` of q (a square) whose nearest
  /// point to q is closer than sqrt(limit2()), read anew before each cell; stops and returns
  /// true as soon as visit does.
  template <typename Limit2, typename Visit>
  bool search(const Vec2& q, double reach, Limit2&& limit2, Visit&& visit) const {
    const int cx0 = clampx(static_cast<int>(std::floor((q.x - reach) / cell_)));
    const int cx1 = clampx(static_cast<int>(std::floor((q.x + reach) / cell_)));
    const int cy0 = clampy(static_cast<int>(std::floor((q.y - reach) / cell_)));
    const int cy1 = clampy(static_cast<int>(std::floor((q.y + reach) / cell_)));
    for (int by = cy0 / kBlock; by <= cy1 / kBlock; ++by)
      for (int bx = cx0 / kBlock; bx <= cx1 / kBlock; ++bx) {
        if (blocks_[static_cast<std::size_t>(by) * static_cast<std::size_t>(bw_) + static_cast<std::size_t>(bx)] == 0) continue;
        for (int cy = std::max(cy0, by * kBlock); cy <= std::min(cy1, by * kBlock + kBlock - 1); ++cy) {
          const double dy = std::max({0.0, cy * cell_ - q.y, q.y - (cy + 1) * cell_});
          for (int cx = std::max(cx0, bx * kBlock); cx <= std::min(cx1, bx * kBlock + kBlock - 1); ++cx) {
            const std::vector<T>& cell = cells_[static_cast<std::size_t>(cy) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(cx)];
            if (cell.empty()) continue;
            const double dx = std::max({0.0, cx * cell_ - q.x, q.x - (cx + 1) * cell_});
            if (dx * dx + dy * dy >= limit2()) continue;
            if (visit(cell)) return true;
          }
        }
      }
    return false;
  }

 private:
  static constexpr int kBlock = 8;
  int clampx(int c) const { return std::clamp(c, 0, gw_ - 1); }
  int clampy(int c) const { return std::clamp(c, 0, gh_ - 1); }
  std::size_t block_of(int cx, int cy) const {
    return static_cast<std::size_t>(cy / kBlock) * static_cast<std::size_t>(bw_) + static_cast<std::size_t>(cx / kBlock);
  }
  double cell_;
  int gw_, gh_;
  std::vector<std::vector<T>> cells_;
  int bw_;
  std::vector<std::uint32_t> blocks_;  // entries per block of kBlock x kBlock cells
};

}  // namespace inkmat
