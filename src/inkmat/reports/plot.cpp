// Charts, figure sheets and polyline overlays drawn with cairo (see plot.h).
//
// Everything is drawn into cairo ARGB32 image surfaces (native-endian 0xAARRGGBB words,
// premultiplied alpha) and converted to inkmat's planar float Image at the end. Text uses
// cairo's "toy" API with DejaVu Sans; every string goes through sanitize_text first because an
// invalid UTF-8 string would put the cairo context into a sticky error state (blank output).
#include <inkmat/reports/plot.h>

#include <cairo.h>

#include <inkmat/output/cairo_ptr.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <utility>
#include <vector>

// Sanitizer builds: fontconfig (behind cairo's toy font API) keeps a few hundred bytes of its
// configuration and resolved patterns for the life of the process where LeakSanitizer cannot
// see them, and reports them at exit from every program that drew text (the CLI included,
// whose exit code LSan would then change). They are allocated once, not per call.
#if defined(__SANITIZE_ADDRESS__)
#define INKMAT_PLOT_LSAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define INKMAT_PLOT_LSAN_HOOK 1
#endif
#endif
#ifdef INKMAT_PLOT_LSAN_HOOK
extern "C" __attribute__((visibility("default"), used)) const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n";
}
#endif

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

enum class HAlign { left, centre, right };
enum class VAlign { top, middle, baseline, bottom };  // middle: centre of the digits' height

/// Text measurement and drawing at one font size on one context.
class Text {
 public:
  Text(cairo_t* cr, double size) : cr_(cr), size_(size) {
    cairo_set_font_size(cr_, size_);
    cairo_font_extents_t fe;
    cairo_font_extents(cr_, &fe);
    ascent_ = fe.ascent;
    descent_ = fe.descent;
    cairo_text_extents_t te;
    cairo_text_extents(cr_, "0", &te);
    digit_height_ = te.height > 0 ? te.height : 0.73 * size_;
  }
  double size() const { return size_; }
  double ascent() const { return ascent_; }
  double descent() const { return descent_; }
  double line_height() const { return ascent_ + descent_; }
  double digit_height() const { return digit_height_; }

  /// Advance width of a sanitized string.
  double width(const std::string& s) const {
    if (s.empty()) return 0;
    use();
    cairo_text_extents_t te;
    cairo_text_extents(cr_, s.c_str(), &te);
    return te.x_advance;
  }
  /// The baseline y for drawing with the given vertical alignment at y.
  double baseline(double y, VAlign v) const {
    switch (v) {
      case VAlign::top: return y + ascent_;
      case VAlign::middle: return y + 0.5 * digit_height_;
      case VAlign::baseline: return y;
      case VAlign::bottom: return y - descent_;
    }
    return y;
  }
  /// Left x of a string of width w aligned at x.
  static double left_of(double x, double w, HAlign h) {
    return h == HAlign::left ? x : h == HAlign::centre ? x - 0.5 * w : x - w;
  }
  void draw(const std::string& s, double x, double y, HAlign h, VAlign v) const {
    if (s.empty()) return;
    use();
    cairo_move_to(cr_, left_of(x, width(s), h), baseline(y, v));
    cairo_show_text(cr_, s.c_str());
    cairo_new_path(cr_);
  }

 private:
  void use() const { cairo_set_font_size(cr_, size_); }
  cairo_t* cr_;
  double size_;
  double ascent_ = 0, descent_ = 0, digit_height_ = 0;
};

/// A font size at most `size` at which `s` fits in `max_width` (not below `min_size`).
double fitting_size(cairo_t* cr, const std::string& s, double size, double max_width, double min_size) {
  const double w = Text(cr, size).width(s);
  if (w <= max_width || w <= 0) return size;
  return std::max(min_size, size * max_width / w);
}

// ---- geometry helpers ------------------------------------------------------------------------

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
  bool inside(const Box& o) const { return x0 >= o.x0 && x1 <= o.x1 && y0 >= o.y0 && y1 <= o.y1; }
};

double clamp_coord(double v) { return std::clamp(v, -kMaxCoord, kMaxCoord); }

void set_colour(cairo_t* cr, const PlotColour& c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, clamp01(c.r), clamp01(c.g), clamp01(c.b), alpha);
}

void set_dash(cairo_t* cr, bool dashed, double line_width) {
  if (dashed) {
    const double dashes[2] = {3.7 * line_width, 1.6 * line_width};  // matplotlib's "--"
    cairo_set_dash(cr, dashes, 2, 0);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0);
  }
}

void rounded_rectangle(cairo_t* cr, const Box& b, double r) {
  r = std::min({r, 0.5 * (b.x1 - b.x0), 0.5 * (b.y1 - b.y0)});
  if (r <= 0) {
    cairo_rectangle(cr, b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0);
    return;
  }
  const double pi = std::numbers::pi;
  cairo_new_sub_path(cr);
  cairo_arc(cr, b.x1 - r, b.y0 + r, r, -0.5 * pi, 0);
  cairo_arc(cr, b.x1 - r, b.y1 - r, r, 0, 0.5 * pi);
  cairo_arc(cr, b.x0 + r, b.y1 - r, r, 0.5 * pi, pi);
  cairo_arc(cr, b.x0 + r, b.y0 + r, r, pi, 1.5 * pi);
  cairo_close_path(cr);
}

// ---- data and axis ranges --------------------------------------------------------------------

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

