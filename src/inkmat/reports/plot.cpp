// Charts drawn by PLplot, figure sheets and polyline overlays drawn with cairo (see plot.h).
//
// Everything is drawn into cairo ARGB32 image surfaces (native-endian 0xAARRGGBB words,
// premultiplied alpha) and converted to inkmat's planar float Image at the end: PLplot's
// "extcairo" device draws a chart onto a cairo context of ours. Sheet captions use cairo's
// "toy" text API with DejaVu Sans. Every string goes through sanitize_text first: invalid UTF-8
// would put a cairo context into a sticky error state (blank output) and make PLplot complain.
#include <inkmat/reports/plot.h>

#include <cairo.h>
#include <plplot.h>

#include <inkmat/output/cairo_ptr.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>


namespace inkmat {
namespace {

constexpr int kMaxSide = 16384;       // largest plot / sheet side we draw
constexpr double kHuge = 1e200;       // data beyond this magnitude is left out
constexpr double kMaxCoord = 4e6;     // cairo's fixed-point coordinates stay well inside ±8e6
const char* const kFontFamily = "DejaVu Sans";

// ---- cairo ownership -------------------------------------------------------------------------

using Surface = CairoSurface;  // output/cairo_ptr.h
using Context = CairoContext;

/// A surface and a context drawing on it. cairo never returns null here: on failure (size
/// beyond its limits, no memory) both are "error objects" on which drawing does nothing.
struct Canvas {
  Surface surface;
  Context cr;
  int width = 0, height = 0;
  bool ok() const {
    return cairo_surface_status(surface.get()) == CAIRO_STATUS_SUCCESS && cairo_status(cr.get()) == CAIRO_STATUS_SUCCESS;
  }
};

void prepare_context(cairo_t* cr) {
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);  // layout independent of hinting
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_SLIGHT);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
  cairo_select_font_face(cr, kFontFamily, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
}

Canvas make_canvas(int width, int height, cairo_format_t format = CAIRO_FORMAT_ARGB32) {
  Canvas c;
  c.width = width;
  c.height = height;
  c.surface.reset(cairo_image_surface_create(format, width, height));
  c.cr.reset(cairo_create(c.surface.get()));
  prepare_context(c.cr.get());
  return c;
}

void paint_white(cairo_t* cr) {
  cairo_save(cr);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_restore(cr);
}

// ---- conversions between cairo surfaces and Image ----------------------------------------------

double clamp01(double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0; }

std::uint32_t read_word(const unsigned char* row, int x) {
  std::uint32_t p;
  std::memcpy(&p, row + 4 * static_cast<std::size_t>(x), sizeof p);
  return p;
}

/// Copies an ARGB32 surface (un-premultiplying) into `out` at (x0, y0), clipped to `out`.
void blit(cairo_surface_t* surface, Image& out, int x0, int y0) {
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  if (data == nullptr || cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) return;
  const int w = cairo_image_surface_get_width(surface), h = cairo_image_surface_get_height(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int y = 0; y < h; ++y) {
    const int oy = y0 + y;
    if (oy < 0 || oy >= out.height()) continue;
    const unsigned char* row = data + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride);
    for (int x = 0; x < w; ++x) {
      const int ox = x0 + x;
      if (ox < 0 || ox >= out.width()) continue;
      const std::uint32_t p = read_word(row, x);
      const float a = static_cast<float>((p >> 24) & 0xffu);
      const float s = a > 0 ? 1.0f / a : 0.0f;
      out.at(ox, oy, 0) = std::min(1.0f, static_cast<float>((p >> 16) & 0xffu) * s);
      out.at(ox, oy, 1) = std::min(1.0f, static_cast<float>((p >> 8) & 0xffu) * s);
      out.at(ox, oy, 2) = std::min(1.0f, static_cast<float>(p & 0xffu) * s);
    }
  }
}

Image surface_to_rgb(cairo_surface_t* surface, int width, int height) {
  Image out = Image::rgb(width, height, 1.0f);
  blit(surface, out, 0, 0);
  return out;
}

/// Channel index for red/green/blue of a gray ("Y", or 2 channels: the first) or RGB image.
int source_channel(const Image& image, int c) { return image.channels() >= 3 ? c : 0; }

/// An opaque ARGB32 surface holding `image` (values clamped to [0,1], quantised to 8 bits).
Surface image_to_surface(const Image& image) {
  Surface s(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, image.width(), image.height()));
  if (cairo_surface_status(s.get()) != CAIRO_STATUS_SUCCESS) return s;
  cairo_surface_flush(s.get());
  unsigned char* data = cairo_image_surface_get_data(s.get());
  const int stride = cairo_image_surface_get_stride(s.get());
  if (data == nullptr || image.channels() == 0) return s;
  for (int y = 0; y < image.height(); ++y) {
    unsigned char* row = data + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride);
    for (int x = 0; x < image.width(); ++x) {
      std::uint32_t p = 0xff000000u;
      for (int c = 0; c < 3; ++c) {
        const double v = clamp01(static_cast<double>(image.at(x, y, source_channel(image, c))));
        p |= static_cast<std::uint32_t>(std::lround(v * 255.0)) << (16 - 8 * c);
      }
      std::memcpy(row + 4 * static_cast<std::size_t>(x), &p, sizeof p);
    }
  }
  cairo_surface_mark_dirty(s.get());
  return s;
}

// ---- text ------------------------------------------------------------------------------------

