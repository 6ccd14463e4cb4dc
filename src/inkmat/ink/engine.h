#pragma once
// Stage 4 of the pipeline — the pen-and-ink engine of paper §5 (its Fig. 9), driven by the
// abstraction alone.
//
//   input:  Abstraction (abstraction/abstraction.h: tone and specular maps, gloss and texture
//           parameters, the view's mask, normals and uv), InkStyle (ink/style.h)
//   output: Drawing (ink/drawing.h) with the layers contour, texture, tone, highlight; and,
//           when asked, every intermediate stage (InkStages) for pictures and tests
//
// The order is the paper's:
//   §5.1 prototype lines from the feature lines          (ink/prototype_lines.h)
//   §5.2 texture marks: prototypes tiled at the material's on-screen scale, warped, clipped
//   §5.3 tone marks for tone − untextured specular: stipples (ink/stipple.h), or hatching —
//        flow lines along the material's orientation or the form, in crossing families
//        (ink/direction_field.h, ink/flow_hatch.h; the default), or the paper's aligned lines
//        (ink/hatch.h); highlight labels, the gloss-preserving swap, removal (ink/gloss_swap.h);
//        demarcation of the highlight above p_sharp and the contour, loose and sketchy
//        (ink/sketchy.h)
//   §5.4 tone marks clipped to a tone-dependent distance from the texture marks
#include <string>
#include <utility>
#include <vector>

#include <inkmat/abstraction/abstraction.h>
#include <inkmat/core/budget.h>
#include <inkmat/core/progress.h>
#include <inkmat/core/timer.h>
#include <inkmat/ink/drawing.h>
#include <inkmat/ink/flow_hatch.h>
#include <inkmat/ink/gloss_swap.h>
#include <inkmat/ink/highlight.h>
#include <inkmat/ink/style.h>

