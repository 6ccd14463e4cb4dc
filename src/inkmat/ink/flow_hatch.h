#pragma once
// Tone by flow hatching (issue 11; the "lines" variant of paper §5.3 drawn as an engraver
// would): long lines that follow a direction field (ink/direction_field.h), evenly spaced at a
// tone-dependent separation, in up to three crossing families.
//
//   input:  the target ink coverage (one channel, [0, 1]; 1 − the tone the marks reproduce),
//           the object's mask (>= 1/2 on it), a DirectionField, the material's tone prototypes
//           (§5.1, drawing px; they shape the strokes' wiggle), FlowHatchOptions
//   output: polylines (drawing px, points about 1 px apart) and, per polyline, its family and
//           the line it belongs to (a tapered end is cut into pieces of one line)
//
// The prioritised stroke texture (HatchToneTable). One family of pen-p lines at spacing s covers
// p / s of the paper; past 1 / min_spacing_pens (lines closer than 2.5 pens) the lines would
// merge into black, so a second family at cross_angle to the first is added, then a third (its
// direction halves the wider angle the first two leave), each at coverage 1 / min_spacing_pens
// before the next begins; beyond the last, every family darkens alike. Crossing families cover
// 1 − prod(1 − c_k). The table is measured: for each of its levels, swatches of the real pen's
// lines (rasterize_strokes, exact area) at the families' angles are rasterised and the spacings
// scaled until the swatch's coverage is the level's, so the combined coverage reproduces tone.
//
// The lines of a family are evenly spaced streamlines (Jobard & Lefer 1997, with the variable
// separation of Mebarki et al. 2005's tone-driven density): a line is traced both ways from a
// seed by midpoint steps along the field and ends where it leaves the object, where its family
// is not drawn, where it comes closer than separation_ratio x the local spacing to another line
// of its family (or to itself, more than a few spacings back along it: loops and spirals), or
// where the field turns sharply (a singular point). New seeds lie one local spacing to either
// side of each accepted line (breadth first); a shuffled grid of seeds fills what they do not
// reach. Each family tests spacing only against its own lines, so families are traced in
// parallel (deterministic for a seed, independent of the thread count).
//
// Even spacing: the packing leaves lines between separation_ratio and one spacing apart, in
// bands a few lines wide that read as bands of tone; a relaxation moves each line's points
// across it towards the middle of its two neighbours (smoothed along the line), a few passes,
// keeping every line.
//
// Line ends without staircases (the prioritised fade): below its fade coverage (1/12 for the
// first family, fading into paper white; 1/8 for the others, fading into the family before)
// a family's lines stop getting sparser; they are laid at the fade spacing and each line is
// drawn only where the family's coverage exceeds its priority x the fade coverage. Priorities
// follow a golden-ratio sequence over the family's lines in tracing order (neighbours get
// well-spread values), spread by `stagger` (1: over the whole fade; 0: every line at one
// tone), so a fading family's lines end at tone-dithered positions, not on one iso-tone.
// Optionally, interior ends (not at the object's edge) taper over taper_px: the stroke breaks
// into dashes whose gaps grow towards the tip, as a pen lifting off.
#include <array>
#include <cstdint>
#include <vector>

#include <inkmat/abstraction/texture.h>
#include <inkmat/core/image.h>
#include <inkmat/ink/direction_field.h>

namespace inkmat {

struct FlowHatchOptions {
  double pen_width_px = 2;
  int families = 3;                            // 1..3
  double cross_angle_rad = 1.2217304763960306;  // 70 degrees
  double min_spacing_pens = 2.5;               // one family's closest lines before the next starts
  double separation_ratio = 0.75;              // d_test / d_sep (Jobard-Lefer)
  double taper_px = 0;                         // interior ends fade over this length (0: none)
  double stagger = 1;                          // spread of the lines' priorities over a fade, 0..1
  double step_px = 1;                          // integration step along the field
  double white_spacing_px = 0;                 // wider spacings are paper white (0: the image's larger side)
  double wiggle_fraction = 0.15;               // prototype wiggle at most this x the local spacing
  std::uint64_t seed = 1;
  bool operator==(const FlowHatchOptions&) const = default;
};

/// The prioritised stroke texture's table (see the file comment).
class HatchToneTable {
 public:
  HatchToneTable(double pen_px, int families, double cross_angle_rad, double min_spacing_pens);
  /// Per family, the spacing (px) of its lines at a target coverage; +inf where the family is
  /// not drawn (and for families beyond `families`).
  std::array<double, 3> spacings(double coverage) const;
  /// Per family, its coverage at a target coverage (0 where not drawn).
  std::array<double, 3> coverages(double coverage) const;
  /// The target coverage where family k (0-based) begins.
  double threshold(int k) const { return thresholds_[static_cast<std::size_t>(k)]; }
  /// The levels' target and measured swatch coverage (after the spacings were scaled), for
  /// the tests and docs/BENCHMARKS.md.
  struct Level {
    double target = 0, measured = 0;
    std::array<double, 3> coverage{};  // per family, as used
  };
  const std::vector<Level>& levels() const { return levels_; }
  int families() const { return families_; }
  /// The families' directions: angles (radians, counter-clockwise as displayed) added to the
  /// field's direction.
  double family_angle(int k) const { return angles_[static_cast<std::size_t>(k)]; }

 private:
  double pen_;
  int families_;
  std::array<double, 3> angles_{}, thresholds_{};
  std::vector<Level> levels_;
};

/// The ideal model the table starts from: per-family coverages for a target coverage.
std::array<double, 3> family_coverages_model(double coverage, int families, double min_spacing_pens);

struct FlowHatchResult {
  std::vector<Polyline> lines;
  std::vector<int> family;  // per polyline
  std::vector<int> line;    // per polyline: pieces of one tapered line share it
  int interior_ends = 0, seeds_tried = 0;
};

/// The hatching of `coverage` (see the file comment). `mask` empty = the whole image.
/// Never throws on empty or non-finite input; mismatched sizes are a broken invariant.
FlowHatchResult hatch_flow(const Image& coverage, const Image& mask, const DirectionField& field,
                           const std::vector<Polyline>& prototypes, const FlowHatchOptions& options);

/// The engine's number of tone corrections: two bring the 1024² shaded sphere from MAE 0.043 /
/// ink 0.93 to 0.029 / 1.00 (one: 0.030 / 0.98); docs/BENCHMARKS.md.
inline constexpr int kFlowToneCorrections = 2;

/// hatch_flow, then `corrections` times the coverage it is fed is corrected by what the drawing
/// misses, c' = c x B(target) / B(drawn) (B: a Gaussian blur of 3 pens; the ratio clamped to
/// [0.8, 1.4]; never raised past max(c, 0.93), where dense lines would merge into blobs), and
/// the same tracers run again beside the lines they have: lines are only added, into the gaps
/// the smaller spacing now admits (a retrace from scratch would put its gaps elsewhere).
FlowHatchResult hatch_flow_reproducing_tone(const Image& coverage, const Image& mask, const DirectionField& field,
                                            const std::vector<Polyline>& prototypes, const FlowHatchOptions& options,
                                            int corrections = 1);

}  // namespace inkmat