/// Valid UTF-8 with control characters turned into spaces; invalid bytes become '?'.
std::string sanitize_text(const std::string& in) {
  std::string out;
  out.reserve(in.size());
  const auto* s = reinterpret_cast<const unsigned char*>(in.data());
  const std::size_t n = in.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      out += (c < 0x20 || c == 0x7f) ? ' ' : static_cast<char>(c);
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if (c >= 0xc2 && c <= 0xdf) { len = 2; cp = c & 0x1fu; }
    else if (c >= 0xe0 && c <= 0xef) { len = 3; cp = c & 0x0fu; }
    else if (c >= 0xf0 && c <= 0xf4) { len = 4; cp = c & 0x07u; }
    bool good = len > 0 && i + static_cast<std::size_t>(len) <= n;
    for (int k = 1; good && k < len; ++k) {
      const unsigned char cc = s[i + static_cast<std::size_t>(k)];
      if ((cc & 0xc0u) != 0x80u) good = false;
      cp = (cp << 6) | (cc & 0x3fu);
    }
    if (good) {
      const bool overlong = (len == 3 && cp < 0x800) || (len == 4 && cp < 0x10000);
      const bool invalid = (cp >= 0xd800 && cp <= 0xdfff) || cp > 0x10ffff || (cp >= 0x80 && cp < 0xa0);
      good = !overlong && !invalid;
    }
    if (good) {
      out.append(in, i, static_cast<std::size_t>(len));
      i += static_cast<std::size_t>(len);
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

/// Text measurement and drawing at one font size on one context (the sheets' titles and captions).
class Text {
 public:
  Text(cairo_t* cr, double size) : cr_(cr), size_(size) {
    cairo_set_font_size(cr_, size_);
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    line_height_ = fe.ascent + fe.descent;
    ascent_ = fe.ascent;
  }
  double line_height() const { return line_height_; }
  /// Advance width of a sanitized string.
  double width(const std::string& s) const {
    if (s.empty()) return 0;
    cairo_set_font_size(cr_, size_);
    cairo_text_extents_t te;
    cairo_text_extents(cr_, s.c_str(), &te);
    return te.x_advance;
  }
  /// Draws `s` centred on x, its line's top at y.
  void draw_centred(const std::string& s, double x, double y) const {
    if (s.empty()) return;
    cairo_move_to(cr_, x - 0.5 * width(s), y + ascent_);
    cairo_show_text(cr_, s.c_str());
    cairo_new_path(cr_);
  }

 private:
  cairo_t* cr_;
  double size_, line_height_ = 0, ascent_ = 0;
};

/// A font size at most `size` at which `s` fits in `max_width` (not below `min_size`).
double fitting_size(cairo_t* cr, const std::string& s, double size, double max_width, double min_size) {
  const double w = Text(cr, size).width(s);
  if (w <= max_width || w <= 0) return size;
  return std::max(min_size, size * max_width / w);
}

// ---- data and axis ranges --------------------------------------------------------------------

double clamp_coord(double v) { return std::clamp(v, -kMaxCoord, kMaxCoord); }
bool usable(double v) { return std::isfinite(v) && std::abs(v) < kHuge; }
bool usable_y(double v, bool log) { return usable(v) && (!log || v > 0); }

struct Extent {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!usable(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

/// The points of a series PLplot draws, in axis space (log10 y on a log axis), as runs broken
/// where a value cannot be drawn; a steps series becomes its staircase over the bin edges.
std::vector<std::vector<Vec2>> series_runs(const PlotSeries& s, bool log_y) {
  std::vector<std::vector<Vec2>> runs(1);
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (usable(s.x[i]) && usable_y(s.y[i], log_y)) runs.back().push_back({s.x[i], log_y ? std::log10(s.y[i]) : s.y[i]});
    else if (!runs.back().empty()) runs.emplace_back();
  }
  if (runs.back().empty()) runs.pop_back();
  if (s.style != PlotSeries::Style::steps) return runs;
  for (auto& run : runs) {
    if (run.size() < 2) continue;
    std::vector<Vec2> st;
    for (std::size_t i = 0, m = run.size(); i < m; ++i) {
      const double left = i == 0 ? 1.5 * run[0].x - 0.5 * run[1].x : 0.5 * (run[i - 1].x + run[i].x);
      const double right = i + 1 == m ? 1.5 * run[i].x - 0.5 * run[i - 1].x : 0.5 * (run[i].x + run[i + 1].x);
      st.push_back({left, run[i].y});
      st.push_back({right, run[i].y});
    }
    run = std::move(st);
  }
  return runs;
}

/// An axis range in axis space: the data extent with a 5% margin (widened when it is a single
/// value), then the explicit limits that are usable on this axis put in as given.
std::pair<double, double> axis_range(Extent e, std::optional<double> lo, std::optional<double> hi, bool log) {
  const auto ok = [log](const std::optional<double>& v) { return v && usable(*v) && (!log || *v > 0); };
  const auto to_axis = [log](double v) { return log ? std::log10(v) : v; };
  if (!e.valid()) e = {log ? -1.0 : 0.0, log ? 0.0 : 1.0};
  double a = e.lo, b = e.hi;
  const double span = b - a;
  if (span > 1e-12 * std::max(std::abs(a), std::abs(b))) {
    a -= 0.05 * span;
    b += 0.05 * span;
  } else {
    const double d = log ? 0.5 : (a == 0 ? 1.0 : 0.1 * std::abs(a));
    a -= d;
    b += d;
  }
  const double width = b - a;
  if (ok(lo)) a = to_axis(*lo);
  if (ok(hi)) b = to_axis(*hi);
  if (ok(lo) && ok(hi) && a > b) std::swap(a, b);
  if (!(b - a > 1e-12 * std::max(std::abs(a), std::abs(b)))) {
    if (ok(lo) && !ok(hi)) b = a + width;
    else a = b - width;
  }
  if (!(b - a > 1e-12 * std::max(std::abs(a), std::abs(b))) || !std::isfinite(b - a)) return {0.0, 1.0};
  return {a, b};
}

/// Axis ranges of a plot (x, then y in axis space); y from what lies inside the x range, so
/// that an explicit x range zooms in; a linear y axis includes 0.
std::array<double, 4> plot_ranges(const Plot& plot) {
  Extent ex, ey;
  for (const PlotSeries& s : plot.series)
    for (const auto& run : series_runs(s, plot.log_y))
      for (const Vec2& p : run) ex.add(p.x);
  for (const PlotPoint& p : plot.points)
    if (usable(p.x) && usable_y(p.y, plot.log_y)) ex.add(p.x);
  for (const PlotMarker& m : plot.vertical_markers) ex.add(m.value);
  const auto [x0, x1] = axis_range(ex, plot.x_min, plot.x_max, false);
  const double tol = 1e-9 * (x1 - x0);
  const auto add_y = [&](double x, double y) {
    if (x >= x0 - tol && x <= x1 + tol) ey.add(y);
  };
  for (const PlotSeries& s : plot.series)
    for (const auto& run : series_runs(s, plot.log_y))
      for (const Vec2& p : run) add_y(p.x, p.y);
  for (const PlotPoint& p : plot.points)
    if (usable(p.x) && usable_y(p.y, plot.log_y)) add_y(p.x, plot.log_y ? std::log10(p.y) : p.y);
  for (const PlotMarker& m : plot.horizontal_markers)
    if (usable_y(m.value, plot.log_y)) ey.add(plot.log_y ? std::log10(m.value) : m.value);
  if (!plot.log_y) ey.add(0);
  const auto [y0, y1] = axis_range(ey, plot.y_min, plot.y_max, plot.log_y);
  return {x0, x1, y0, y1};
}

// ---- ticks (the step is ours so that the labels can show the digits it needs) ---------------------

/// A 1, 2 or 5 x 10^k step giving about `target` intervals over `span`.
double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw * (1 - 1e-9)) return m * mag;
  return 10 * mag;
}

struct TickFormat {
  double step = 1;
  bool scientific = false;
};

/// "0.0025", "150", "5e-7", "0"; a Unicode minus sign for negative values.
std::string tick_label(double v, const TickFormat& f) {
  char buf[64];
  if (std::abs(v) < 1e-9 * f.step) v = 0;
  if (v == 0) return "0";
  if (f.scientific) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    const int decimals = std::clamp(static_cast<int>(-std::floor(std::log10(f.step) + 1e-9)), 0, 10);
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  std::string s = buf;
  if (const std::size_t e = s.find('e'); e != std::string::npos) {  // "5e-07" -> "5e-7"
    std::size_t d = e + 1 + (s[e + 1] == '-' || s[e + 1] == '+' ? 1 : 0);
    while (d + 1 < s.size() && s[d] == '0') s.erase(d, 1);
    if (s[e + 1] == '+') s.erase(e + 1, 1);
  }
  if (!s.empty() && s[0] == '-') s = "\u2212" + s.substr(1);
  return s;
}

void label_callback(PLINT, PLFLT value, PLCHAR_NC_VECTOR label, PLINT length, PLPointer data) {
  std::snprintf(label, static_cast<std::size_t>(length), "%s", tick_label(value, *static_cast<TickFormat*>(data)).c_str());
}

TickFormat linear_format(double lo, double hi, int target) {
  const double max_abs = std::max(std::abs(lo), std::abs(hi));
  return {nice_step(hi - lo, target), max_abs >= 1e6 || max_abs < 1e-3};
}

// ---- drawing a chart with PLplot ------------------------------------------------------------------

/// PLplot keeps its state in globals (the current stream): one chart at a time.
std::mutex plplot_mutex;

/// Text for PLplot: sanitized, its escape character '#' doubled.
std::string pl_text(const std::string& s) {
  std::string out;
  for (char c : sanitize_text(s)) out += c == '#' ? std::string("##") : std::string(1, c);
  return out;
}

/// PLplot's character height is about the height of a capital: its cairo driver sets the font
/// size (the em) this many times larger (measured with DejaVu Sans).
constexpr double kFontPerCharHeight = 1.31;

/// Approximate advance of a string in ems (for margins and label placement; DejaVu Sans digits
/// are 0.64 em wide, lower case letters about 0.55).
double text_width_em(const std::string& s) {
  double n = 0;
  for (unsigned char c : s) n += (c & 0xc0u) != 0x80u ? 1 : 0;  // code points
  return 0.62 * n;
}

void require_cairo_driver() {
  static const bool found = [] {
    std::vector<const char*> menu(256), names(256);
    int n = static_cast<int>(names.size());
    const char** menu_ptr = menu.data();
    const char** names_ptr = names.data();
    plgDevs(&menu_ptr, &names_ptr, &n);
    for (int i = 0; i < n; ++i)
      if (names[static_cast<std::size_t>(i)] && std::strcmp(names[static_cast<std::size_t>(i)], "extcairo") == 0) return true;
    return false;
  }();
  if (!found) throw std::runtime_error("PLplot has no 'extcairo' device: install the Debian package plplot-driver-cairo");
}

enum Corner { kTopRight, kBottomRight, kTopLeft, kBottomLeft };

struct Drawn {
  PlotArea area;
  double legend_w = 0, legend_h = 0;     // as fractions of the plot area's width and height
  std::vector<Vec2> occupied;             // what the legend should not hide, as fractions of the area
};

/// Draws `plot` with PLplot onto `cr` (w x h pixels, already white), the legend in `corner`.
Drawn draw_chart(cairo_t* cr, const Plot& plot, int w, int h, Corner corner) {
  const auto [x0, x1, y0, y1] = plot_ranges(plot);
  const bool log = plot.log_y;
  const double font = std::clamp(h / 40.0, 9.0, 18.0), unit = font / 12.0;  // the em in pixels
  const double chr = font / kFontPerCharHeight;                              // PLplot's character height
  const bool text = w >= 12 * font && h >= 8 * font;
  const int vertical_markers = static_cast<int>(plot.vertical_markers.size());
  const int first_series = 3, first_marker = first_series + static_cast<int>(plot.series.size());
  const int first_point = first_marker + vertical_markers + static_cast<int>(plot.horizontal_markers.size());

  PLINT stream = 0;
  plmkstrm(&stream);
  plsdev("extcairo");
  plspage(0, 0, w, h, 0, 0);
  plscmap0n(first_point + static_cast<int>(plot.points.size()));
  plscol0(0, 255, 255, 255);  // background
  plscol0(1, 0, 0, 0);        // axes and text
  plscol0(2, 204, 204, 204);  // legend frame
  const auto set = [](int index, const PlotColour& c) {
    plscol0(index, static_cast<int>(std::lround(255 * clamp01(c.r))), static_cast<int>(std::lround(255 * clamp01(c.g))),
            static_cast<int>(std::lround(255 * clamp01(c.b))));
  };
  for (std::size_t i = 0; i < plot.series.size(); ++i) set(first_series + static_cast<int>(i), plot.series[i].colour);
  for (int i = 0; i < vertical_markers; ++i) set(first_marker + i, plot.vertical_markers[static_cast<std::size_t>(i)].colour);
  for (std::size_t i = 0; i < plot.horizontal_markers.size(); ++i)
    set(first_marker + vertical_markers + static_cast<int>(i), plot.horizontal_markers[i].colour);
  for (std::size_t i = 0; i < plot.points.size(); ++i) set(first_point + static_cast<int>(i), plot.points[i].colour);
  plinit();
  pl_cmd(PLESC_DEVINIT, cr);
  pladv(0);
  PLFLT sx0, sx1, sy0, sy1;
  plgspa(&sx0, &sx1, &sy0, &sy1);
  const double px_per_mm = w / (sx1 - sx0);
  const double chr_mm = chr / px_per_mm;
  plschr(chr_mm, 1.0);
  plsmaj(0.45 * chr_mm, 1.0);
  plsmin(0.25 * chr_mm, 1.0);

  // Margins in pixels, from the text they hold.
  const int y_target = std::clamp(static_cast<int>(h / (4.0 * font)), 2, 9);
  TickFormat y_format = linear_format(y0, y1, y_target);
  double y_label_em = 3;  // "10^-8"
  if (!log) {
    y_label_em = 1;
    const double first = std::ceil(y0 / y_format.step);
    for (int k = 0; k < 30 && (first + k) * y_format.step <= y1; ++k)
      y_label_em = std::max(y_label_em, text_width_em(tick_label((first + k) * y_format.step, y_format)));
  }
  const std::string title = pl_text(plot.title), x_label = pl_text(plot.x_label), y_label = pl_text(plot.y_label);
  const double left = text ? font * (y_label_em + 0.9 + (y_label.empty() ? 0.0 : 1.4)) : 0.0;
  const double right = text ? 1.5 * font : 0.0;
  const double top = text ? font * (title.empty() ? 0.8 : 2.6) : 0.0;
  const double bottom = text ? font * (x_label.empty() ? 2.0 : 3.3) : 0.0;
  // The box on pixel centres, so that its 1-pixel lines are crisp.
  const auto snap = [](double px) { return std::floor(px) + 0.5; };
  plvpor(snap(left) / w, snap(w - right) / w, 1 - snap(h - bottom) / h, 1 - snap(top) / h);
  plwind(x0, x1, y0, y1);
  PLFLT vx0, vx1, vy0, vy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  Drawn out;
  out.area = {vx0 * w, (1 - vy1) * h, vx1 * w, (1 - vy0) * h, x0, x1, log ? std::pow(10.0, y0) : y0,
              log ? std::pow(10.0, y1) : y1, log};
  const double area_w = out.area.right - out.area.left, area_h = out.area.bottom - out.area.top;
  const double em_x = font / area_w * (x1 - x0), em_y = font / area_h * (y1 - y0);  // one em in world units
  // A label on a white box, so that it reads over lines (reference point: left, centre or right
  // of the string, `just` 0, 0.5 or 1, at the middle of its capitals as PLplot puts it).
  struct Label {
    double x, y, just;
    std::string text;
    int colour;
  };
  std::vector<Label> labels_on_top;  // drawn after the data
  const auto boxed_label = [&](double x, double y, double just, const std::string& label, int colour) {
    labels_on_top.push_back({x, y, just, label, colour});
  };
  const auto draw_boxed_label = [&](const Label& l) {
    const double x = l.x, y = l.y, just = l.just;
    const std::string& label = l.text;
    const int colour = l.colour;
    const double lw = (text_width_em(label) + 0.3) * em_x, lx = x - just * lw + (just - 0.5) * 0.3 * em_x;
    const PLFLT bx[4] = {lx, lx + lw, lx + lw, lx}, by[4] = {y - 0.55 * em_y, y - 0.55 * em_y, y + 0.55 * em_y, y + 0.55 * em_y};
    plcol0(0);
    plfill(4, bx, by);
    plcol0(colour);
    plptex(x, y, 1, 0, just, label.c_str());
  };

  const double thin = std::max(1.0, unit);  // axes and marker lines
  // World x or y of the pixel centre nearest to a value (crisp 1-pixel marker lines).
  const auto snap_x = [&](double x) { return x0 + (snap(out.area.x_to_pixel(x)) - out.area.left) / area_w * (x1 - x0); };
  const auto snap_y = [&](double y) { return y0 + (out.area.bottom - snap(out.area.bottom - (y - y0) / (y1 - y0) * area_h)) / area_h * (y1 - y0); };

  // Axes box, ticks and numbers.
  plcol0(1);
  plwidth(thin);
  TickFormat x_format = linear_format(x0, x1, std::clamp(static_cast<int>(area_w / (6.0 * font)), 2, 10));
  plslabelfunc(label_callback, &x_format);
  const bool explicit_x = !plot.x_ticks.empty();
  plbox(!text ? "bc" : explicit_x ? "bc" : "bcnsto", explicit_x ? 0 : x_format.step, 0, "", 0, 0);
  if (text && explicit_x) {
    for (const auto& [value, label] : plot.x_ticks) {
      if (!usable(value) || value < x0 - 1e-9 * (x1 - x0) || value > x1 + 1e-9 * (x1 - x0)) continue;
      pljoin(value, y0, value, y0 + 0.45 * chr / area_h * (y1 - y0));
      pljoin(value, y1, value, y1 - 0.45 * chr / area_h * (y1 - y0));
      plmtex("b", 1.5, (value - x0) / (x1 - x0), 0.5, pl_text(label).c_str());
    }
  }
  plslabelfunc(label_callback, &y_format);
  plbox("", 0, 0, !text ? "bc" : log ? "bcnstlv" : "bcnstvo", log ? 0 : y_format.step, 0);
  plslabelfunc(nullptr, nullptr);
  if (text) {
    // plmtex's displacements are in character heights.
    plmtex("b", 3.4, 0.5, 0.5, x_label.c_str());
    plmtex("l", (y_label_em + 0.9) * kFontPerCharHeight, 0.5, 0.5, y_label.c_str());
    const double title_scale = std::min(1.2, (w - 2 * font) / font / std::max(1.0, text_width_em(title)));
    plschr(chr_mm, std::max(0.5, title_scale));
    plmtex("t", 1.3, 0.5, 0.5, title.c_str());
    plschr(chr_mm, 1.0);
  }
  const auto occupy = [&](double x, double y) {
    if (x >= x0 && x <= x1 && y >= y0 && y <= y1) out.occupied.push_back({(x - x0) / (x1 - x0), (y - y0) / (y1 - y0)});
  };
  // A dashed style scaled with the line: about matplotlib's "--" (in micrometres, as PLplot wants).
  const auto dash = [&](bool dashed, double width_px) {
    const PLINT mark = static_cast<PLINT>(3.7 * width_px / px_per_mm * 1000), space = static_cast<PLINT>(1.6 * width_px / px_per_mm * 1000);
    if (dashed) plstyl(1, &mark, &space);
    else plstyl(0, nullptr, nullptr);
  };

  // Marker lines with their labels, left to right; a label that would touch the one before
  // it moves down a line.
  std::vector<int> by_x(static_cast<std::size_t>(vertical_markers));
  for (int i = 0; i < vertical_markers; ++i) by_x[static_cast<std::size_t>(i)] = i;
  std::stable_sort(by_x.begin(), by_x.end(), [&](int a, int b) {
    return plot.vertical_markers[static_cast<std::size_t>(a)].value < plot.vertical_markers[static_cast<std::size_t>(b)].value;
  });
  double last_label_right = -kHuge, label_drop = 0;
  for (const int i : by_x) {
    const PlotMarker& m = plot.vertical_markers[static_cast<std::size_t>(i)];
    if (!usable(m.value) || m.value < x0 || m.value > x1) continue;
    plcol0(first_marker + i);
    plwidth(thin);
    dash(m.dashed, thin);
    pljoin(snap_x(m.value), y0, snap_x(m.value), y1);
    const std::string label = pl_text(m.label);
    if (!text || label.empty()) continue;
    const double label_w = (text_width_em(label) + 0.3) * em_x;
    const bool on_right = m.value + label_w < x1;
    const double lx = on_right ? m.value + 0.3 * em_x : m.value - 0.3 * em_x;
    const double label_left = on_right ? lx : lx - label_w;
    label_drop = label_left < last_label_right ? label_drop + 1.3 : 0;
    last_label_right = label_left + label_w;
    const double ly = y1 - (0.9 + label_drop) * em_y;
    boxed_label(lx, ly, on_right ? 0 : 1, label, first_marker + i);
    for (double f = 0; f <= 1; f += 0.25) occupy(on_right ? lx + f * label_w : lx - f * label_w, ly);
  }
  for (std::size_t i = 0; i < plot.horizontal_markers.size(); ++i) {
    const PlotMarker& m = plot.horizontal_markers[i];
    const double v = log && m.value > 0 ? std::log10(m.value) : m.value;
    if (!usable_y(m.value, log) || v < y0 || v > y1) continue;
    plcol0(first_marker + vertical_markers + static_cast<int>(i));
    plwidth(thin);
    dash(m.dashed, thin);
    pljoin(x0, snap_y(v), x1, snap_y(v));
    if (!text || m.label.empty()) continue;
    const double ly = v + (v + 1.3 * em_y < y1 ? 0.7 : -0.7) * em_y;
    boxed_label(x1 - 0.3 * em_x, ly, 1, pl_text(m.label), first_marker + vertical_markers + static_cast<int>(i));
    occupy(x1 - 0.5 * em_x, ly);
  }

  // The data.
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    const double width = (usable(s.line_width) && s.line_width > 0 ? std::min(s.line_width, 20.0) : 1.5) * unit;
    plcol0(first_series + static_cast<int>(i));
    plwidth(width);
    dash(s.dashed && s.style != PlotSeries::Style::points, width);
    for (const auto& run : series_runs(s, log)) {
      std::vector<PLFLT> xs, ys;
      for (const Vec2& p : run) {
        xs.push_back(clamp_coord(p.x));
        ys.push_back(clamp_coord(p.y));
        occupy(p.x, p.y);
      }
      if (s.style != PlotSeries::Style::points) plline(static_cast<PLINT>(xs.size()), xs.data(), ys.data());
      const double r = std::max(1.5, 2 * width);  // dots: filled circles of this radius in pixels
      for (std::size_t k = 0; s.style == PlotSeries::Style::points && k < xs.size(); ++k)
        plarc(xs[k], ys[k], r / area_w * (x1 - x0), r / area_h * (y1 - y0), 0, 360, 0, true);
    }
  }
  dash(false, 1);
  for (std::size_t i = 0; i < plot.points.size(); ++i) {
    const PlotPoint& p = plot.points[i];
    const double py = log && p.y > 0 ? std::log10(p.y) : p.y;
    if (!usable(p.x) || !usable_y(p.y, log) || p.x < x0 || p.x > x1 || py < y0 || py > y1) continue;
    plcol0(first_point + static_cast<int>(i));
    plwidth(std::max(1.0, 1.5 * unit));
    plarc(p.x, py, 0.4 * font / area_w * (x1 - x0), 0.4 * font / area_h * (y1 - y0), 0, 360, 0, false);
    // The label at the upper right of the circle, or on the side and height where it fits.
    const std::string label = pl_text(p.label);
    const bool to_right = p.x + (text_width_em(label) + 1) * em_x < x1, above = py + 1.6 * em_y < y1;
    const double lx = p.x + (to_right ? 0.5 : -0.5) * em_x, ly = py + (above ? 1.0 : -1.0) * em_y;
    if (text && !label.empty()) boxed_label(lx, ly, to_right ? 0 : 1, label, first_point + static_cast<int>(i));
    occupy(lx, ly);
  }

  for (const Label& l : labels_on_top) draw_boxed_label(l);

  // The legend: lines (dashed as drawn) or dots, in the asked-for corner.
  std::vector<std::string> labels;
  std::vector<const char*> texts, symbols;
  std::vector<PLINT> options, colours, styles, text_colours, symbol_numbers;
  std::vector<PLFLT> widths, symbol_scales;
  for (std::size_t i = 0; i < plot.series.size(); ++i) labels.push_back(pl_text(plot.series[i].label));
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (labels[i].empty() || !text) continue;
    const bool points = s.style == PlotSeries::Style::points;
    texts.push_back(labels[i].c_str());
    options.push_back(points ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE);
    colours.push_back(first_series + static_cast<int>(i));
    text_colours.push_back(1);
    styles.push_back(s.dashed ? 2 : 1);  // the legend takes PLplot's predefined styles: 2 is dashed
    widths.push_back((usable(s.line_width) && s.line_width > 0 ? std::min(s.line_width, 6.0) : 1.5) * unit);
    symbols.push_back("•");
    symbol_scales.push_back(1.0);
    symbol_numbers.push_back(1);
  }
  if (!texts.empty()) {
    const PLINT position = PL_POSITION_INSIDE | PL_POSITION_VIEWPORT |
                           (corner == kTopRight || corner == kBottomRight ? PL_POSITION_RIGHT : PL_POSITION_LEFT) |
                           (corner == kTopRight || corner == kTopLeft ? PL_POSITION_TOP : PL_POSITION_BOTTOM);
    PLFLT legend_w = 0, legend_h = 0;
    pllegend(&legend_w, &legend_h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, 0.015, 0.02, 0.07, 0, 2, 1, 0,
             0, static_cast<PLINT>(texts.size()), options.data(), 0.8, 1.0, 1.6, 0, text_colours.data(), texts.data(),
             nullptr, nullptr, nullptr, nullptr, colours.data(), styles.data(), widths.data(), colours.data(),
             symbol_scales.data(), symbol_numbers.data(), symbols.data());
    out.legend_w = legend_w;
    out.legend_h = legend_h;
  }
  plend1();
  return out;
}

