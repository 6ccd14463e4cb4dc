// `inkmat tone IMAGE`: the tone of any image drawn alone — stipples or lines, no gloss, no
// texture, no contour — through the same engine and the same output side as `inkmat render`
// (commands.h, draw_commands.cpp).
//
// The tone drawn is the lightness the image shows on a screen, 0 black (dense ink) .. 1 white
// (no ink):
//  * PNG and JPEG hold sRGB-encoded values. A colour pixel is decoded to linear RGB, its
//    Rec. 709 luminance Y = 0.2126 R + 0.7152 G + 0.0722 B taken there, and Y encoded back to
//    sRGB; a gray pixel's value is its tone as it is.
//  * OpenEXR and Radiance .hdr hold linear light: the luminance (or the gray value) is clamped
//    to [0, 1] and sRGB-encoded, so linear 0.214 reads mid-grey (sRGB 0.5), as in a PNG. NaN
//    is white.
// --width-px resamples the tone (not the linear light: the ink per area stays that of the
// full image), the height keeping the aspect ratio: an area average (box filter) to shrink,
// linear interpolation to enlarge.
#include "commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <inkmat/core/error.h>
#include <inkmat/core/image.h>
#include <inkmat/core/image_io.h>
#include <inkmat/core/json_reader.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/vec.h>
#include <inkmat/ink/engine.h>
#include <inkmat/reports/hatch_quality.h>

namespace inkmat_cli {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int kMinWidthPx = 16, kMaxWidthPx = 8192;  // --width-px, like render's --resolution

/// PNG and JPEG store display (sRGB-encoded) values; EXR and .hdr store linear light. Told by
/// the file's signature, as read_image tells the format.
bool display_encoded(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[4] = {0, 0, 0, 0};
  in.read(reinterpret_cast<char*>(b), sizeof b);
  const bool png = b[0] == 0x89 && b[1] == 'P' && b[2] == 'N' && b[3] == 'G';
  const bool jpeg = b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff;
  return png || jpeg;
}

/// Linear luminance (clamped to [0, 1]; NaN: white) as a display value.
float encode_display(float linear) {
  const double y = std::isnan(linear) ? 1.0 : std::clamp(static_cast<double>(linear), 0.0, 1.0);
  return static_cast<float>(inkmat::linear_to_srgb(y));
}

int channel_index(const inkmat::Image& image, const char* name) {
  const std::vector<std::string>& names = image.channel_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

/// The displayed lightness of every pixel (see the top of this file), one channel "Y".
inkmat::Image display_tone(const inkmat::Image& image, bool encoded, const std::string& path) {
  const int r = channel_index(image, "R"), g = channel_index(image, "G"), b = channel_index(image, "B");
  const bool colour = r >= 0 && g >= 0 && b >= 0;
  const int gray = image.channels() == 1 ? 0 : channel_index(image, "Y");
  if (!colour && gray < 0) {
    std::string names;
    for (const std::string& n : image.channel_names()) names += (names.empty() ? "" : ", ") + n;
    throw inkmat::InputError(path, "", "expected a gray (Y) or colour (R, G, B) image, got the channels " + names);
  }
  inkmat::Image tone = inkmat::Image::gray(image.width(), image.height());
  const auto linear = [encoded](float v) {
    return encoded ? inkmat::srgb_to_linear(std::clamp(static_cast<double>(v), 0.0, 1.0)) : static_cast<double>(v);
  };
  inkmat::parallel_for_rows(image.height(), 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < image.width(); ++x) {
        float& t = tone.at(x, y);
        if (!colour) {
          const float v = image.at(x, y, gray);
          t = encoded ? std::clamp(v, 0.0f, 1.0f) : encode_display(v);
          continue;
        }
        // Rec. 709 luminance of linear RGB, rounded to float before encoding: a colour pixel
        // and a linear gray pixel holding its luminance give the same tone, bit for bit.
        const inkmat::Vec3 rgb{linear(image.at(x, y, r)), linear(image.at(x, y, g)), linear(image.at(x, y, b))};
        const float lum = static_cast<float>(inkmat::luminance(rgb));
        t = encode_display(lum);
      }
  });
  return tone;
}

/// The source pixels each output pixel of a resampling of `from` pixels to `to` averages, and
/// their weights (summing to 1). Shrinking: an area average — output i covers
/// [i, i + 1) x from / to and each source pixel weighs its overlap (a box filter). Enlarging:
/// linear interpolation between the two nearest pixel centres (edges held), as OpenCV's
/// INTER_AREA does, so an enlarged image is smooth, not blocky.
struct Taps {
  std::vector<int> first;           // first source pixel of output i
  std::vector<std::size_t> offset;  // its weights: weights[offset[i] .. offset[i + 1])
  std::vector<double> weights;
};

