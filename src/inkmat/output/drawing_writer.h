#pragma once
// Writing a Drawing (ink/drawing.h) as SVG, PDF and PNG.
//
//   input:  Drawing (pixels), page and pen in millimetres
//   output: files, each written atomically (a temporary beside the target, then rename)
//
// SVG is written directly, not through cairo: cairo's SVG surface can neither name groups nor
// give them Inkscape's layer attributes, which plotter tools (vpype, Inkscape, AxiDraw) read.
// Each layer is one <g id="..." inkscape:groupmode="layer" inkscape:label="...">; strokes are
// <path>s with round caps and joins, dots <circle>s of the pen's diameter; numbers are printed
// to 0.001 px, so a drawing gives byte-identical files. PDF and PNG are drawn with cairo.
#include <string>

#include <inkmat/core/budget.h>
#include <inkmat/ink/drawing.h>

namespace inkmat {

// PageSettings, mm_per_pixel and pen_width_px: ink/drawing.h (the engine sizes its marks by them).

/// The SVG document as text.
std::string drawing_to_svg(const Drawing& d, const PageSettings& page);
void write_svg(const Drawing& d, const PageSettings& page, const std::string& path);
void write_pdf(const Drawing& d, const PageSettings& page, const std::string& path);
/// PNG, black ink on white, anti-aliased. dpi = 0: one image pixel per drawing pixel;
/// otherwise the page at that resolution.
void write_drawing_png(const Drawing& d, const PageSettings& page, const std::string& path, double dpi = 0);
/// Throws InputError(path, "--dpi") unless cairo can rasterise the page at this dpi (at most
/// 400 megapixels, 32767 px a side); write_drawing_png checks it too, callers check it early.
void check_png_size(int width, int height, const PageSettings& page, double dpi, const std::string& path);
/// The PNG's raster for a width x height drawing at this dpi, added to a job's estimate
/// (core/budget.h), so that a page too large to rasterise is refused before any work.
void add_png_estimate(JobEstimate& job, int width, int height, const PageSettings& page, double dpi);

}  // namespace inkmat
