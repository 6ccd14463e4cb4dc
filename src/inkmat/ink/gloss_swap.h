#pragma once
// The gloss-preserving placement of paper §5.3: tone marks are placed for the whole object;
// those over the untextured highlight are labelled highlight marks; labels are then swapped
// between highlight marks where the textured highlight is weaker than the untextured one
// (textured - untextured < 0) and tone marks where it is stronger (> 0); finally every
// highlight-labelled mark is removed. The swap keeps the number of highlight labels, so exactly
// as many marks are removed as the untextured highlight holds — the highlight keeps its size
// and brightness — while their places follow the textured highlight's sparkle: gloss is kept
// on rough surfaces.
//
//   input:  mark positions (pixels of the view), the textured and untextured specular maps
//           (view size, exposed luminance), the highlight threshold
//   output: per mark, its label before and after the swap, and which marks remain
#include <vector>

#include <inkmat/core/image.h>
#include <inkmat/core/vec.h>

namespace inkmat {

enum class MarkLabel { tone, highlight };

struct GlossSwap {
  std::vector<MarkLabel> initial;  // from the untextured specular map
  std::vector<MarkLabel> swapped;  // after the swap; as many highlight labels as `initial`
  std::vector<bool> keep;          // false for the removed (highlight-labelled) marks
  int highlight_count = 0;         // highlight labels, = marks removed
  int swaps = 0;                   // label pairs exchanged
};

/// A mark is a highlight mark when the untextured specular map at its position exceeds
/// `highlight_threshold` (bilinear lookup; marks outside the map are tone marks). Swaps pair the
/// tone mark of largest positive difference with the highlight mark of most negative
/// difference, and so on, while both remain. Deterministic (ties by index).
GlossSwap gloss_preserving_swap(const std::vector<Vec2>& marks, const Image& specular_textured,
                                const Image& specular_untextured, double highlight_threshold);

}  // namespace inkmat