Taps resample_taps(int from, int to) {
  Taps t;
  const double scale = static_cast<double>(from) / to;
  t.offset.push_back(0);
  for (int i = 0; i < to; ++i) {
    if (to > from) {
      const double s = std::clamp((i + 0.5) * scale - 0.5, 0.0, from - 1.0);
      const int j = std::min(from - 2, static_cast<int>(std::floor(s)));
      if (j < 0) {  // one source pixel
        t.first.push_back(0);
        t.weights.push_back(1.0);
      } else {
        t.first.push_back(j);
        t.weights.push_back(j + 1.0 - s);
        t.weights.push_back(s - j);
      }
    } else {
      const double lo = i * scale, hi = std::min(static_cast<double>(from), (i + 1) * scale);
      const int j0 = std::min(from - 1, static_cast<int>(std::floor(lo)));
      t.first.push_back(j0);
      double sum = 0;
      for (int j = j0; j < from && j < hi; ++j) {
        const double w = std::min(hi, j + 1.0) - std::max(lo, static_cast<double>(j));
        t.weights.push_back(w);
        sum += w;
      }
      for (std::size_t k = t.offset.back(); k < t.weights.size(); ++k) t.weights[k] /= sum;
    }
    t.offset.push_back(t.weights.size());
  }
  return t;
}

/// One channel resampled to width x height (resample_taps), rows first, then columns.
inkmat::Image resample(const inkmat::Image& src, int width, int height) {
  const Taps tx = resample_taps(src.width(), width), ty = resample_taps(src.height(), height);
  inkmat::Image rows = inkmat::Image::gray(width, src.height());
  inkmat::parallel_for_rows(src.height(), 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (std::size_t x = 0; x < static_cast<std::size_t>(width); ++x) {
        double v = 0;
        for (std::size_t k = tx.offset[x]; k < tx.offset[x + 1]; ++k)
          v += tx.weights[k] * static_cast<double>(src.at(tx.first[x] + static_cast<int>(k - tx.offset[x]), y));
        rows.at(static_cast<int>(x), y) = static_cast<float>(v);
      }
  });
  inkmat::Image out = inkmat::Image::gray(width, height);
  inkmat::parallel_for_rows(height, 16, [&](int y0, int y1, int) {
    std::vector<double> acc(static_cast<std::size_t>(width));
    for (int y = y0; y < y1; ++y) {
      std::fill(acc.begin(), acc.end(), 0.0);
      const std::size_t begin = ty.offset[static_cast<std::size_t>(y)], end = ty.offset[static_cast<std::size_t>(y) + 1];
      for (std::size_t k = begin; k < end; ++k) {
        const int sy = ty.first[static_cast<std::size_t>(y)] + static_cast<int>(k - begin);
        for (int x = 0; x < width; ++x) acc[static_cast<std::size_t>(x)] += ty.weights[k] * static_cast<double>(rows.at(x, sy));
      }
      for (int x = 0; x < width; ++x) out.at(x, y) = static_cast<float>(acc[static_cast<std::size_t>(x)]);
    }
  });
  return out;
}

/// The style as draw_tone_image draws with it (tone marks only), so that the settings file
/// records what was drawn.
inkmat::InkStyle tone_only(inkmat::InkStyle s) {
  s.texture = false;
  s.gloss = inkmat::InkStyle::GlossMethod::none;
  s.demarcation = inkmat::InkStyle::Demarcation::never;
  s.contour = false;
  return s;
}

}  // namespace

void add_tone_args(CLI::App& cmd, ToneArgs& a) {
  cmd.add_option("image", a.image, "the image: PNG, JPEG (sRGB), OpenEXR or Radiance .hdr (linear); colour is taken as luminance")
      ->required();
  add_draw_args(cmd, a.draw, /*with_resolution=*/false, /*with_debug_dir=*/false);
  cmd.add_option("--width-px", a.width_px,
                 "resample the image to this width in pixels first (area average to shrink, linear to enlarge; the "
                 "height keeps the aspect ratio)")
      ->check(CLI::Range(kMinWidthPx, kMaxWidthPx));
  cmd.add_flag("--quality", a.quality,
               "measure the drawing against the image's tone, as docs/BENCHMARKS.md reports it: coverage blurred at "
               "2.5 pens (MAE, 95th percentile), ink ratio, and for lines the staircase energy, the worst line-end band "
               "and the blob share; printed and recorded in the settings file");
  cmd.get_option("--settings")
      ->description("a JSON file whose `style` (and `width_px`) are used: the .settings.json written beside an earlier "
                    "drawing, or a scene");
  cmd.footer(
      "The tone drawn is the lightness the image shows on screen, 0 black (dense ink) to 1 white (no ink). PNG and "
      "JPEG values are sRGB-encoded: a colour pixel is decoded to linear RGB, its Rec. 709 luminance (0.2126 R + "
      "0.7152 G + 0.0722 B) taken and encoded back to sRGB; a gray pixel is its tone as it is. EXR and .hdr hold "
      "linear light: the luminance is clamped to [0, 1] and sRGB-encoded, so linear 0.214 reads mid-grey (sRGB 0.5), as in "
      "a PNG. The drawing has the image's pixels (or --width-px); the page is style.page (150 mm wide with a 0.5 mm pen "
      "by default). Enlarge an image narrower than about 300 px with --width-px: where the pen is narrower than a "
      "pixel, stipples line up on the pixel grid. Beside the SVG comes NAME.settings.json (source image, its size, width_px, the effective style); "
      "--settings with it makes the same drawing again.");
}