/// How many of the data and label samples a legend of the drawn size would hide in `corner`.
std::size_t hidden_by_legend(const Drawn& d, Corner corner) {
  const double margin_x = 0.015, margin_y = 0.02;
  const bool right = corner == kTopRight || corner == kBottomRight, top = corner == kTopRight || corner == kTopLeft;
  const double lx0 = right ? 1 - margin_x - d.legend_w : margin_x, ly0 = top ? 1 - margin_y - d.legend_h : margin_y;
  std::size_t n = 0;
  for (const Vec2& p : d.occupied)
    n += p.x >= lx0 && p.x <= lx0 + d.legend_w && p.y >= ly0 && p.y <= ly0 + d.legend_h ? 1 : 0;
  return n;
}

/// A white ARGB canvas with the chart on it; the legend in the corner where it hides least
/// (top right when that hides nothing), which takes a second drawing when it is not top right.
std::pair<Canvas, Drawn> chart_canvas(const Plot& plot, int width, int height) {
  require_cairo_driver();
  const int w = std::clamp(width, 1, kMaxSide), h = std::clamp(height, 1, kMaxSide);
  const std::lock_guard<std::mutex> lock(plplot_mutex);
  Corner best = kTopRight;
  for (int pass = 0;; ++pass) {
    Canvas c = make_canvas(w, h);
    paint_white(c.cr.get());
    Drawn d = draw_chart(c.cr.get(), plot, w, h, best);
    if (pass == 1 || d.legend_w <= 0) return {std::move(c), std::move(d)};
    std::size_t least = hidden_by_legend(d, kTopRight);
    for (Corner k : {kBottomRight, kTopLeft, kBottomLeft}) {
      if (const std::size_t n = hidden_by_legend(d, k); n < least) {
        least = n;
        best = k;
      }
    }
    if (best == kTopRight) return {std::move(c), std::move(d)};
  }
}

