#pragma once
// The ink engine's output (stage 4 → output): a drawing as layers of ink marks, in the pixel
// coordinates of the drawing ((0,0) the top-left corner, x right, y down; width x height px).
// Every mark is made with one pen: strokes are polylines of the pen's width, dots are round
// marks of the pen's width (stipples). Ink is black on white paper.
#include <algorithm>
#include <string>
#include <vector>

#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct DrawingLayer {
  std::string id;  // "contour", "texture", "tone", "highlight"
  std::vector<Polyline> strokes;
  std::vector<Vec2> dots;
  bool operator==(const DrawingLayer&) const = default;
};

struct Drawing {
  int width = 0, height = 0;  // pixels
  /// In drawing order (first is drawn first); the engine makes the four layers of the paper's
  /// depictions in the order contour, texture, tone, highlight.
  std::vector<DrawingLayer> layers;
  bool operator==(const Drawing&) const = default;
};

/// The drawing on paper: its width in millimetres and the pen's. The engine sizes its marks by
/// the pen (pen_width_px); the writers (output/drawing_writer.h) size the page by both.
struct PageSettings {
  /// Width of the page in mm; 0 = the drawing's larger side is 200 mm. The height follows the
  /// drawing's aspect ratio.
  double width_mm = 0;
  double pen_width_mm = 0.35;
  bool operator==(const PageSettings&) const = default;
};

/// Millimetres per drawing pixel for these settings.
inline double mm_per_pixel(const Drawing& d, const PageSettings& page) {
  const int side = std::max(1, std::max(d.width, d.height));
  const double width_mm = page.width_mm > 0 ? page.width_mm : 200.0 * std::max(1, d.width) / side;
  return width_mm / std::max(1, d.width);
}
/// The pen's width in drawing pixels.
inline double pen_width_px(const Drawing& d, const PageSettings& page) { return page.pen_width_mm / mm_per_pixel(d, page); }

/// The four layer ids, in drawing order.
inline const std::vector<std::string>& drawing_layer_ids() {
  static const std::vector<std::string> ids = {"contour", "texture", "tone", "highlight"};
  return ids;
}

}  // namespace inkmat
