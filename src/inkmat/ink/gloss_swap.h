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
#include <cstdint>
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

/// Mark i's own highlight threshold: `threshold` x (1 + softness xi_i), xi_i uniform in [0, 1)
/// from (seed, i). With softness 0 every mark has the one threshold and a highlight is a
/// hard-edged region; with softness s > 0 its edge becomes a band, over the contrast values
/// from 1 to (1 + s) times the threshold, in which marks thin out gradually: nothing below the
/// threshold is ever highlight, so the threshold bounds the highlight's size (the paper's "user
/// given threshold"). Where a broad lobe's contrast falls slowly the band is wide and the
/// highlight soft; a sharp lobe's falls steeply and its highlight stays crisp — the hardness
/// the paper's §5.3 says a highlight must show.
double mark_highlight_threshold(double threshold, double softness, std::uint64_t seed, std::size_t i);

/// A mark is a highlight mark when the untextured specular map at its position exceeds its
/// threshold (mark_highlight_threshold; bilinear lookup; marks outside the map are tone marks).
/// Swaps pair the tone mark of largest positive difference with the highlight mark of most
/// negative difference, and so on, while both remain. Deterministic (ties by index).
/// `forced`, when not empty (one flag per mark), labels those marks highlight marks whatever
/// the untextured map says, and keeps them so through the swap: where the textured highlight
/// itself stands out, and the clear area kept round a small highlight's peak (ink/highlight.h;
/// the engine). The maps
/// are the engine's highlight contrast (ink/highlight.h) or, in the paper's terms, the
/// specular maps themselves.
GlossSwap gloss_preserving_swap(const std::vector<Vec2>& marks, const Image& specular_textured,
                                const Image& specular_untextured, double highlight_threshold,
                                double softness = 0, std::uint64_t seed = 0,
                                const std::vector<bool>& forced = {});

}  // namespace inkmat
