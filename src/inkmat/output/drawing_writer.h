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

#include <inkmat/ink/drawing.h>

namespace inkmat {

struct PageSettings {
  /// Width of the page in mm; 0 = the drawing's larger side is 200 mm. The height follows the
  /// drawing's aspect ratio.
  double width_mm = 0;
  double pen_width_mm = 0.35;
  bool operator==(const PageSettings&) const = default;
};

/// Millimetres per drawing pixel for these settings.
double mm_per_pixel(const Drawing& d, const PageSettings& page);
/// The pen's width in drawing pixels.
double pen_width_px(const Drawing& d, const PageSettings& page);

/// The SVG document as text.
std::string drawing_to_svg(const Drawing& d, const PageSettings& page);
void write_svg(const Drawing& d, const PageSettings& page, const std::string& path);
void write_pdf(const Drawing& d, const PageSettings& page, const std::string& path);
/// PNG, black ink on white, anti-aliased. dpi = 0: one image pixel per drawing pixel;
/// otherwise the page at that resolution.
void write_drawing_png(const Drawing& d, const PageSettings& page, const std::string& path, double dpi = 0);

}  // namespace inkmat
