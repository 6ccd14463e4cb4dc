#pragma once
// §5.4's clearance of tone marks from texture marks: the distance from a point to the nearest
// texture mark, as a Euclidean distance transform of the marks rasterised on a grid
// kTextureGridScale times finer than the view measures it, but read only where asked. A
// 4096² view's transform would be 16 bytes a view pixel (the grid's floats) for some ten
// thousand reads; this keeps only the marked cells, by column.
//
//   input:  the texture marks (view px), the view's size, the largest distance read exactly
//   output: at(p): the distance (view px) from the grid cell holding p (clamped into the grid)
//           to the centre of the nearest marked cell; exact up to `reach_px`, beyond it some
//           value >= reach_px (infinity when nothing is marked)
#include <cstdint>
#include <vector>

#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>

namespace inkmat {

inline constexpr int kTextureGridScale = 2;  // grid cells per view px, each way

class TextureDistance {
 public:
  /// Each mark is sampled every 0.25 px (subdivide_polyline) and marks the cell of each sample.
  TextureDistance(const std::vector<Polyline>& marks, int width, int height, double reach_px);
  double at(const Vec2& p) const;

 private:
  int columns_ = 0, rows_ = 0, reach_cells_ = 0;
  std::vector<std::uint32_t> column_start_;  // per grid column, into marked_rows_
  std::vector<std::int32_t> marked_rows_;    // each column's marked rows, ascending
};

}  // namespace inkmat
