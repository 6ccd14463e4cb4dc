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
#include <inkmat/core/image_io.h>
#include <inkmat/output/cairo_ptr.h>

namespace inkmat {

namespace {

constexpr double kPointsPerMm = 72.0 / 25.4;

// Fixed 3-decimal numbers without trailing zeros: compact, locale-free, deterministic.
void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) v = 0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  out += s;
}

std::string number(double v) {
  std::string s;
  append_number(s, v);
  return s;
}

bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

using SurfacePtr = CairoSurface;
using ContextPtr = CairoContext;

void check(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError(path, "", std::string("cannot write the file: ") + cairo_status_to_string(status));
}

// Draws every layer in drawing coordinates (the caller has set the transform).
void draw_marks(cairo_t* cr, const Drawing& d, double pen_px) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, pen_px);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const DrawingLayer& layer : d.layers) {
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

}  // namespace

std::string drawing_to_svg(const Drawing& d, const PageSettings& page) {
  const double mm = mm_per_pixel(d, page);
  const double pen = pen_width_px(d, page);
  std::string out;
  out.reserve(1 << 16);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" version=\"1.1\" width=\"" +
         number(d.width * mm) + "mm\" height=\"" + number(d.height * mm) + "mm\" viewBox=\"0 0 " +
         std::to_string(d.width) + " " + std::to_string(d.height) + "\">\n";
  out += "<!-- inkmat: pen " + number(page.pen_width_mm) + " mm; black ink on white paper -->\n";
  for (const DrawingLayer& layer : d.layers) {
    out += "<g id=\"" + layer.id + "\" inkscape:groupmode=\"layer\" inkscape:label=\"" + layer.id +
           "\" fill=\"none\" stroke=\"#000\" stroke-width=\"" + number(pen) +
           "\" stroke-linecap=\"round\" stroke-linejoin=\"round\">\n";
    for (const Polyline& s : layer.strokes) {
      std::string path;
      for (const Vec2& p : s.points) {
        if (!finite(p)) continue;
        path += path.empty() ? "M" : " L";
        append_number(path, p.x);
        path += ' ';
        append_number(path, p.y);
      }
      if (path.empty()) continue;
      if (s.closed) path += " Z";
      out += "<path d=\"" + path + "\"/>\n";
    }
    if (!layer.dots.empty()) {
      // Dots are filled discs of the pen's diameter (a plotter draws them as tiny circles).
      out += "<g fill=\"#000\" stroke=\"none\">\n";
      const std::string r = number(0.5 * pen);
      for (const Vec2& p : layer.dots) {
        if (!finite(p)) continue;
        out += "<circle cx=\"";
        append_number(out, p.x);
        out += "\" cy=\"";
        append_number(out, p.y);
        out += "\" r=\"" + r + "\"/>\n";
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
  const double mm = mm_per_pixel(d, page);
  write_atomically(path, [&](const std::string& tmp) {
    SurfacePtr surface(cairo_pdf_surface_create(tmp.c_str(), d.width * mm * kPointsPerMm, d.height * mm * kPointsPerMm));
    check(cairo_surface_status(surface.get()), path);
    {
      ContextPtr cr(cairo_create(surface.get()));
      cairo_scale(cr.get(), mm * kPointsPerMm, mm * kPointsPerMm);
      draw_marks(cr.get(), d, pen_width_px(d, page));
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

std::pair<double, double> png_size(int width, int height, const PageSettings& page, double dpi) {
  Drawing d;
  d.width = width;
  d.height = height;
  const double scale = dpi > 0 ? mm_per_pixel(d, page) / 25.4 * dpi : 1.0;
  return {std::max(1.0, std::round(width * scale)), std::max(1.0, std::round(height * scale))};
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
                  width * mm_per_pixel(Drawing{width, height, {}}, page), dpi, w, h);
    throw InputError(path, "--dpi", "expected a PNG of at most 400 megapixels and 32767 px a side" + std::string(got));
  }
}

void write_drawing_png(const Drawing& d, const PageSettings& page, const std::string& path, double dpi) {
  check_png_size(d.width, d.height, page, dpi, path);
  const auto [wd, hd] = png_size(d.width, d.height, page, dpi);
  const int w = static_cast<int>(wd), h = static_cast<int>(hd);
  const double scale = dpi > 0 ? mm_per_pixel(d, page) / 25.4 * dpi : 1.0;
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  check(cairo_surface_status(surface.get()), path);
  {
    ContextPtr cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    cairo_scale(cr.get(), scale, scale);
    draw_marks(cr.get(), d, pen_width_px(d, page));
    check(cairo_status(cr.get()), path);
  }
  cairo_surface_flush(surface.get());
  write_atomically(path, [&](const std::string& tmp) { check(cairo_surface_write_to_png(surface.get(), tmp.c_str()), path); });
}

}  // namespace inkmat
