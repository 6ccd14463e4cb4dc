// SVG (direct), PDF and PNG (cairo) output of a Drawing (drawing_writer.h).
#include <inkmat/output/drawing_writer.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <cairo-pdf.h>
#include <cairo.h>

#include <inkmat/core/error.h>
#include <inkmat/output/fixed_number.h>
#include <inkmat/core/image_io.h>
#include <inkmat/output/cairo_ptr.h>

namespace inkmat {

namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;


bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

using SurfacePtr = CairoSurface;
using ContextPtr = CairoContext;

void check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path, "", std::string("cannot write the file: ") + cairo_status_to_string(status));
}

/// An SVG colour "#rgb" or "#rrggbb" (validated by the style) as cairo's 0..1 channels.
void set_colour(cairo_t* cr, const std::string& colour) {
  const auto hex = [&](std::size_t i, std::size_t n) { return std::stoi(colour.substr(i, n), nullptr, 16); };
  double r = 0, g = 0, b = 0;
  if (colour.size() == 4) r = hex(1, 1) / 15.0, g = hex(2, 1) / 15.0, b = hex(3, 1) / 15.0;
  else if (colour.size() == 7) r = hex(1, 2) / 255.0, g = hex(3, 2) / 255.0, b = hex(5, 2) / 255.0;
  cairo_set_source_rgb(cr, r, g, b);
}

// Draws every layer in drawing coordinates, each with its pen (the caller has set the
// transform to the sheet's, so that the drawing lies at its offset).
void draw_marks(cairo_t* cr, const Drawing& d, const PageSettings& page) {
  const double mm = mm_per_pixel(d, page);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const DrawingLayer& layer : d.layers) {
    const double pen_px = layer_pen_width_mm(page, layer.id) / mm;
    set_colour(cr, layer_pen(page, layer.id).color);
    cairo_set_line_width(cr, pen_px);
    for (const Polyline& s : layer.strokes) {
      bool started = false;
      for (const Vec2& p : s.points) {
        if (!finite(p)) continue;
        if (!started) cairo_move_to(cr, p.x, p.y);
        else cairo_line_to(cr, p.x, p.y);
        started = true;
      }
      if (!started) continue;
      if (s.closed) cairo_close_path(cr);
      cairo_stroke(cr);
    }
    // Dots are filled 16 to a path: cairo's scan converter slows down badly with tens of
    // thousands of sub-paths in one fill (30 000 dots: 250 ms in one path, 60 ms in 16s).
    int in_path = 0;
    for (const Vec2& p : layer.dots) {
      if (!finite(p)) continue;
      cairo_new_sub_path(cr);
      cairo_arc(cr, p.x, p.y, 0.5 * pen_px, 0, 2 * kPi);
      if (++in_path == 16) {
        cairo_fill(cr);
        in_path = 0;
      }
    }
    cairo_fill(cr);
  }
}

/// The transform from drawing pixels to the sheet in `units_per_mm`.
void set_sheet_transform(cairo_t* cr, const PageLayout& layout, double units_per_mm) {
  cairo_scale(cr, units_per_mm, units_per_mm);
  cairo_translate(cr, layout.offset_x_mm, layout.offset_y_mm);
  cairo_scale(cr, layout.mm_per_px, layout.mm_per_px);
}

}  // namespace

std::string drawing_to_svg(const Drawing& d, const PageSettings& page) {
  const PageLayout layout = page_layout(d.width, d.height, page);
  const double mm = layout.mm_per_px;
  // Without a sheet the viewBox is the drawing's pixels, as it always was; on a sheet it spans
  // the sheet in the same units, and the drawing is shifted to its place.
  const bool sheet = page.paper != PageSettings::Paper::none;
  const Vec2 shift = sheet ? Vec2{layout.offset_x_mm / mm, layout.offset_y_mm / mm} : Vec2{0, 0};
  const std::string view_w = sheet ? fixed_number(layout.sheet_width_mm / mm) : std::to_string(d.width);
  const std::string view_h = sheet ? fixed_number(layout.sheet_height_mm / mm) : std::to_string(d.height);
  std::string out;
  out.reserve(1 << 16);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" width=\"" +
         fixed_number(layout.sheet_width_mm) + "mm\" height=\"" + fixed_number(layout.sheet_height_mm) + "mm\" viewBox=\"0 0 " + view_w +
         " " + view_h + "\">\n";
  out += "<!-- inkmat: pen " + fixed_number(page.pen_width_mm) + " mm; one top-level layer per pen, numbered as the pens -->\n";
  // One top-level Inkscape layer per pen (vpype and AxiDraw read top-level layers as pens),
  // in order of first use; the mark layers are its sublayers.
  std::vector<int> pens;
  for (const DrawingLayer& layer : d.layers)
    if (std::find(pens.begin(), pens.end(), layer_pen(page, layer.id).number) == pens.end())
      pens.push_back(layer_pen(page, layer.id).number);
  for (const int pen_number : pens) {
    std::string label = std::to_string(pen_number);
    for (const DrawingLayer& layer : d.layers)
      if (layer_pen(page, layer.id).number == pen_number) label += " " + layer.id;
    out += "<g id=\"pen" + std::to_string(pen_number) + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + label + "\">\n";
    for (const DrawingLayer& layer : d.layers) {
      const Pen& pen = layer_pen(page, layer.id);
      if (pen.number != pen_number) continue;
      const double width = layer_pen_width_mm(page, layer.id) / mm;
      out += "<g id=\"" + layer.id + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + layer.id +
             "\" fill=\"none\" stroke=\"" + pen.color + "\" stroke-width=\"" + fixed_number(width) +
             "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
      for (const Polyline& s : layer.strokes) {
        std::string path;
        for (const Vec2& p : s.points) {
          if (!finite(p)) continue;
          path += path.empty() ? "M" : " L";
          append_fixed_number(path, p.x + shift.x);
          path += ' ';
          append_fixed_number(path, p.y + shift.y);
        }
        if (path.empty()) continue;
        if (s.closed) path += " Z";
        out += "<path d=\"" + path + "\"/>\n";
      }
      if (!layer.dots.empty()) {
        // Dots are filled discs of the pen's diameter (a plotter draws them as tiny circles).
        out += "<g fill=\"" + pen.color + "\" stroke=\"none\">\n";
        const std::string r = fixed_number(0.5 * width);
        for (const Vec2& p : layer.dots) {
          if (!finite(p)) continue;
          out += "<circle cx=\"";
          append_fixed_number(out, p.x + shift.x);
          out += "\" cy=\"";
          append_fixed_number(out, p.y + shift.y);
          out += "\" r=\"" + r + "\"/>\n";
        }
        out += "</g>\n";
      }
      out += "</g>\n";
    }
    out += "</g>\n";
  }
  out += "</svg>\n";
  return out;
}

