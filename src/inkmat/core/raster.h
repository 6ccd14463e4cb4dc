#pragma once
// Exact-area rasterisers of ink marks, shared by the ink engine (its tone feedback) and the
// quality measures (reports/quality.h).
//
//   input:  dot centres or polylines in pixel coordinates ((0,0) the top-left corner, pixel
//           (x, y) centred at (x + 0.5, y + 0.5)), the mark's diameter or width in pixels
//   output: a width x height coverage image in [0, 1], overlaps counted once
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>

namespace inkmat {

/// Exact-area coverage in [0, 1] of discs of `diameter_px` at `centres` on a width x height
/// grid (each pixel: the fraction of its area under the union of the discs, supersampled),
/// overlaps counted once.
Image rasterize_dots(const std::vector<Vec2>& centres, double diameter_px, int width, int height);

/// Exact-area coverage in [0, 1] of round-capped strokes of `width_px` along `lines` (each
/// segment a capsule, a one-point line a disc; closed lines include their closing segment) on a
/// width x height grid, supersampled like rasterize_dots, overlaps counted once.
Image rasterize_strokes(const std::vector<Polyline>& lines, double width_px, int width, int height);
}  // namespace inkmat
