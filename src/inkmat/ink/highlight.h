#pragma once
// Which parts of the object are highlight (paper §5.3's "user given threshold", issue 17): a
// highlight is where the specular stands out from the surface around it, its local contrast,
// not where it passes an absolute level. A faint sharp highlight on a light surface (a
// plastic's window reflections) is as visible as a bright one on a dark surface, and a drawing
// must show both.
//
//   input:  the diffuse tone D (tone − untextured specular), the untextured and textured
//           specular maps S (exposed luminance), the object's mask, all view size; the view's
//           resolution R
//   output: the contrast maps K (view size, 0 off the object; the local background B is
//           internal);
//           the small highlights (regions of K >= threshold smaller than a few mark spacings):
//           their peak, area, the clear radius kept around the peak and whether to outline them
//
// The contrast. With the linear luminance L = D + S (not clamped: a highlight's plateau would
// otherwise look flat to its own median), the background B is L's median over a window 0.12 R
// wide (61 px at 512², what the measure of docs/BENCHMARKS.md uses) over the surface round the
// highlight: the object's pixels whose specular is under 0.05; the others (a highlight wider
// than half the window, a window's reflection flat inside, would raise its own median and come
// out hollow) and the world off the object are filled from their nearest surface pixel. Then
//     K = min(L − B, S),
// the specular's excess over the surface around it, but never more than the specular itself
// (so a diffuse surface, S = 0, has K <= 0: nothing is invented). A faint sharp highlight on
// a light surface has K = its specular, as a bright one has; the threshold (the user's size
// control) then takes the same share of either. Both maps share the untextured background, so
// K_textured − K_untextured is the texture's change of the highlight, what the
// gloss-preserving swap moves marks by.
#include <functional>
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/polyline.h>
#include <inkmat/core/vec.h>

namespace inkmat {

struct HighlightContrast {
  Image untextured, textured;  // K from the untextured and the textured specular (0 off the object)
};

HighlightContrast highlight_contrast(const Image& diffuse_tone, const Image& specular_untextured,
                                     const Image& specular_textured, const Image& mask, double resolution_px);

/// A highlight too small for its marks: a connected region (8-neighbour) of untextured
/// contrast >= kSmallFrom x the threshold whose area is under pi (2 x the local mark spacing)^2,
/// whose peak reaches kSmallPeakAbove x the threshold, away from the object's edge (more than
/// 0.02 R: a sheen along a rim is no spot). A spot that small is seen by its peak against the
/// surface round it: a plastic's faint reflection of the sun stands out by less than a large
/// highlight must, and is still the brightest point a viewer sees there. Marks within
/// `clear_radius_px` of its peak are highlight marks whatever their own threshold, so that at
/// least one mark spacing of paper shows round it; where the tone's marks are sparse (coverage
/// under kOutlineBelowCoverage) a hole would not read, and it gets a small sketchy outline.
struct SmallHighlight {
  Vec2 peak;                 // pixel centre of the region's highest contrast
  double peak_contrast = 0;
  double area_px = 0;
  double clear_radius_px = 0;
  bool outline = false;
};

inline constexpr double kOutlineBelowCoverage = 0.3;
inline constexpr double kSmallFrom = 0.5;
inline constexpr double kSmallPeakAbove = 0.7;
/// The engine's cap on the spacing a small highlight is measured and cleared by, in pens.
inline constexpr double kSmallHighlightMaxSpacingPens = 4;

/// Connected regions of contrast >= threshold on the object (8-neighbour): per region its
/// pixel count and peak.
struct ContrastRegion {
  Vec2 peak;                 // pixel centre of the highest contrast
  double peak_contrast = 0;
  int area_px = 0;
};
std::vector<ContrastRegion> contrast_regions(const Image& contrast, const Image& mask, double threshold);

/// Per pixel of a width x height view, the distance (px) to the nearest pixel off the object
/// (`mask` < 0.5; an empty mask is all object), pixels beyond the view counting as off it; 0
/// off the object.
Image distance_to_edge(const Image& mask, int width, int height);
/// Whether distance_to_edge(mask, width, height).at(x, y) > limit_px, asked of one pixel: the
/// same answer, from the pixels within limit_px + 1 of it alone.
bool farther_from_edge(const Image& mask, int width, int height, int x, int y, double limit_px);

/// The median of `values` (clamped to [0, 1], 8-bit steps) over a square window of `window_px`
/// on the object alone: outside it the values are extended from the nearest object pixel.
/// Windows over 31 px are taken on a copy shrunk to a window of about 31 px and brought back
/// by bilinear interpolation.
Image object_median(const Image& values, const Image& mask, double window_px);

/// `spacing_px(coverage)`: the tone marks' spacing at a coverage (1 − diffuse tone).
std::vector<SmallHighlight> small_highlights(const Image& contrast_untextured, const Image& diffuse_tone,
                                             const Image& mask, double threshold,
                                             const std::function<double(double)>& spacing_px);

/// The outlines of the small highlights marked `outline`: the edge of the union of their clear
/// disks widened by half a pen, so that where two overlap one outline goes round both (the
/// cleared area is their union) instead of two crossing rings. Per highlight, its ring (points
/// about a pen apart; a closed polyline), or where disks overlap the arcs outside the others,
/// chained into one closed outline of their union; nothing for a disk inside others, nor for a
/// hole in the union smaller than a disk of two pens (it would read as a dot). Nor for a patch
/// of sparkles: three groups of overlapping clear areas (of any small highlights) or more, each
/// within two mark spacings (two clear radii) of the next, read by their holes alone.
std::vector<Polyline> small_highlight_outlines(const std::vector<SmallHighlight>& small, double pen_px);

}  // namespace inkmat