// ---- figure sheets ---------------------------------------------------------------------------

std::vector<std::string> split_words(const std::string& s) {
  std::vector<std::string> words;
  std::string cur;
  for (char c : s) {
    if (c == ' ') {
      if (!cur.empty()) words.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) words.push_back(cur);
  return words;
}

std::string join_words(const std::vector<std::string>& w, std::size_t b, std::size_t e) {
  std::string s;
  for (std::size_t i = b; i < e; ++i) s += (i > b ? " " : "") + w[i];
  return s;
}

/// Drops UTF-8 code points from the end and adds an ellipsis until the text fits.
std::string ellipsize(const Text& text, std::string s, double max_w) {
  if (text.width(s) <= max_w) return s;
  while (!s.empty()) {
    std::size_t n = s.size() - 1;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xc0u) == 0x80u) --n;
    s.resize(n);
    if (text.width(s + "\u2026") <= max_w) break;
  }
  return s + "\u2026";
}

struct Caption {
  std::vector<std::string> lines;
  double size = 12;
};

/// One line if it fits, else two lines split at the space that balances them, shrinking the
/// font a little if needed, and cutting with an ellipsis as the last resort.
Caption wrap_caption(cairo_t* cr, const std::string& raw, double max_w, double font) {
  Caption c;
  c.size = font;
  const std::vector<std::string> words = split_words(sanitize_text(raw));
  if (words.empty()) return c;
  for (double size = font; size >= 0.75 * font - 1e-9; size -= 0.05 * font) {
    const Text text(cr, size);
    const std::string all = join_words(words, 0, words.size());
    if (text.width(all) <= max_w) {
      c.lines = {all};
      c.size = size;
      return c;
    }
    double best = std::numeric_limits<double>::infinity();
    std::vector<std::string> best_lines;
    for (std::size_t k = 1; k < words.size(); ++k) {
      const std::string a = join_words(words, 0, k), b = join_words(words, k, words.size());
      const double wa = text.width(a), wb = text.width(b);
      if (wa <= max_w && wb <= max_w && std::max(wa, wb) < best) {
        best = std::max(wa, wb);
        best_lines = {a, b};
      }
    }
    if (!best_lines.empty()) {
      c.lines = best_lines;
      c.size = size;
      return c;
    }
  }
  // Nothing fits at 75%: two balanced lines (or one), each cut to the width.
  c.size = 0.75 * font;
  const Text text(cr, c.size);
  if (words.size() == 1) {
    c.lines = {ellipsize(text, words[0], max_w)};
    return c;
  }
  const std::size_t k = (words.size() + 1) / 2;
  c.lines = {ellipsize(text, join_words(words, 0, k), max_w), ellipsize(text, join_words(words, k, words.size()), max_w)};
  return c;
}