/// Runs of consecutive usable data-space vertices of a line, steps or points series (a run ends
/// at a point that cannot be drawn). Steps become their staircase.
std::vector<std::vector<Vec2>> series_runs(const PlotSeries& s, bool log_y) {
  std::vector<std::vector<Vec2>> runs(1);
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (usable(s.x[i]) && usable_y(s.y[i], log_y)) {
      runs.back().push_back({s.x[i], s.y[i]});
    } else if (!runs.back().empty()) {
      runs.emplace_back();
    }
  }
  if (runs.back().empty()) runs.pop_back();
  if (s.style != PlotSeries::Style::steps) return runs;
  std::vector<std::vector<Vec2>> steps;
  for (const auto& run : runs) {
    if (run.size() < 2) continue;
    std::vector<Vec2> st;
    const std::size_t m = run.size();
    for (std::size_t i = 0; i < m; ++i) {
      const double left = i == 0 ? run[0].x - 0.5 * (run[1].x - run[0].x) : 0.5 * (run[i - 1].x + run[i].x);
      const double right = i + 1 == m ? run[i].x + 0.5 * (run[i].x - run[i - 1].x) : 0.5 * (run[i].x + run[i + 1].x);
      st.push_back({left, run[i].y});
      st.push_back({right, run[i].y});
    }
    steps.push_back(std::move(st));
  }
  return steps;
}

/// Width of the bars of a bars series: 80% of the closest spacing of its x values.
double bar_width(const PlotSeries& s, bool log_y) {
  std::vector<double> xs;
  const std::size_t n = std::min(s.x.size(), s.y.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (usable(s.x[i]) && usable_y(s.y[i], log_y)) xs.push_back(s.x[i]);
  }
  std::sort(xs.begin(), xs.end());
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < xs.size(); ++i) {
    const double d = xs[i] - xs[i - 1];
    if (d > 0) gap = std::min(gap, d);
  }
  if (std::isfinite(gap)) return 0.8 * gap;
  if (xs.empty() || xs[0] == 0) return 0.8;
  return 0.08 * std::abs(xs[0]);
}

struct Range {
  double lo = 0, hi = 1;  // in axis space (log10 of the value on a log axis)
};

/// Resolves an axis range in axis space from the data extent (already in axis space) and the
/// explicit limits (values, converted here).
Range resolve_range(Extent e, std::optional<double> lo_set, std::optional<double> hi_set, bool log, bool include_zero,
                    bool sticky_zero) {
  auto to_axis = [log](double v) { return log ? std::log10(v) : v; };
  auto ok = [log](const std::optional<double>& v) { return v && usable(*v) && (!log || *v > 0); };
  if (!ok(lo_set)) lo_set.reset();
  if (!ok(hi_set)) hi_set.reset();

  Range r;
  if (!e.valid()) {
    e.lo = 0;
    e.hi = 1;
    if (include_zero && !log) sticky_zero = true;
  }
  bool zero_lo = false, zero_hi = false;
  if (include_zero && !log) {
    if (e.lo >= 0) { zero_lo = e.lo > 0 || sticky_zero; e.lo = 0; }
    if (e.hi <= 0) { zero_hi = e.hi < 0 || sticky_zero; e.hi = 0; }
  }
  r.lo = e.lo;
  r.hi = e.hi;
  const double span = r.hi - r.lo;
  const double scale = std::max(std::abs(r.lo), std::abs(r.hi));
  if (!(span > 1e-12 * scale) || span <= 0) {
    const double c = 0.5 * (r.lo + r.hi);
    const double d = log ? 0.5 : (c == 0 ? 1.0 : 0.1 * std::abs(c));
    r.lo = c - d;
    r.hi = c + d;
  } else {
    if (!(zero_lo && sticky_zero)) r.lo -= 0.05 * span;
    if (!(zero_hi && sticky_zero)) r.hi += 0.05 * span;
  }
  const double span2 = r.hi - r.lo;
  if (lo_set) r.lo = to_axis(*lo_set);
  if (hi_set) r.hi = to_axis(*hi_set);
  if (r.lo > r.hi) {
    if (lo_set && hi_set) std::swap(r.lo, r.hi);
    else if (lo_set) r.hi = r.lo + span2;
    else r.lo = r.hi - span2;
  }
  if (!(r.hi - r.lo > 1e-12 * std::max(std::abs(r.lo), std::abs(r.hi))) || !std::isfinite(r.hi - r.lo)) {
    const double c = std::isfinite(0.5 * (r.lo + r.hi)) ? 0.5 * (r.lo + r.hi) : 0.0;
    const double d = log ? 0.5 : (c == 0 ? 1.0 : 0.1 * std::abs(c));
    r.lo = c - d;
    r.hi = c + d;
  }
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi) || !(r.hi > r.lo)) r = Range{};
  return r;
}

struct Ranges {
  Range x, y;  // y in log10 space when log
};

