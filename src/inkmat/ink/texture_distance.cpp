// The texture marks' distance read where asked (texture_distance.h).
#include <inkmat/ink/texture_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace inkmat {

TextureDistance::TextureDistance(const std::vector<Polyline>& marks, int width, int height, double reach_px)
    : columns_(width * kTextureGridScale), rows_(height * kTextureGridScale) {
  reach_cells_ = static_cast<int>(std::ceil(std::max(0.0, reach_px) * kTextureGridScale)) + 1;
  std::vector<std::pair<std::int32_t, std::int32_t>> cells;  // (column, row)
  for (const Polyline& l : marks)
    for (const Vec2& p : subdivide_polyline(l.points, 0.25)) {
      const auto x = static_cast<std::int32_t>(std::floor(p.x * kTextureGridScale));
      const auto y = static_cast<std::int32_t>(std::floor(p.y * kTextureGridScale));
      if (x >= 0 && y >= 0 && x < columns_ && y < rows_) cells.emplace_back(x, y);
    }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  column_start_.assign(static_cast<std::size_t>(columns_) + 1, 0);
  for (const auto& c : cells) ++column_start_[static_cast<std::size_t>(c.first) + 1];
  for (std::size_t x = 0; x < static_cast<std::size_t>(columns_); ++x) column_start_[x + 1] += column_start_[x];
  marked_rows_.reserve(cells.size());
  for (const auto& c : cells) marked_rows_.push_back(c.second);
}

double TextureDistance::at(const Vec2& p) const {
  if (marked_rows_.empty() || columns_ == 0 || rows_ == 0) return std::numeric_limits<double>::infinity();
  const int qx = std::clamp(static_cast<int>(std::floor(p.x * kTextureGridScale)), 0, columns_ - 1);
  const int qy = std::clamp(static_cast<int>(std::floor(p.y * kTextureGridScale)), 0, rows_ - 1);
  // The nearest marked cell within reach_cells_ columns: in each column, the marked rows on
  // either side of qy. Squared distances are exact integers.
  std::int64_t best = std::numeric_limits<std::int64_t>::max();
  const int x0 = std::max(0, qx - reach_cells_), x1 = std::min(columns_ - 1, qx + reach_cells_);
  for (int x = x0; x <= x1; ++x) {
    const std::int64_t dx = x - qx;
    if (dx * dx >= best) continue;
    const auto* begin = marked_rows_.data() + column_start_[static_cast<std::size_t>(x)];
    const auto* end = marked_rows_.data() + column_start_[static_cast<std::size_t>(x) + 1];
    if (begin == end) continue;
    const auto* below = std::lower_bound(begin, end, qy);
    if (below != end) best = std::min(best, dx * dx + static_cast<std::int64_t>(*below - qy) * (*below - qy));
    if (below != begin) best = std::min(best, dx * dx + static_cast<std::int64_t>(qy - below[-1]) * (qy - below[-1]));
  }
  if (best == std::numeric_limits<std::int64_t>::max()) return std::numeric_limits<double>::infinity();
  // As OpenCV's precise transform gives it (the square root in float) and scaled to view px.
  return static_cast<double>(std::sqrt(static_cast<float>(best)) * (1.0f / kTextureGridScale));
}

}  // namespace inkmat
