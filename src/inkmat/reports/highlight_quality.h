#pragma once
// Measures of the drawn highlights against the photoreal image (issue 17; docs/BENCHMARKS.md):
// whether every highlight a viewer sees in the photoreal image is drawn, at its place.
//
//   input:  the photoreal image's linear luminance and the object's mask (view size); the
//           engine's stages of a drawing (the placed marks, which the gloss step removed, the
//           highlight layer's demarcation strokes)
//   output: the photoreal highlight regions; the drawn highlight (paper holes plus the area
//           demarcation lines enclose); recall (photoreal regions with a drawn highlight near
//           them), precision (drawn highlight near a photoreal one), hole and enclosed areas
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/ink/engine.h>

namespace inkmat {

/// Connected highlight regions, per pixel a label 1..count (0: none), row-major.
struct HighlightRegions {
  int width = 0, height = 0;
  std::vector<int> label;
  std::vector<int> area_px;  // per region, index label - 1
  int count() const { return static_cast<int>(area_px.size()); }
  /// The pixel that stands out most (largest excess over the median, where the specular adds
  /// at least that excess when `specular` is given): the brightest spot a viewer sees, counted
  /// or not. Negative excess where there is none.
  int brightest_x = -1, brightest_y = -1;
  double brightest_excess = -1;
};

/// The highlights a viewer sees in the photoreal image: the connected regions (8-neighbour)
/// of at least `min_area_px` object pixels whose linear luminance is brighter than the median over a `window_px` square around them by at least `excess` (the
/// median of the object alone, ink/highlight.h object_median: the dark backdrop beyond the
/// silhouette is not a surface the highlight stands out from), leaving out the object's outermost
/// 2 px, where a supersampled photoreal pixel mixes in the backdrop.
/// With `specular` (the photoreal's own specular luminance, the lobes alone with the shading
/// normal; not empty), a pixel counts only where the specular itself adds its excess over the
/// median (and at least `excess`):
/// a speckle of a diffuse map that stands out by its colour is texture, not a highlight.
HighlightRegions photoreal_highlights(const Image& luminance, const Image& mask, int window_px = 61,
                                      double excess = 0.1, int min_area_px = 20, const Image& specular = {});

/// The highlight a drawing shows (view size, 1 inside): its paper holes, each object pixel whose
/// nearest placed tone mark is one the gloss step removed (and within `reach_px` of it), plus
/// the object pixels that the highlight layer's demarcation strokes enclose (the strokes drawn
/// with the pen and closed by `close_px`; what the outside of the object cannot reach).
struct DrawnHighlight {
  Image holes, enclosed, either;
};
DrawnHighlight drawn_highlight(const InkStages& stages, const Drawing& drawing, const Image& mask, double pen_px,
                               double reach_px, double close_px);

struct HighlightMatch {
  int photoreal_regions = 0;
  int found_regions = 0;        // photoreal regions with drawn highlight within near_px
  double recall = 1;            // found / regions (1 when there are none)
  double drawn_px = 0;          // drawn highlight area
  double drawn_near_px = 0;     // of it, within near_px of a photoreal region
  double precision = 1;         // drawn_near / drawn (1 when nothing is drawn)
  bool brightest_drawn = false; // a drawn highlight within near_px of the photoreal's brightest spot
  double hole_fraction = 0;     // paper holes / object area
  double enclosed_fraction = 0; // demarcated area / object area
};
HighlightMatch match_highlights(const HighlightRegions& photoreal, const DrawnHighlight& drawn, const Image& mask,
                                double near_px = 4);

}  // namespace inkmat
