#pragma once
// The Hilbert curve over a grid: the order in which the stippler's first dots are laid
// (ink/stipple.cpp, a density walked along the curve; paper §5.3's initial distribution).
//
//   input:  a w x h grid; which aligned 16 x 16 blocks hold anything
//   output: the grid's cells in curve order, through a callback
//
// The curve is that of the smallest power-of-two square holding the grid, cells outside the
// grid skipped. hilbert_d2xy is the classic index-to-cell map (lowest two bits first). The
// walk places 16 x 16 blocks whole: the 256 consecutive indices of a block fill an aligned
// square, within which the curve is the 16 x 16 one under one of the square's symmetries, and
// each step of hilbert_d2xy above the block's own is affine in the position so far, so a block
// is placed by the images of three points, exactly, in integers. That spares the per-cell
// index arithmetic and lets empty blocks (the paper round an object) be skipped whole.
#include <algorithm>
#include <array>
#include <cstdint>
#include <utility>

namespace inkmat {

namespace hilbert_detail {

// The steps of the index-to-cell map at scales s = from, 2 from, ... < n, on (x, y) so far
// (t: the index's bits from that scale up). Each is affine in (x, y).
template <class T>
void steps(std::uint32_t from, std::uint32_t n, std::uint64_t t, T& x, T& y) {
  for (std::uint32_t s = from; s < n; s *= 2) {
    const T rx = 1 & static_cast<T>(t / 2);
    const T ry = 1 & static_cast<T>(t ^ static_cast<std::uint64_t>(rx));
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
    x += s * rx;
    y += s * ry;
    t /= 4;
  }
}

}  // namespace hilbert_detail

/// Hilbert index d -> cell (x, y) on an n x n grid, n a power of two.
inline void hilbert_d2xy(std::uint32_t n, std::uint64_t d, std::uint32_t& x, std::uint32_t& y) {
  x = y = 0;
  hilbert_detail::steps<std::uint32_t>(1, n, d, x, y);
}

inline constexpr std::uint32_t kHilbertBlock = 16;

/// Calls visit(x, y) for the cells of a w x h grid in Hilbert order, skipping the aligned
/// 16 x 16 blocks for which wanted_block(bx, by) (block column and row) is false; stops early
/// when visit returns false.
template <class WantedBlock, class Visit>
void hilbert_walk(int w, int h, const WantedBlock& wanted_block, const Visit& visit) {
  if (w <= 0 || h <= 0) return;
  std::uint32_t n = 1;
  while (n < static_cast<std::uint32_t>(std::max(w, h))) n *= 2;
  const auto W = static_cast<std::uint32_t>(w), H = static_cast<std::uint32_t>(h);
  if (n < kHilbertBlock) {
    for (std::uint64_t d = 0; d < static_cast<std::uint64_t>(n) * n; ++d) {
      std::uint32_t x, y;
      hilbert_d2xy(n, d, x, y);
      if (x < W && y < H && !visit(x, y)) return;
    }
    return;
  }
  std::array<std::array<std::uint8_t, 2>, kHilbertBlock * kHilbertBlock> local{};
  for (std::uint32_t l = 0; l < kHilbertBlock * kHilbertBlock; ++l) {
    std::uint32_t x, y;
    hilbert_d2xy(kHilbertBlock, l, x, y);
    local[l] = {static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y)};
  }
  const std::uint64_t blocks = (static_cast<std::uint64_t>(n) / kHilbertBlock) * (n / kHilbertBlock);
  constexpr std::int64_t last = kHilbertBlock - 1;
  for (std::uint64_t q = 0; q < blocks; ++q) {
    // global = o + local.x * (xx, yx) + local.y * (xy, yy): a signed permutation and a shift.
    std::int64_t ox = 0, oy = 0, x1 = 1, y1 = 0, x2 = 0, y2 = 1;
    hilbert_detail::steps<std::int64_t>(kHilbertBlock, n, q, ox, oy);
    hilbert_detail::steps<std::int64_t>(kHilbertBlock, n, q, x1, y1);
    hilbert_detail::steps<std::int64_t>(kHilbertBlock, n, q, x2, y2);
    const std::int64_t xx = x1 - ox, yx = y1 - oy, xy = x2 - ox, yy = y2 - oy;
    const std::int64_t corner_x = std::min(ox, ox + last * (xx + xy)), corner_y = std::min(oy, oy + last * (yx + yy));
    if (corner_x >= w || corner_y >= h) continue;
    if (!wanted_block(static_cast<int>(corner_x / kHilbertBlock), static_cast<int>(corner_y / kHilbertBlock))) continue;
    for (std::uint32_t l = 0; l < kHilbertBlock * kHilbertBlock; ++l) {
      const std::int64_t lx = local[l][0], ly = local[l][1];
      const auto x = static_cast<std::uint32_t>(ox + lx * xx + ly * xy), y = static_cast<std::uint32_t>(oy + lx * yx + ly * yy);
      if (x < W && y < H && !visit(x, y)) return;
    }
  }
}

}  // namespace inkmat
