#pragma once
// Pictures of the ink engine's stages (`inkmat render --debug-dir`, docs/figures):
//
//   input:  the engine's stages (ink/engine.h), the abstraction it drew, the style
//   output: PNG files, and the same pictures as Images for figure sheets
//
//   1_coverage_target.png   the ink coverage the tone marks reproduce (1 − tone + specular)
//   2_prototype_lines.png   §5.1: the prototype lines over one tile of the material's intensity
//   3_texture_layer.png     §5.2: the texture marks laid out, warped and clipped
//   4_marks_initial.png     §5.3: tone marks labelled highlight (dark blue) / tone (light red),
//                           as in the paper's Fig. 10b
//   5_marks_swapped.png     the same after the gloss-preserving swap; grey: removed by §5.4
//   6_final.png             the drawing
#include <string>
#include <vector>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/ink/drawing.h>
#include <inkmat/ink/engine.h>
#include <inkmat/reports/plot.h>

namespace inkmat {

/// Marks of one colour.
struct MarkGroup {
  std::vector<Polyline> strokes;
  std::vector<Vec2> dots;
  PlotColour colour;
};

/// The groups drawn in order on white (or over `background`, gray or RGB of size width x
/// height), pen `pen_px` wide, the picture `scale` times the drawing's size. RGB, [0, 1].
Image render_marks(int width, int height, const std::vector<MarkGroup>& groups, double pen_px, double scale = 1,
                   const Image* background = nullptr);
/// The drawing in black on white.
Image render_drawing(const Drawing& d, double pen_px, double scale = 1);
/// The stage-1-to-5 pictures of the list above (6 is render_drawing), in that order.
std::vector<std::pair<std::string, Image>> ink_stage_pictures(const Abstraction& a, const InkStages& stages,
                                                              double pen_px);
/// Writes all six pictures into `dir` (created); returns their paths.
std::vector<std::string> write_ink_stages(const Abstraction& a, const InkStages& stages, double pen_px,
                                          const std::string& dir);

}  // namespace inkmat
