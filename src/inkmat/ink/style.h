#pragma once
// The ink engine's settings: the scene's `style` section (docs/SCENE.md), read and validated.
//
//   input:  the `style` JSON object of a scene (or of a settings file written beside a drawing)
//   output: InkStyle — every number the engine uses, with the paper's values as defaults
//
// Lengths on paper are in millimetres (pen, page, sketchy strokes); the paper's own thresholds
// are fractions of the drawing's resolution R = its larger side in pixels (§5). The effective
// style is written beside every drawing (style_to_json), and reading that back gives the same
// InkStyle, so a drawing can be made again exactly. Both go through style_table(), the one
// list of the section's keys.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include <inkmat/core/settings_table.h>
#include <inkmat/ink/prototype_lines.h>
#include <inkmat/ink/sketchy.h>
#include <inkmat/ink/drawing.h>

namespace inkmat {

struct InkStyle {
  enum class Marks { stipple, hatch };
  enum class Direction { vertical, horizontal };
  enum class HatchLayout { flow, aligned };
  enum class GlossMethod { swap, threshold, plain, none };
  enum class Demarcation { automatic, always, never };
  enum class TextureMarks { automatic, lines, dots };

  Marks marks = Marks::stipple;  // tone marks (§5.3)
  PageSettings page{150, 0.5};   // a 150 mm drawing with a 0.5 mm fineliner

  // Tone lines (§5.3). aligned: the paper's, all vertical or all horizontal, omega_dist =
  // spacing_fraction x R x tau (ink/hatch.h). flow: streamlines of a direction field that
  // follows the material's orientation or the form, in up to three crossing families
  // (ink/flow_hatch.h).
  HatchLayout hatch_layout = HatchLayout::flow;
  Direction hatch_direction = Direction::vertical;  // aligned only
  double hatch_spacing_fraction = 0.04;             // aligned only
  int hatch_families = 3;                           // flow: crossing families, 1..3
  double hatch_cross_angle_deg = 70;                // flow: second family's angle to the first
  double hatch_taper_mm = 0;                        // flow: interior line ends fade over this length (0: off)
  double hatch_stagger = 1;                         // flow: spread of each line's own end tone, 0..1

  // Texture (§5.1, §5.2).
  bool texture = true;
  TextureMarks texture_marks = TextureMarks::automatic;  // auto = lines (strokes stay dominant, §5.4)
  double texture_scale = 0;        // drawing px per texture px; 0 = measured from the view's uv
  double warp_fraction = 0.25;     // omega_warp / R (ARCHITECTURE.md: the paper's "2.5" unit)
  PrototypeOptions prototype;

  // Gloss (§5.3).
  // swap: the paper's gloss-preserving placement; threshold: marks removed where the textured
  // highlight is bright; plain: standard stippling of the full textured tone, no highlight step
  // (the paper's Fig. 10d); none: the highlight is not drawn.
  GlossMethod gloss = GlossMethod::swap;
  double highlight_threshold = 0.1;  // local contrast of the untextured highlight at a highlight mark (ink/highlight.h)
  double highlight_softness = 0.5;   // each mark's threshold spread over 1 .. (1 + this) x the threshold (gloss_swap.h)
  double p_sharp = 40;               // demarcation lines above this specular sharpness
  Demarcation demarcation = Demarcation::automatic;

  // Combination (§5.4): tone marks keep pen + texture_gap x (local tone-mark spacing) from
  // texture marks.
  double texture_gap = 0.25;

  // Contour and demarcation strokes, loose and sketchy (millimetres on paper).
  bool contour = true;
  bool material_boundaries = true;  // several materials: a line between the parts (with the contour)
  int sketchy_strokes = 3;
  double sketchy_jitter_mm = 0.3;
  double sketchy_wobble_mm = 6;
  double sketchy_overshoot_mm = 1.5;
  double sketchy_max_stroke_mm = 40;

  std::uint64_t seed = 1;

  PlotterSettings plotter;  // pen plotters: path order, dots, plot time, G-code (output/plot.h)

  bool operator==(const InkStyle&) const = default;
};

/// The `style` section's keys: how each is read, checked, written and documented (the table of
/// docs/SCENE.md is its markdown_table()).
const SettingsTable<InkStyle>& style_table();

/// Reads a `style` object; `file` and `path` (e.g. "style") name it in errors. Unknown keys,
/// wrong types and values out of range throw InputError naming the JSON path. `seed` is the
/// scene's seed (the style may override it with its own "seed").
InkStyle parse_style(const nlohmann::json& style, const std::string& file, const std::string& path,
                     std::uint64_t seed);
/// Every field, in the form parse_style reads: parse_style(style_to_json(s)) == s.
nlohmann::json style_to_json(const InkStyle& style);

/// A settings file: the NAME.settings.json written beside every drawing, read back by
/// `--settings FILE`. Of its keys only these are read; the others (stats, page_mm, command, ...)
/// are a record of the run.
struct DrawSettings {
  std::optional<nlohmann::json> style;            // `style`: an object that parse_style accepts
  std::optional<std::pair<int, int>> resolution;  // `resolution`: [width, height], 16..8192 each
  std::optional<int> width_px;                    // `width_px` (inkmat tone): 16..8192; null = absent
};
/// Checks a settings file's document (any JSON value); throws InputError naming `file` and the
/// key. Its style is validated in full here, so that a bad one fails before any work.
DrawSettings parse_draw_settings(const nlohmann::json& root, const std::string& file);

const char* to_string(InkStyle::Marks m);
const char* to_string(InkStyle::Direction d);
const char* to_string(InkStyle::HatchLayout l);

}  // namespace inkmat