// ---- overlays --------------------------------------------------------------------------------

void add_polyline(cairo_t* cr, const std::vector<Vec2>& line, bool closed) {
  bool open = false;
  std::size_t in_run = 0, runs = 0;
  for (const Vec2& p : line) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      open = false;
      continue;
    }
    const double x = clamp_coord(p.x), y = clamp_coord(p.y);
    if (!open) {
      cairo_move_to(cr, x, y);
      cairo_line_to(cr, x, y);  // a lone point still gets a round dot
      open = true;
      in_run = 1;
      ++runs;
    } else {
      cairo_line_to(cr, x, y);
      ++in_run;
    }
  }
  // Closing only makes sense for an unbroken line.
  if (closed && runs == 1 && in_run > 2) cairo_close_path(cr);
}


}  // namespace

// ---- public API ------------------------------------------------------------------------------

double PlotArea::x_to_pixel(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }

double PlotArea::y_to_pixel(double y) const {
  if (log_y) {
    const double lo = std::log10(y_min), hi = std::log10(y_max);
    return bottom - (std::log10(y) - lo) / (hi - lo) * (bottom - top);
  }
  return bottom - (y - y_min) / (y_max - y_min) * (bottom - top);
}

PlotArea plot_area(const Plot& plot, int width, int height) { return chart_canvas(plot, width, height).second.area; }