int run_tone(const ToneArgs& args) {
  const DrawArgs& a = args.draw;
  check_outputs(a);
  const auto t0 = Clock::now();
  const std::optional<inkmat::DrawSettings> settings = read_settings(a);
  const inkmat::InkStyle style =
      tone_only(effective_style(nlohmann::json::object(), "", 1, a, settings ? &*settings : nullptr));
  const int width_px = args.width_px != 0 ? args.width_px : settings && settings->width_px ? *settings->width_px : 0;
  inkmat::StageTimings timings;
  auto t = t0;
  const auto lap = [&](const std::string& name) {
    const auto now = Clock::now();
    timings.emplace_back(name, std::chrono::duration<double>(now - t).count());
    t = now;
  };

  const inkmat::Image source = inkmat::read_image(args.image);
  lap("image: read");
  const bool encoded = display_encoded(args.image);
  inkmat::Image tone = display_tone(source, encoded, args.image);
  lap("image: tone (display lightness)");
  if (width_px != 0 && width_px != tone.width()) {
    const int height = std::max(1, static_cast<int>(std::lround(static_cast<double>(width_px) * tone.height() / tone.width())));
    tone = resample(tone, width_px, height);
    lap("image: resample");
  }

  inkmat::JobEstimate job;
  inkmat::add_drawing_estimate(job, tone.width(), tone.height(), style);
  enforce_job(job, tone.width(), tone.height(), style, a, args.image);
  inkmat::InkStats stats;
  inkmat::Drawing d = inkmat::draw_tone_image(tone, style, &stats);
  const inkmat::PlotReport engine_order = inkmat::reorder_for_plotting(d, style.page, style.plotter);
  nlohmann::json record;
  record["command"] = "tone";
  record["source"] = fs::absolute(args.image).string();
  record["source_size"] = {source.width(), source.height()};
  record["width_px"] = width_px != 0 ? nlohmann::json(width_px) : nlohmann::json(nullptr);
  record["tone"] = encoded ? "sRGB values; colour: Rec. 709 luminance of the decoded RGB, re-encoded"
                                               : "linear values: Rec. 709 luminance, clamped to [0, 1], sRGB-encoded";
  if (args.quality) {
    // The tone layer with the real pen against 1 - tone (stipples as one-point lines: discs).
    std::vector<inkmat::Polyline> marks;
    for (const inkmat::DrawingLayer& l : d.layers) {
      if (l.id != "tone") continue;
      for (const inkmat::Polyline& st : l.strokes) marks.push_back({st.points, st.closed});
      for (const inkmat::Vec2& p : l.dots) marks.push_back({{p}, false});
    }
    inkmat::Image target = tone;
    for (float& v : target.data()) v = 1 - v;
    const inkmat::HatchToneQuality q = inkmat::measure_hatch_tone(marks, target, inkmat::Image(), stats.pen_width_px);
    nlohmann::json j = {{"blur_pens", 2.5}, {"mae", q.mae}, {"p95", q.p95}, {"ink_ratio", q.ink_ratio}};
    if (style.marks == inkmat::InkStyle::Marks::hatch)
      j.update({{"staircase_energy_ratio", q.staircase_energy_ratio}, {"worst_end_band_ratio", q.worst_end_band_ratio},
                {"blob_fraction", q.blob_fraction}});
    record["quality"] = j;
    std::printf("quality: %s\n", j.dump().c_str());
    lap("quality");
  }
  const WrittenDrawing written = write_drawing_files(d, style, stats, engine_order, a, std::move(record), timings);
  report_drawing(stats, style, a, written, /*tone_only=*/true);
  print_timings(a, timings);
  return 0;
}

}  // namespace inkmat_cli