void write_svg(const Drawing& d, const PageSettings& page, const std::string& path) {
  const std::string text = drawing_to_svg(d, page);
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw InputError(path, "", "cannot write the file");
  });
}

void write_pdf(const Drawing& d, const PageSettings& page, const std::string& path) {
  const PageLayout layout = page_layout(d.width, d.height, page);
  write_atomically(path, [&](const std::string& tmp) {
    SurfacePtr surface(
        cairo_pdf_surface_create(tmp.c_str(), layout.sheet_width_mm * kPointsPerMm, layout.sheet_height_mm * kPointsPerMm));
    check(cairo_surface_status(surface.get()), path);
    {
      ContextPtr cr(cairo_create(surface.get()));
      set_sheet_transform(cr.get(), layout, kPointsPerMm);
      draw_marks(cr.get(), d, page);
      check(cairo_status(cr.get()), path);
    }
    cairo_surface_finish(surface.get());
    check(cairo_surface_status(surface.get()), path);
  });
}

namespace {
constexpr double kMaxPngPixels = 4e8, kMaxPngSide = 32767;  // cairo's image surfaces stop at 32767
// cairo's RGB24 raster, and its time to fill and encode (reference machine, BENCHMARKS).
constexpr double kPngBytesPerPixel = 4, kPngSecondsPerPixel = 25e-9;

/// PNG pixels per sheet millimetre: the dpi, or one pixel per drawing pixel.
double png_pixels_per_mm(const PageLayout& layout, double dpi) { return dpi > 0 ? dpi / 25.4 : 1.0 / layout.mm_per_px; }

std::pair<double, double> png_size(int width, int height, const PageSettings& page, double dpi) {
  const PageLayout layout = page_layout(width, height, page);
  if (page.paper == PageSettings::Paper::none && !(dpi > 0)) return {std::max(1, width), std::max(1, height)};
  const double per_mm = png_pixels_per_mm(layout, dpi);
  return {std::max(1.0, std::round(layout.sheet_width_mm * per_mm)), std::max(1.0, std::round(layout.sheet_height_mm * per_mm))};
}
}  // namespace

void add_png_estimate(JobEstimate& job, int width, int height, const PageSettings& page, double dpi) {
  const auto [w, h] = png_size(width, height, page, dpi);
  char what[96];
  std::snprintf(what, sizeof what, "the %.0fx%.0f PNG raster", w, h);
  job.add(what, w * h * kPngBytesPerPixel, w * h * kPngSecondsPerPixel, "lower --dpi or page.width_mm");
}

void check_png_size(int width, int height, const PageSettings& page, double dpi, const std::string& path) {
  const auto [w, h] = png_size(width, height, page, dpi);
  if (w * h > kMaxPngPixels || std::max(w, h) > kMaxPngSide) {
    char got[160];
    std::snprintf(got, sizeof got, "; the %.0f mm page at %g dpi is %.0f x %.0f px: lower --dpi or page.width_mm",
                  page_layout(width, height, page).sheet_width_mm, dpi, w, h);
    throw InputError(path, "--dpi", "expected a PNG of at most 400 megapixels and 32767 px a side" + std::string(got));
  }
}

void write_drawing_png(const Drawing& d, const PageSettings& page, const std::string& path, double dpi) {
  check_png_size(d.width, d.height, page, dpi, path);
  const auto [wd, hd] = png_size(d.width, d.height, page, dpi);
  const int w = static_cast<int>(wd), h = static_cast<int>(hd);
  const PageLayout layout = page_layout(d.width, d.height, page);
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  check(cairo_surface_status(surface.get()), path);
  {
    ContextPtr cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    // (Without a sheet or a dpi the drawing's pixels are the PNG's: no transform at all.)
    if (page.paper != PageSettings::Paper::none || dpi > 0) set_sheet_transform(cr.get(), layout, png_pixels_per_mm(layout, dpi));
    draw_marks(cr.get(), d, page);
    check(cairo_status(cr.get()), path);
  }
  cairo_surface_flush(surface.get());
  write_atomically(path, [&](const std::string& tmp) { check(cairo_surface_write_to_png(surface.get(), tmp.c_str()), path); });
}

}  // namespace inkmat