Image render_plot(const Plot& plot, int width, int height) {
  const auto [canvas, drawn] = chart_canvas(plot, width, height);
  return surface_to_rgb(canvas.surface.get(), canvas.width, canvas.height);
}

Image compose_figure(const std::vector<FigurePanel>& panels, int columns, int cell_width, const std::string& title) {
  const int n = static_cast<int>(std::min<std::size_t>(panels.size(), 1u << 20));
  const int cols = std::clamp(columns, 1, std::max(1, std::min(n, 1024)));
  int cell = std::clamp(cell_width, 16, 4096);
  const int margin_of_cell = std::max(6, static_cast<int>(std::lround(cell / 16.0)));
  if (cols * cell + (cols + 1) * margin_of_cell > kMaxSide) cell = std::max(16, (kMaxSide - 6 * (cols + 1)) / cols - 1);
  const int m = std::max(6, static_cast<int>(std::lround(cell / 16.0)));
  const int W = cols * cell + (cols + 1) * m;
  const double font = std::clamp(cell / 18.0, 10.0, 16.0);

  Canvas measure = make_canvas(1, 1);
  cairo_t* mcr = measure.cr.get();
  const Text base(mcr, font);
  const double line_h = std::ceil(1.15 * base.line_height());
  const std::string title_text = sanitize_text(title);
  const double title_size = fitting_size(mcr, title_text, 1.3 * font, W - 2.0 * m, 0.6 * font);
  const int title_h = title_text.empty() ? 0 : static_cast<int>(std::ceil(1.15 * Text(mcr, title_size).line_height()));

  // Panel sizes and captions.
  struct Cell {
    int w = 0, h = 0;
    Caption caption;
  };
  std::vector<Cell> cells(static_cast<std::size_t>(n));
  std::size_t max_lines = 0;
  for (int i = 0; i < n; ++i) {
    const Image& img = panels[static_cast<std::size_t>(i)].image;
    Cell& c = cells[static_cast<std::size_t>(i)];
    if (!img.empty() && img.channels() > 0) {
      const double aspect = static_cast<double>(img.height()) / img.width();
      c.w = cell;
      c.h = std::max(1, static_cast<int>(std::lround(cell * aspect)));
      if (c.h > 4 * cell) {
        c.h = 4 * cell;
        c.w = std::max(1, static_cast<int>(std::lround(4.0 * cell / aspect)));
      }
    }
    c.caption = wrap_caption(mcr, panels[static_cast<std::size_t>(i)].caption, cell, font);
    max_lines = std::max(max_lines, c.caption.lines.size());
  }
  const int caption_gap = static_cast<int>(std::lround(0.4 * font));
  const int caption_band = max_lines == 0 ? 0 : caption_gap + static_cast<int>(line_h * static_cast<double>(max_lines));
  const int rows = (n + cols - 1) / cols;
  std::vector<int> band(static_cast<std::size_t>(rows), 0);
  for (int i = 0; i < n; ++i) {
    int& b = band[static_cast<std::size_t>(i / cols)];
    b = std::max(b, cells[static_cast<std::size_t>(i)].h);
  }
  long H = m + (title_h > 0 ? title_h + m : 0) + m;
  for (int r = 0; r < rows; ++r) H += band[static_cast<std::size_t>(r)] + caption_band + (r > 0 ? m : 0);
  if (n == 0) H = std::max<long>(H, 2 * m);
  H = std::min<long>(H, std::numeric_limits<int>::max() / 4 / std::max(1, W));

  Image out = Image::rgb(W, static_cast<int>(H), 1.0f);
  if (title_h > 0) {
    Canvas t = make_canvas(W, title_h);
    paint_white(t.cr.get());
    cairo_set_source_rgb(t.cr.get(), 0, 0, 0);
    const Text tt(t.cr.get(), title_size);
    tt.draw_centred(title_text, 0.5 * W, 0.5 * (title_h - tt.line_height()));
    blit(t.surface.get(), out, 0, m);
  }
  int y = m + (title_h > 0 ? title_h + m : 0);
  for (int r = 0; r < rows; ++r) {
    const int b = band[static_cast<std::size_t>(r)];
    for (int k = 0; k < cols; ++k) {
      const int i = r * cols + k;
      if (i >= n) break;
      const Cell& c = cells[static_cast<std::size_t>(i)];
      const int x = m + k * (cell + m);
      const Image& img = panels[static_cast<std::size_t>(i)].image;
      if (c.w > 0 && c.h > 0) {
        Surface src = image_to_surface(img);
        Canvas p = make_canvas(c.w, c.h);
        cairo_t* pcr = p.cr.get();
        paint_white(pcr);
        cairo_scale(pcr, static_cast<double>(c.w) / img.width(), static_cast<double>(c.h) / img.height());
        cairo_set_source_surface(pcr, src.get(), 0, 0);
        cairo_pattern_t* pattern = cairo_get_source(pcr);  // owned by the context
        cairo_pattern_set_filter(pattern, CAIRO_FILTER_GOOD);
        cairo_pattern_set_extend(pattern, CAIRO_EXTEND_PAD);
        cairo_paint(pcr);
        // Bottom-aligned: every caption sits right under its picture, all captions of a row on one line.
        blit(p.surface.get(), out, x + (cell - c.w) / 2, y + (b - c.h));
      }
      if (!c.caption.lines.empty()) {
        Canvas t = make_canvas(cell, caption_band);
        paint_white(t.cr.get());
        cairo_set_source_rgb(t.cr.get(), 0, 0, 0);
        const Text ct(t.cr.get(), c.caption.size);
        for (std::size_t l = 0; l < c.caption.lines.size(); ++l) {
          ct.draw_centred(c.caption.lines[l], 0.5 * cell,
                          caption_gap + line_h * static_cast<double>(l) + 0.5 * (line_h - ct.line_height()));
        }
        blit(t.surface.get(), out, x, y + b);
      }
    }
    y += b + caption_band + m;
  }
  return out;
}