Ranges resolve_ranges(const Plot& plot) {
  const bool log = plot.log_y;
  Extent ex;
  for (const PlotSeries& s : plot.series) {
    if (s.style == PlotSeries::Style::bars) {
      const double half = 0.5 * bar_width(s, log);
      const std::size_t n = std::min(s.x.size(), s.y.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (usable(s.x[i]) && usable_y(s.y[i], log)) {
          ex.add(s.x[i] - half);
          ex.add(s.x[i] + half);
        }
      }
    } else {
      for (const auto& run : series_runs(s, log)) {
        for (const Vec2& p : run) ex.add(p.x);
      }
    }
  }
  for (const PlotPoint& p : plot.points) {
    if (usable(p.x) && usable_y(p.y, log)) ex.add(p.x);
  }
  for (const PlotMarker& m : plot.vertical_markers) ex.add(m.value);
  const bool any_bars = std::any_of(plot.series.begin(), plot.series.end(),
                                    [](const PlotSeries& s) { return s.style == PlotSeries::Style::bars; });
  const bool all_bars = !plot.series.empty() && std::all_of(plot.series.begin(), plot.series.end(), [](const PlotSeries& s) {
    return s.style == PlotSeries::Style::bars;
  });
  Ranges r;
  r.x = resolve_range(ex, plot.x_min, plot.x_max, false, false, false);

  // y from what lies inside the x range (so an explicit x range zooms in).
  const double x_lo = r.x.lo, x_hi = r.x.hi, tol = 1e-9 * (x_hi - x_lo);
  auto in_x = [&](double x) { return x >= x_lo - tol && x <= x_hi + tol; };
  Extent ey;
  auto add_y = [&](double y) { ey.add(log ? std::log10(y) : y); };
  for (const PlotSeries& s : plot.series) {
    if (s.style == PlotSeries::Style::bars) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      for (std::size_t i = 0; i < n; ++i) {
        if (usable(s.x[i]) && usable_y(s.y[i], log) && in_x(s.x[i])) add_y(s.y[i]);
      }
    } else {
      for (const auto& run : series_runs(s, log)) {
        for (const Vec2& p : run) {
          if (in_x(p.x)) add_y(p.y);
        }
      }
    }
  }
  for (const PlotPoint& p : plot.points) {
    if (usable(p.x) && usable_y(p.y, log) && in_x(p.x)) add_y(p.y);
  }
  for (const PlotMarker& m : plot.horizontal_markers) {
    if (usable_y(m.value, log)) add_y(m.value);
  }
  // Bars stand on the x axis without a margin below them (matplotlib's sticky edges).
  r.y = resolve_range(ey, plot.y_min, plot.y_max, log, true, any_bars && all_bars);
  return r;
}

// ---- ticks -----------------------------------------------------------------------------------

struct Tick {
  double at = 0;  // axis-space position
  std::string label;
  std::string power;  // drawn as a superscript after the label ("10" and "−3" for 10^-3)
};

constexpr double kPowerScale = 0.7;  // superscript size relative to the label

double tick_width(cairo_t* cr, const Text& text, const Tick& t) {
  double w = text.width(t.label);
  if (!t.power.empty()) w += 0.05 * text.size() + Text(cr, kPowerScale * text.size()).width(t.power);
  return w;
}

void draw_tick_label(cairo_t* cr, const Text& text, const Tick& t, double x, double y, HAlign h, VAlign v) {
  const double w = tick_width(cr, text, t);
  const double left = Text::left_of(x, w, h), baseline = text.baseline(y, v);
  text.draw(t.label, left, baseline, HAlign::left, VAlign::baseline);
  if (t.power.empty()) return;
  const Text small(cr, kPowerScale * text.size());
  small.draw(t.power, left + text.width(t.label) + 0.05 * text.size(), baseline - 0.55 * text.digit_height(), HAlign::left,
             VAlign::baseline);
}

/// The Unicode minus sign in place of a leading hyphen (as matplotlib draws negative numbers).
std::string with_minus(std::string s) {
  if (!s.empty() && s[0] == '-') s = "\u2212" + s.substr(1);
  return s;
}

/// "1.5e+06" -> "1.5e6", "2e-05" -> "2e-5".
std::string tidy_exponent(const std::string& s) {
  const std::size_t e = s.find_first_of("eE");
  if (e == std::string::npos) return s;
  std::string mant = s.substr(0, e), exp = s.substr(e + 1);
  bool neg = false;
  if (!exp.empty() && (exp[0] == '+' || exp[0] == '-')) {
    neg = exp[0] == '-';
    exp = exp.substr(1);
  }
  while (exp.size() > 1 && exp[0] == '0') exp = exp.substr(1);
  return mant + "e" + (neg ? "-" : "") + exp;
}

std::string format_general(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return with_minus(tidy_exponent(buf));
}

/// Ticks at multiples of a 1/2/5 x 10^k step, about `target` of them over [lo, hi].
std::vector<double> nice_values(double lo, double hi, int target, double* step_out) {
  std::vector<double> out;
  const double raw = (hi - lo) / std::max(1, target);
  if (!(raw > 0) || !std::isfinite(raw)) return out;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw * (1 - 1e-9)) {
      step = m * mag;
      break;
    }
  }
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  if (!std::isfinite(first) || !std::isfinite(last) || last - first > 100) return out;
  for (double i = first; i <= last; i += 1) out.push_back(std::abs(i) < 0.5 ? 0.0 : i * step);
  if (step_out) *step_out = step;
  return out;
}

std::vector<Tick> linear_ticks(double lo, double hi, int target) {
  double step = 1;
  const std::vector<double> values = nice_values(lo, hi, target, &step);
  std::vector<Tick> ticks;
  const double max_abs = std::max(std::abs(lo), std::abs(hi));
  const bool sci = max_abs >= 1e6 || max_abs < 1e-3;
  const int step_exp = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  for (double v : values) {
    char buf[64];
    if (v == 0) {
      std::snprintf(buf, sizeof buf, "0");
    } else if (sci) {
      // As few mantissa digits as this value needs: "2e6", "2.5e6", "1e7".
      int digits = 0;
      for (; digits < 6; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*e", digits, v);
        if (std::abs(std::strtod(buf, nullptr) - v) <= 1e-6 * step) break;
      }
      std::snprintf(buf, sizeof buf, "%.*e", digits, v);
    } else {
      std::snprintf(buf, sizeof buf, "%.*f", std::clamp(-step_exp, 0, 10), v);
    }
    ticks.push_back({v, with_minus(tidy_exponent(buf)), ""});
  }
  return ticks;
}


