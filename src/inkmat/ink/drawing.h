#pragma once
// The ink engine's output (stage 4 → output): a drawing as layers of ink marks, in the pixel
// coordinates of the drawing ((0,0) the top-left corner, x right, y down; width x height px).
// Every mark is made with one pen: strokes are polylines of the pen's width, dots are round
// marks of the pen's width (stipples). Ink is black on white paper.
#include <string>
#include <vector>

#include <inkmat/core/vec.h>

namespace inkmat {

struct Stroke {
  std::vector<Vec2> points;
  bool closed = false;
  bool operator==(const Stroke&) const = default;
};

struct DrawingLayer {
  std::string id;  // "contour", "texture", "tone", "highlight"
  std::vector<Stroke> strokes;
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

/// The four layer ids, in drawing order.
inline const std::vector<std::string>& drawing_layer_ids() {
  static const std::vector<std::string> ids = {"contour", "texture", "tone", "highlight"};
  return ids;
}

}  // namespace inkmat