Image overlay_polylines(const Image& background, const std::vector<std::vector<Vec2>>& lines, PlotColour colour,
                        double line_width, const std::vector<bool>& closed) {
  const int w = background.width(), h = background.height();
  Image out = Image::rgb(w, h);
  if (background.empty() || background.channels() == 0) return out;
  for (int c = 0; c < 3; ++c) {
    const float* src = background.plane(source_channel(background, c));
    std::copy(src, src + background.pixel_count(), out.plane(c));
  }
  const double lw = std::isfinite(line_width) && line_width > 0 ? std::min(line_width, 1e4) : 1.0;
  // Bounding box of the strokes, to skip tiles they cannot touch.
  Extent bx, by;
  for (const auto& line : lines) {
    for (const Vec2& p : line) {
      if (std::isfinite(p.x) && std::isfinite(p.y)) {
        bx.add(clamp_coord(p.x));
        by.add(clamp_coord(p.y));
      }
    }
  }
  if (!bx.valid()) return out;
  const float col[3] = {static_cast<float>(clamp01(colour.r)), static_cast<float>(clamp01(colour.g)),
                        static_cast<float>(clamp01(colour.b))};
  constexpr int kTile = 2048;
  for (int ty = 0; ty < h; ty += kTile) {
    for (int tx = 0; tx < w; tx += kTile) {
      const int tw = std::min(kTile, w - tx), th = std::min(kTile, h - ty);
      if (bx.hi + lw < tx || bx.lo - lw > tx + tw || by.hi + lw < ty || by.lo - lw > ty + th) continue;
      // Coverage only (A8), composited in float below so untouched pixels stay exact.
      Canvas t = make_canvas(tw, th, CAIRO_FORMAT_A8);
      if (!t.ok()) continue;
      cairo_t* cr = t.cr.get();
      cairo_translate(cr, -tx, -ty);
      cairo_set_source_rgba(cr, 0, 0, 0, 1);
      cairo_set_line_width(cr, lw);
      cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_set_antialias(cr, CAIRO_ANTIALIAS_GOOD);
      for (std::size_t i = 0; i < lines.size(); ++i) {
        add_polyline(cr, lines[i], i < closed.size() && closed[i]);
      }
      cairo_stroke(cr);
      cairo_surface_flush(t.surface.get());
      const unsigned char* data = cairo_image_surface_get_data(t.surface.get());
      if (data == nullptr) continue;
      const int stride = cairo_image_surface_get_stride(t.surface.get());
      for (int y = 0; y < th; ++y) {
        const unsigned char* row = data + static_cast<std::size_t>(y) * static_cast<std::size_t>(stride);
        for (int x = 0; x < tw; ++x) {
          if (row[x] == 0) continue;
          const float a = static_cast<float>(row[x]) / 255.0f;
          for (int c = 0; c < 3; ++c) {
            float& v = out.at(tx + x, ty + y, c);
            v = v * (1.0f - a) + col[c] * a;
          }
        }
      }
    }
  }
  return out;
}

}  // namespace inkmat