namespace inkmat {

/// Numbers of one drawing, for the CLI's report and the tests.
struct InkStats {
  double resolution_px = 0;       // R
  double specular_sharpness = 0;  // the abstraction's, for reports (demarcation above p_sharp)
  double specular_contrast = 0;
  double pen_width_px = 0;
  double texture_scale = 0;       // drawing px per texture px used (0: no texture)
  double omega_length_px = 0;     // §5.1
  double omega_warp_px = 0;       // §5.2
  int prototype_lines = 0;
  int texture_marks = 0;          // strokes (or dots)
  /// §5.4 thinning (engine.cpp, kMaxTextureClaim): the fraction of the object within the tone
  /// marks' clearance of a texture mark, the fraction covered by texture ink (length x pen),
  /// and the prototypes dropped (shortest first) to keep the claim under the cap.
  double texture_claim = 0;
  double texture_coverage = 0;
  int texture_dropped_prototypes = 0;
  int initial_tone_marks = 0;     // before the swap and removal (dots, or dashes of lines)
  int highlight_marks = 0;        // removed by the gloss step
  int small_highlights = 0;       // highlights smaller than their marks, kept clear round their peak (ink/highlight.h)
  int swaps = 0;
  int clipped_by_texture = 0;     // tone marks (dots, or dashes) removed by §5.4
  int tone_marks = 0;             // dots, or strokes, in the drawing
  bool demarcation = false;
  int demarcation_strokes = 0;
  int contour_strokes = 0;
  StageTimings timings;  // seconds per stage, in order
};

/// What each stage produced (pixels of the drawing), for `--debug-dir` and the tests.
struct InkStages {
  Image coverage_target;                 // 1 − (tone − the untextured highlight's contrast K) on the object, 0 off it
  HighlightContrast highlight;           // the highlight's background and contrast maps (ink/highlight.h)
  std::vector<Polyline> prototypes;      // §5.1, relative to one texture tile's origin
  double tile_width_px = 0, tile_height_px = 0;
  std::vector<Polyline> texture_lines;   // §5.2, laid out, warped and clipped
  /// §5.3: the tone marks as placed — dots, or the dashes the tone lines are cut into — with
  /// their labels before and after the swap. `marks` are the label positions (dash midpoints).
  std::vector<Vec2> marks;
  std::vector<Polyline> mark_dashes;     // hatching only: the dash of each mark
  /// Hatching only: the tone lines before they are cut into dashes, and the family of each
  /// (0 for the aligned layout; 0, 1, 2 for the flow layout's crossing families).
  std::vector<Polyline> tone_lines;
  std::vector<int> tone_line_family;
  /// Flow layout only: the first family's unit direction field (2 channels, x right, y down).
  Image direction_field;
  GlossSwap gloss;
  std::uint64_t highlight_seed = 0;      // of the marks' own highlight thresholds (gloss_swap.h)
  std::vector<bool> clipped;             // §5.4: per mark, removed near texture marks
  Drawing drawing;
};

/// The tone marks' mean spacing (drawing px) where the target tone is `tone`: stipples' mean
/// distance, or the hatching's (first family's) line spacing; infinite where there are none.
double tone_mark_spacing_px(double tone, const InkStyle& style, double pen_width_px, double resolution_px);

/// The tone-dependent clearance of §5.4: the least distance (drawing px) between a tone mark's
/// position (dot centre, line point) and the centre line of a texture mark, where the target
/// tone is `tone`: half the texture pen + half the mark + texture_gap × the spacing the tone
/// marks have at that tone.
double texture_clearance_px(double tone, const InkStyle& style, double pen_width_px, double resolution_px);

/// The flow layout's options for a style (ink/flow_hatch.h): the pen, the families, their angle,
/// taper and stagger, paper white beyond `resolution_px`, the style's hatching seed stream.
FlowHatchOptions flow_hatch_options(const InkStyle& style, double pen_px, double resolution_px, double mm_per_px);

/// The material's on-screen scale: drawing px per material-texture px, measured from the view's
/// uv where the surface faces the camera (median over pixels with nz > 0.7, else all of the
/// object). 0 when the abstraction has no texture to lay out.
double measure_texture_scale(const Abstraction& a);

/// Every number of InkStats (not the timings) as JSON, under the field names, for the settings
/// file beside a drawing and the gallery's parameters.
nlohmann::json ink_stats_json(const InkStats& stats);

/// What the tone marks of `coverage` (1 - tone on the object, 0 elsewhere) take with this pen,
/// estimated from the coverage before a mark is placed (core/budget.h): stipples, or pixels of
/// hatching line (the ink's area over the pen's width), and their memory and time.
struct ToneMarkEstimate {
  double marks = 0;  // stipples, or hatching line length in drawing px
  double bytes = 0;
  double seconds = 0;
};
ToneMarkEstimate estimate_tone_marks(const Image& coverage, const InkStyle& style, double pen_width_px);

/// What a drawing of a width x height view takes apart from its tone marks, for a job's
/// estimate before anything is rendered: the abstraction's view maps (kViewMapBytesPerPixel)
/// and the engine's rasters beside them, fewer when the maps are freed as the drawing goes
/// (draw_ink_releasing_maps); a view of several parts draws each from a copy of the maps.
void add_drawing_estimate(JobEstimate& job, int width, int height, const InkStyle& style, bool releasing_maps = false,
                          std::size_t parts = 1);

/// The view maps of an abstraction: tone, the two speculars, mask, normals (3) and uv (2),
/// nine floats a pixel; material ids add one where the view has several parts.
inline constexpr double kViewMapBytesPerPixel = 36;

/// Draws the abstraction. Deterministic for a style (seed included). Uses both cores. Once the
/// tone is known, and before any mark is placed, its marks are checked against the budget
/// (estimate_tone_marks; BudgetError names the pen and the page to change).
/// `progress` (optional) hears `progress_stage` ("drawing" by default) rise by one sixth as
/// each of the engine's six stages (the laps of InkStats::timings) finishes.
Drawing draw_ink(const Abstraction& a, const InkStyle& style, InkStats* stats = nullptr, InkStages* stages = nullptr,
                 Progress* progress = nullptr, const std::string& progress_stage = "drawing");

/// The same drawing from an abstraction the caller is done with: each view map is freed as soon
/// as the engine has read it for the last time — tone and speculars once the target tone is
/// made, uv once the texture is laid out (stipples; hatching's flow field reads it later) — so
/// that a large view draws in less memory (docs/BENCHMARKS.md, "Memory"). `a` keeps its
/// measures, mask and normals. Without `stages` only: the stages show the maps.
Drawing draw_ink_releasing_maps(Abstraction& a, const InkStyle& style, InkStats* stats = nullptr, Progress* progress = nullptr,
                                const std::string& progress_stage = "drawing");

/// The tone of any image drawn alone (`inkmat tone`): `tone` (one channel, 0 black .. 1 white,
/// values clamped) is the target over the whole image — no mask, no gloss, no texture, no
/// contour; flat normals, so the flow layout's field runs across the image's smoothed tone
/// gradient. `style.marks` picks stipples or hatching; the rest of the style applies as given
/// except that texture, gloss and contour are turned off.
Drawing draw_tone_image(const Image& tone, const InkStyle& style, InkStats* stats = nullptr, InkStages* stages = nullptr);

}  // namespace inkmat
