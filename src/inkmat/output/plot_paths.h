#pragma once
// Plotting order of a Drawing's marks (ink/drawing.h), for pen plotters (AxiDraw and the like).
//
//   input:  Drawing (pixels), where the pen stands before the first layer, a merge tolerance
//   output: a Drawing with the same marks, reordered (and some strokes reversed or joined) so
//           that the pen travels less with the pen up
//
// A plotter draws the marks one after another in the order of the file: per layer its strokes
// in vector order, then its dots; layers in their order. The engine emits marks in the order it
// makes them, which sends the pen back and forth across the page (inkmat's hatch drawings:
// 7-14x the travel of a greedy order). The reference behaviour is vpype's `linemerge` (join lines
// whose ends meet within a tolerance, reversing them as needed) and `linesort` (greedy
// nearest-end order with reversal); this does both, then improves the order by local search
// (2-opt, Or-opt and 3-opt on neighbour lists, then kicks of iterated local search): 15-30%
// less travel than linesort's. Layers are never mixed: each is a pen (or a pass) of its own.
#include <inkmat/core/vec.h>
#include <inkmat/ink/drawing.h>

namespace inkmat {

struct PathOptimizeOptions {
  /// Open strokes whose ends lie within this distance (px) are joined into one stroke, the
  /// joint drawn pen-down between the two ends (vpype's linemerge, with reversal); 0 disables
  /// merging. Keep it below the pen width, or the joints show.
  double merge_tolerance_px = 0;
  /// Where the pen stands before the first layer (px of the drawing).
  Vec2 start{0, 0};
  bool operator==(const PathOptimizeOptions&) const = default;
};

/// The same marks, in an order that cuts pen-up travel. Per layer (layer order kept): strokes
/// reordered and some reversed; open strokes whose ends meet within the tolerance joined;
/// closed strokes started at the vertex nearest where the pen arrives (the point list rotated,
/// closed kept); then the dots reordered, starting where the strokes ended. Strokes without
/// points are dropped (they draw nothing); marks with a non-finite coordinate are kept as
/// they are, after the layer's other strokes or dots. Deterministic: the result depends
/// neither on the clock nor on the thread count.
Drawing optimize_paths(const Drawing& d, const PathOptimizeOptions& o = {});

/// Pen-up travel (px) of the drawing in plotting order from `start`: the sum of the distances
/// from the pen to each mark's first point. A stroke leaves the pen at its last point (a
/// closed one at its first), a dot at itself.
double pen_up_travel(const Drawing& d, Vec2 start = {0, 0});

}  // namespace inkmat