/// Log-axis ticks (positions in log10 space): decades labelled 10^k when at least two fit,
/// else 1/2/5 x 10^k with plain numbers, else linear ticks. `minor` gets 2..9 x 10^k.
std::vector<Tick> log_ticks(double lo, double hi, int target, std::vector<double>* minor) {
  std::vector<Tick> ticks;
  const double first = std::ceil(lo - 1e-9), last = std::floor(hi + 1e-9);
  const double count = last - first + 1;
  if (count >= 2 && count < 700) {
    const int k = std::max(1, static_cast<int>(std::ceil(count / std::max(1, target))));
    for (double d = first; d <= last; d += 1) {
      const int di = static_cast<int>(d);
      if (di % k != 0) continue;
      ticks.push_back({d, "10", with_minus(std::to_string(di))});
    }
    if (k == 1 && minor && count <= 15) {
      for (double d = std::floor(lo); d <= last; d += 1) {
        for (int m = 2; m <= 9; ++m) {
          const double t = d + std::log10(static_cast<double>(m));
          if (t >= lo && t <= hi) minor->push_back(t);
        }
      }
    }
    return ticks;
  }
  if (count >= 2) return ticks;  // absurd ranges: no ticks rather than thousands
  // Less than two decades: 1, 2, 5 x 10^k, or every 1..9 x 10^k, as plain numbers.
  for (const std::vector<double>& mantissas : {std::vector<double>{1, 2, 5}, std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
    ticks.clear();
    for (double d = std::floor(lo); d <= std::ceil(hi); d += 1) {
      for (double m : mantissas) {
        const double t = d + std::log10(m);
        if (t >= lo - 1e-9 && t <= hi + 1e-9) ticks.push_back({t, format_general(m * std::pow(10.0, d)), ""});
      }
    }
    if (ticks.size() >= 3 && static_cast<int>(ticks.size()) <= target + 1) return ticks;
  }
  ticks.clear();
  for (const Tick& t : linear_ticks(std::pow(10.0, lo), std::pow(10.0, hi), target)) {
    if (t.at > 0) ticks.push_back({std::log10(t.at), t.label, ""});
  }
  return ticks;
}

// ---- layout ----------------------------------------------------------------------------------

struct Layout {
  PlotArea area;
  bool text = true;         // false: too small for any text or ticks
  double font = 12;         // tick labels, axis labels, legend
  double title_font = 14;
  double x_label_font = 12, y_label_font = 12;
  double unit = 1;          // line widths of the plot are multiplied by this
  double tick_len = 4, pad = 5, axis_lw = 1;
  std::vector<Tick> x_ticks, y_ticks;
  std::vector<double> y_minor;
};

double snap(double v, double lw) {
  const bool odd = static_cast<long>(std::lround(lw)) % 2 == 1;
  return std::floor(v) + (odd ? 0.5 : 0.0);
}

std::vector<Tick> explicit_x_ticks(const Plot& plot, const Range& r) {
  std::vector<Tick> ticks;
  const double tol = 1e-9 * (r.hi - r.lo);
  for (const auto& [v, label] : plot.x_ticks) {
    if (usable(v) && v >= r.lo - tol && v <= r.hi + tol) ticks.push_back({v, sanitize_text(label), ""});
  }
  return ticks;
}

Layout compute_layout(cairo_t* cr, const Plot& plot, int w, int h) {
  Layout L;
  L.font = std::clamp(h / 40.0, 9.0, 18.0);
  L.unit = L.font / 12.0;
  L.tick_len = 0.35 * L.font;
  L.pad = 0.4 * L.font;
  L.axis_lw = std::max(1.0, std::round(0.8 * L.unit));
  L.title_font = 1.2 * L.font;
  const Ranges ranges = resolve_ranges(plot);
  L.area.x_min = ranges.x.lo;
  L.area.x_max = ranges.x.hi;
  L.area.log_y = plot.log_y;
  L.area.y_min = plot.log_y ? std::pow(10.0, ranges.y.lo) : ranges.y.lo;
  L.area.y_max = plot.log_y ? std::pow(10.0, ranges.y.hi) : ranges.y.hi;

  const Text text(cr, L.font);
  const std::string title = sanitize_text(plot.title), x_label = sanitize_text(plot.x_label),
                    y_label = sanitize_text(plot.y_label);
  L.title_font = fitting_size(cr, title, L.title_font, w - 2 * L.pad, 0.5 * L.font);
  L.x_label_font = fitting_size(cr, x_label, L.font, w - 2 * L.pad, 0.5 * L.font);
  const double top = title.empty() ? std::max(L.pad, 0.5 * text.digit_height() + 2)
                                   : L.pad + Text(cr, L.title_font).line_height() + L.pad;
  const double bottom = L.tick_len + 0.5 * L.pad + text.line_height() +
                        (x_label.empty() ? 0.0 : 0.5 * L.pad + Text(cr, L.x_label_font).line_height()) + 0.5 * L.pad;
  const double area_h = h - top - bottom;
  if (area_h < 2.5 * L.font || w < 6 * L.font) {
    // Too small for text: the data and the box fill the image.
    L.text = false;
    L.area.left = 0.5;
    L.area.top = 0.5;
    L.area.right = std::max(0.5, w - 0.5);
    L.area.bottom = std::max(0.5, h - 0.5);
    return L;
  }
  const int y_target = std::clamp(static_cast<int>(area_h / (2.8 * L.font)), 2, 9);
  L.y_ticks = plot.log_y ? log_ticks(ranges.y.lo, ranges.y.hi, y_target, &L.y_minor)
                         : linear_ticks(ranges.y.lo, ranges.y.hi, y_target);
  double label_w = 0;
  for (const Tick& t : L.y_ticks) label_w = std::max(label_w, tick_width(cr, text, t));
  L.y_label_font = fitting_size(cr, y_label, L.font, area_h, 0.5 * L.font);
  const double left = L.pad + (y_label.empty() ? 0.0 : Text(cr, L.y_label_font).line_height() + 0.5 * L.pad) +
                      label_w + 0.5 * L.pad + L.tick_len;
  double right = L.font;
  const bool explicit_ticks = !plot.x_ticks.empty();
  int x_target = 0;
  for (int attempt = 0; attempt < 8; ++attempt) {
    const double area_w = w - left - right;
    if (area_w < 2 * L.font) break;
    if (attempt == 0) x_target = std::clamp(static_cast<int>(area_w / (6.0 * L.font)), 2, 10);
    L.x_ticks = explicit_ticks ? explicit_x_ticks(plot, ranges.x) : linear_ticks(ranges.x.lo, ranges.x.hi, x_target);
    // The rightmost label must stay inside the image; neighbours must not touch.
    const double scale = area_w / (ranges.x.hi - ranges.x.lo);
    double overflow = 0;
    bool crowded = false;
    double prev_right = -std::numeric_limits<double>::infinity();
    for (const Tick& t : L.x_ticks) {
      const double cx = left + (t.at - ranges.x.lo) * scale, tw = text.width(t.label);
      overflow = std::max(overflow, cx + 0.5 * tw - (w - 2.0));
      if (cx - 0.5 * tw < prev_right + 0.6 * L.font) crowded = true;
      prev_right = cx + 0.5 * tw;
    }
    if (overflow > 0.5) {
      right += overflow;
      continue;
    }
    if (crowded && !explicit_ticks && x_target > 2) {
      --x_target;
      continue;
    }
    break;
  }
  L.area.left = snap(left, L.axis_lw);
  L.area.top = snap(top, L.axis_lw);
  L.area.right = snap(w - right, L.axis_lw);
  L.area.bottom = snap(h - bottom, L.axis_lw);
  if (L.area.right - L.area.left < 2 * L.font || L.area.bottom - L.area.top < 2 * L.font) {
    L.text = false;
    L.x_ticks.clear();
    L.y_ticks.clear();
    L.y_minor.clear();
    L.area.left = 0.5;
    L.area.top = 0.5;
    L.area.right = std::max(0.5, w - 0.5);
    L.area.bottom = std::max(0.5, h - 0.5);
  }
  return L;
}

// ---- drawing the plot ------------------------------------------------------------------------

/// Pixel positions; y is in axis space (log10 of the value on a log axis).
struct Mapper {
  const PlotArea& a;
  double y_lo, y_hi;  // axis-space y range
  double px(double x) const { return clamp_coord(a.x_to_pixel(x)); }
  double py(double t) const { return clamp_coord(a.bottom - (t - y_lo) / (y_hi - y_lo) * (a.bottom - a.top)); }
};

/// Sample pixel positions of what a series covers (for placing the legend where it hides least).
void occupancy(const Mapper& m, const std::vector<std::vector<Vec2>>& runs, std::vector<Vec2>& out) {
  for (const auto& run : runs) {
    for (std::size_t i = 0; i < run.size(); ++i) {
      const Vec2 p{m.px(run[i].x), m.py(run[i].y)};
      out.push_back(p);
      if (i + 1 == run.size()) break;
      const Vec2 q{m.px(run[i + 1].x), m.py(run[i + 1].y)};
      const double len = length(q - p);
      const int steps = static_cast<int>(std::min(2000.0, len / 3.0));
      for (int k = 1; k < steps; ++k) out.push_back(p + (q - p) * (static_cast<double>(k) / steps));
    }
  }
}

struct Label {
  std::string text;
  double size = 12;  // font size
  double x = 0, baseline = 0;  // left x and baseline
  Box box;
  PlotColour colour;
};

void draw_halo_label(cairo_t* cr, const Label& l) {
  const Text text(cr, l.size);
  cairo_save(cr);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
  cairo_rectangle(cr, l.box.x0, l.box.y0, l.box.x1 - l.box.x0, l.box.y1 - l.box.y0);
  cairo_fill(cr);
  set_colour(cr, l.colour);
  text.draw(l.text, l.x, l.baseline, HAlign::left, VAlign::baseline);
  cairo_restore(cr);
}

/// A label box for text whose left edge is x and whose top is y.
Label make_label(const Text& text, const std::string& s, double x, double y, const PlotColour& colour) {
  Label l;
  l.text = s;
  l.size = text.size();
  l.x = x;
  l.baseline = y + text.ascent();
  const double w = text.width(s), m = 0.15 * text.size();
  l.box = {x - m, y, x + w + m, y + text.line_height()};
  l.colour = colour;
  return l;
}

bool collides(const Box& b, const std::vector<Label>& placed) {
  return std::any_of(placed.begin(), placed.end(), [&](const Label& l) { return l.box.overlaps(b); });
}

void draw_plot(cairo_t* cr, const Plot& plot, const Layout& L, int w) {
  const PlotArea& a = L.area;
  const bool log = plot.log_y;
  const double ymin_axis = log ? std::log10(a.y_min) : a.y_min, ymax_axis = log ? std::log10(a.y_max) : a.y_max;
  const Mapper m{a, ymin_axis, ymax_axis};
  auto ax = [log](double y) { return log ? std::log10(y) : y; };
  const Box area_box{a.left, a.top, a.right, a.bottom};
  std::vector<Vec2> occupied;

  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);

  // Data, clipped to the area.
  cairo_save(cr);
  cairo_rectangle(cr, a.left, a.top, a.right - a.left, a.bottom - a.top);
  cairo_clip(cr);
  for (int pass = 0; pass < 2; ++pass) {  // bars under the lines and dots
    for (const PlotSeries& s : plot.series) {
      const bool bars = s.style == PlotSeries::Style::bars;
      if (bars != (pass == 0)) continue;
      const double lw = (usable(s.line_width) && s.line_width > 0 ? std::min(s.line_width, 100.0) : 1.5) * L.unit;
      if (bars) {
        const double half = 0.5 * bar_width(s, log);
        const double base = log ? a.bottom + 2 * L.axis_lw : m.py(std::clamp(0.0, ymin_axis, ymax_axis));
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; i < n; ++i) {
          if (!usable(s.x[i]) || !usable_y(s.y[i], log)) continue;
          const double x0 = m.px(s.x[i] - half), x1 = m.px(s.x[i] + half), yt = m.py(ax(s.y[i]));
          cairo_rectangle(cr, x0, std::min(base, yt), std::max(x1 - x0, 1.0), std::abs(base - yt));
          for (double yy = std::min(base, yt); yy <= std::max(base, yt); yy += 4) {
            for (double xx = x0; xx <= x1; xx += 4) occupied.push_back({xx, yy});
          }
        }
        set_colour(cr, s.colour, 0.85);
        cairo_fill(cr);
        continue;
      }
      std::vector<std::vector<Vec2>> runs = series_runs(s, log);
      for (auto& run : runs) {
        for (Vec2& p : run) p.y = ax(p.y);
      }
      occupancy(m, runs, occupied);
      set_colour(cr, s.colour);
      if (s.style == PlotSeries::Style::points) {
        const double r = std::max(1.5, 2.0 * lw);
        for (const auto& run : runs) {
          for (const Vec2& p : run) {
            cairo_new_sub_path(cr);
            cairo_arc(cr, m.px(p.x), m.py(p.y), r, 0, 2 * std::numbers::pi);
          }
        }
        cairo_fill(cr);
        continue;
      }
      for (const auto& run : runs) {
        if (run.size() < 2) continue;
        cairo_move_to(cr, m.px(run[0].x), m.py(run[0].y));
        for (std::size_t i = 1; i < run.size(); ++i) cairo_line_to(cr, m.px(run[i].x), m.py(run[i].y));
      }
      cairo_set_line_width(cr, lw);
      set_dash(cr, s.dashed, lw);
      cairo_stroke(cr);
    }
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  // Marker lines.
  // Snapped to the pixel grid (as matplotlib's Agg does for straight lines): crisp, one colour.
  const double marker_lw = std::max(1.0, std::round(1.2 * L.unit));
  for (const PlotMarker& mk : plot.vertical_markers) {
    if (!usable(mk.value) || mk.value < a.x_min || mk.value > a.x_max) continue;
    const double x = snap(m.px(mk.value), marker_lw);
    cairo_move_to(cr, x, a.top);
    cairo_line_to(cr, x, a.bottom);
    for (double yy = a.top; yy <= a.bottom; yy += 3) occupied.push_back({x, yy});
    set_colour(cr, mk.colour);
    cairo_set_line_width(cr, marker_lw);
    set_dash(cr, mk.dashed, marker_lw);
    cairo_stroke(cr);
  }
  for (const PlotMarker& mk : plot.horizontal_markers) {
    if (!usable_y(mk.value, log) || ax(mk.value) < ymin_axis || ax(mk.value) > ymax_axis) continue;
    const double y = snap(m.py(ax(mk.value)), marker_lw);
    cairo_move_to(cr, a.left, y);
    cairo_line_to(cr, a.right, y);
    for (double xx = a.left; xx <= a.right; xx += 3) occupied.push_back({xx, y});
    set_colour(cr, mk.colour);
    cairo_set_line_width(cr, marker_lw);
    set_dash(cr, mk.dashed, marker_lw);
    cairo_stroke(cr);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

  cairo_restore(cr);  // unclip

  // Marked points: open circles, not clipped (a peak on the edge of the range stays visible).
  const double point_r = 0.4 * L.font;
  for (const PlotPoint& p : plot.points) {
    if (!usable(p.x) || !usable_y(p.y, log)) continue;
    const double x = m.px(p.x), y = m.py(ax(p.y));
    if (!area_box.contains(x, y)) continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, x, y, point_r, 0, 2 * std::numbers::pi);
    set_colour(cr, p.colour);
    cairo_set_line_width(cr, 1.5 * L.unit);
    cairo_stroke(cr);
  }

  // Axes box.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, L.axis_lw);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_MITER);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_SQUARE);
  cairo_rectangle(cr, a.left, a.top, a.right - a.left, a.bottom - a.top);
  cairo_stroke(cr);
  if (!L.text) return;

  // Ticks (outward) and their labels.
  const Text text(cr, L.font);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  auto crisp = [&](double v) { return snap(v, L.axis_lw); };
  for (const Tick& t : L.x_ticks) {
    const double x = crisp(m.px(t.at));
    cairo_move_to(cr, x, a.bottom);
    cairo_line_to(cr, x, a.bottom + L.tick_len);
  }
  for (const Tick& t : L.y_ticks) {
    const double y = crisp(m.py(t.at));
    cairo_move_to(cr, a.left, y);
    cairo_line_to(cr, a.left - L.tick_len, y);
  }
  cairo_stroke(cr);
  for (double t : L.y_minor) {
    const double y = crisp(m.py(t));
    cairo_move_to(cr, a.left, y);
    cairo_line_to(cr, a.left - 0.55 * L.tick_len, y);
  }
  cairo_set_line_width(cr, std::max(1.0, 0.7 * L.axis_lw));
  cairo_stroke(cr);
  for (const Tick& t : L.x_ticks) {
    const double tw = text.width(t.label);
    const double cx = std::clamp(m.px(t.at), 0.5 * tw + 1, std::max(0.5 * tw + 1, w - 0.5 * tw - 1));
    text.draw(t.label, cx, a.bottom + L.tick_len + 0.5 * L.pad, HAlign::centre, VAlign::top);
  }
  for (const Tick& t : L.y_ticks) {
    draw_tick_label(cr, text, t, a.left - L.tick_len - 0.5 * L.pad, m.py(t.at), HAlign::right, VAlign::middle);
  }

  // Axis labels and title.
  const std::string x_label = sanitize_text(plot.x_label), y_label = sanitize_text(plot.y_label),
                    title = sanitize_text(plot.title);
  if (!x_label.empty()) {
    const Text xt(cr, L.x_label_font);
    const double y = a.bottom + L.tick_len + 0.5 * L.pad + text.line_height() + 0.5 * L.pad;
    xt.draw(x_label, 0.5 * (a.left + a.right), y, HAlign::centre, VAlign::top);
  }
  if (!y_label.empty()) {
    const Text yt(cr, L.y_label_font);
    cairo_save(cr);
    cairo_translate(cr, L.pad, 0.5 * (a.top + a.bottom));
    cairo_rotate(cr, -0.5 * std::numbers::pi);
    yt.draw(y_label, 0, 0, HAlign::centre, VAlign::top);
    cairo_restore(cr);
  }
  if (!title.empty()) {
    const Text tt(cr, L.title_font);
    const double tw = tt.width(title);
    const double cx = std::clamp(0.5 * (a.left + a.right), 0.5 * tw + L.pad, std::max(0.5 * tw + L.pad, w - 0.5 * tw - L.pad));
    tt.draw(title, cx, a.top - L.pad, HAlign::centre, VAlign::bottom);
  }

  // Marker labels: vertical ones at the top beside their line, horizontal ones at the right
  // above their line; staggered so that they do not overlap each other.
  const double inset = 0.4 * L.font;
  const Box inner{a.left + inset, a.top + inset, a.right - inset, a.bottom - inset};
  std::vector<Label> placed;
  for (const PlotMarker& mk : plot.vertical_markers) {
    const std::string s = sanitize_text(mk.label);
    if (s.empty() || !usable(mk.value) || mk.value < a.x_min || mk.value > a.x_max) continue;
    const double x = m.px(mk.value), tw = text.width(s);
    const double gap = 0.3 * L.font;
    // Right of the line, else left of it; a side is worse when the label would cover another
    // marker line or an earlier label. Labels that still collide move down a line.
    auto crosses_other_line = [&](const Box& b) {
      for (const PlotMarker& o : plot.vertical_markers) {
        if (&o == &mk || !usable(o.value) || o.value < a.x_min || o.value > a.x_max) continue;
        const double ox = m.px(o.value);
        if (ox > b.x0 - 1 && ox < b.x1 + 1) return true;
      }
      return false;
    };
    std::optional<Label> chosen;
    int chosen_score = 1 << 30;
    for (int side = 0; side < 2; ++side) {
      double lx = side == 0 ? x + gap : x - gap - tw;
      lx = std::clamp(lx, inner.x0, std::max(inner.x0, inner.x1 - tw));
      const Label l = make_label(text, s, lx, inner.y0, mk.colour);
      const int score = (l.box.x0 < x && l.box.x1 > x ? 4 : 0) + (crosses_other_line(l.box) ? 2 : 0) +
                        (collides(l.box, placed) ? 2 : 0) + side;
      if (score < chosen_score) {
        chosen_score = score;
        chosen = l;
      }
    }
    Label l = *chosen;
    for (int k = 0; k < 12 && collides(l.box, placed); ++k) l = make_label(text, s, l.x, l.box.y1 + 1, mk.colour);
    placed.push_back(l);
  }
  for (const PlotMarker& mk : plot.horizontal_markers) {
    const std::string s = sanitize_text(mk.label);
    if (s.empty() || !usable_y(mk.value, log) || ax(mk.value) < ymin_axis || ax(mk.value) > ymax_axis) continue;
    const double y = m.py(ax(mk.value)), tw = text.width(s);
    const double gap = 0.25 * L.font;
    const double lx = std::max(inner.x0, inner.x1 - tw);
    Label l = make_label(text, s, lx, y - gap - text.line_height(), mk.colour);
    if (l.box.y0 < inner.y0 || collides(l.box, placed)) {
      Label below = make_label(text, s, lx, y + gap, mk.colour);
      if (below.box.y1 <= inner.y1 && !collides(below.box, placed)) l = below;
    }
    for (int k = 0; k < 12 && collides(l.box, placed); ++k) {
      l = make_label(text, s, l.x - (l.box.x1 - l.box.x0) - 0.5 * L.font, l.box.y0, mk.colour);
    }
    placed.push_back(l);
  }
  // Point labels: upper right of the circle, else another corner that fits and collides less.
  const Text small(cr, 0.9 * L.font);
  for (const PlotPoint& p : plot.points) {
    const std::string s = sanitize_text(p.label);
    if (s.empty() || !usable(p.x) || !usable_y(p.y, log)) continue;
    const double x = m.px(p.x), y = m.py(ax(p.y));
    if (!area_box.contains(x, y)) continue;
    const double tw = small.width(s), lh = small.line_height(), d = point_r + 0.15 * L.font;
    const Vec2 corners[4] = {{x + d, y - d - lh}, {x - d - tw, y - d - lh}, {x + d, y + d}, {x - d - tw, y + d}};
    std::optional<Label> best;
    int best_score = 1 << 30;
    for (int k = 0; k < 4; ++k) {
      Label l = make_label(small, s, corners[k].x, corners[k].y, p.colour);
      const int score = (l.box.inside(inner) ? 0 : 100) + (collides(l.box, placed) ? 10 : 0) + k;
      if (score < best_score) {
        best_score = score;
        best = l;
      }
    }
    placed.push_back(*best);
  }
  for (const Label& l : placed) draw_halo_label(cr, l);

  // Legend: in the corner (top right preferred) where it hides the least of the data and labels.
  std::vector<const PlotSeries*> entries;
  for (const PlotSeries& s : plot.series) {
    if (!sanitize_text(s.label).empty()) entries.push_back(&s);
  }
  if (entries.empty()) return;
  const double lpad = 0.5 * L.font, handle = 2.0 * L.font, hgap = 0.6 * L.font, row_h = 1.35 * L.font;
  double max_w = 0;
  for (const PlotSeries* s : entries) max_w = std::max(max_w, text.width(sanitize_text(s->label)));
  const double box_w = lpad + handle + hgap + max_w + lpad;
  const double box_h = 2 * 0.6 * lpad + row_h * static_cast<double>(entries.size());
  const double lin = 0.5 * L.font;
  const Box candidates[4] = {{a.right - lin - box_w, a.top + lin, a.right - lin, a.top + lin + box_h},
                             {a.left + lin, a.top + lin, a.left + lin + box_w, a.top + lin + box_h},
                             {a.right - lin - box_w, a.bottom - lin - box_h, a.right - lin, a.bottom - lin},
                             {a.left + lin, a.bottom - lin - box_h, a.left + lin + box_w, a.bottom - lin}};
  Box lb = candidates[0];
  long best = -1;
  for (const Box& c : candidates) {
    long score = 0;
    for (const Vec2& p : occupied) score += c.contains(p.x, p.y) ? 1 : 0;
    for (const Label& l : placed) score += l.box.overlaps(c) ? 1000 : 0;
    if (best < 0 || score < best) {
      best = score;
      lb = c;
    }
    if (best == 0) break;
  }
  cairo_save(cr);
  rounded_rectangle(cr, lb, 0.25 * L.font);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
  cairo_set_line_width(cr, std::max(1.0, 0.8 * L.unit));
  cairo_stroke(cr);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const PlotSeries& s = *entries[i];
    const double cy = lb.y0 + 0.6 * lpad + row_h * (static_cast<double>(i) + 0.5);
    const double hx = lb.x0 + lpad;
    const double lw = (usable(s.line_width) && s.line_width > 0 ? std::min(s.line_width, 0.5 * row_h) : 1.5) * L.unit;
    set_colour(cr, s.colour, s.style == PlotSeries::Style::bars ? 0.85 : 1.0);
    switch (s.style) {
      case PlotSeries::Style::bars:
        cairo_rectangle(cr, hx, cy - 0.35 * L.font, handle, 0.7 * L.font);
        cairo_fill(cr);
        break;
      case PlotSeries::Style::points:
        cairo_arc(cr, hx + 0.5 * handle, cy, std::max(1.5, 2.0 * lw), 0, 2 * std::numbers::pi);
        cairo_fill(cr);
        break;
      default:
        cairo_move_to(cr, hx, cy);
        cairo_line_to(cr, hx + handle, cy);
        cairo_set_line_width(cr, lw);
        set_dash(cr, s.dashed, lw);
        cairo_stroke(cr);
        cairo_set_dash(cr, nullptr, 0, 0);
        break;
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    text.draw(sanitize_text(s.label), hx + handle + hgap, cy, HAlign::left, VAlign::middle);
  }
  cairo_restore(cr);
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

PlotArea plot_area(const Plot& plot, int width, int height) {
  const int w = std::clamp(width, 1, kMaxSide), h = std::clamp(height, 1, kMaxSide);
  Canvas measure = make_canvas(1, 1);
  return compute_layout(measure.cr.get(), plot, w, h).area;
}

Image render_plot(const Plot& plot, int width, int height) {
  const int w = std::clamp(width, 1, kMaxSide), h = std::clamp(height, 1, kMaxSide);
  Canvas c = make_canvas(w, h);
  if (!c.ok()) return Image::rgb(w, h, 1.0f);
  cairo_t* cr = c.cr.get();
  paint_white(cr);
  draw_plot(cr, plot, compute_layout(cr, plot, w, h), w);
  return surface_to_rgb(c.surface.get(), w, h);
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
    tt.draw(title_text, 0.5 * W, 0.5 * (title_h - tt.line_height()), HAlign::centre, VAlign::top);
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
          ct.draw(c.caption.lines[l], 0.5 * cell, caption_gap + line_h * static_cast<double>(l) + 0.5 * (line_h - ct.line_height()),
                  HAlign::centre, VAlign::top);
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
