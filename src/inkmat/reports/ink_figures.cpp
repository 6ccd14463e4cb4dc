// Pictures of the ink engine's stages (ink_figures.h), drawn with cairo.
#include <inkmat/reports/ink_figures.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>

#include <cairo.h>

#include <inkmat/core/image_io.h>
#include <inkmat/output/cairo_ptr.h>

namespace inkmat {

namespace {


// The paper's Fig. 10b colours.
constexpr PlotColour kHighlightBlue{0.05, 0.12, 0.55};
constexpr PlotColour kToneRed{0.96, 0.55, 0.50};
constexpr PlotColour kRemovedGrey{0.72, 0.72, 0.72};
constexpr PlotColour kInk{0, 0, 0};

float channel(const Image& img, int x, int y, int c) { return img.at(x, y, img.channels() >= 3 ? c : 0); }

std::vector<Polyline> strokes_of(const std::vector<Polyline>& lines) {
  std::vector<Polyline> s;
  for (const Polyline& l : lines) s.push_back({l.points, l.closed});
  return s;
}

/// A light rendition of a gray image (for backgrounds under marks): v -> 0.75 + 0.25 v.
Image faded(const Image& img) {
  Image out = Image::gray(img.width(), img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) out.at(x, y) = 0.75f + 0.25f * std::clamp(img.at(x, y), 0.0f, 1.0f);
  return out;
}

}  // namespace

Image render_marks(int width, int height, const std::vector<MarkGroup>& groups, double pen_px, double scale,
                   const Image* background) {
  const int w = std::max(1, static_cast<int>(std::lround(width * scale)));
  const int h = std::max(1, static_cast<int>(std::lround(height * scale)));
  CairoSurface surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h));
  unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  if (data == nullptr) return Image::rgb(w, h, 1.0f);
  {
    CairoContext cr(cairo_create(surface.get()));
    cairo_set_source_rgb(cr.get(), 1, 1, 1);
    cairo_paint(cr.get());
    if (background && background->width() == width && background->height() == height) {
      cairo_surface_flush(surface.get());
      for (int y = 0; y < h; ++y) {
        const int sy = std::min(height - 1, static_cast<int>(y / scale));
        for (int x = 0; x < w; ++x) {
          const int sx = std::min(width - 1, static_cast<int>(x / scale));
          std::uint32_t p = 0xff000000u;
          for (int c = 0; c < 3; ++c)
            p |= static_cast<std::uint32_t>(std::lround(std::clamp(channel(*background, sx, sy, c), 0.0f, 1.0f) * 255.0f))
                 << (16 - 8 * c);
          std::memcpy(data + static_cast<std::size_t>(y) * stride + 4 * static_cast<std::size_t>(x), &p, sizeof p);
        }
      }
      cairo_surface_mark_dirty(surface.get());
    }
    cairo_scale(cr.get(), scale, scale);
    cairo_set_line_width(cr.get(), pen_px);
    cairo_set_line_cap(cr.get(), CAIRO_LINE_CAP_ROUND);
    cairo_set_line_join(cr.get(), CAIRO_LINE_JOIN_ROUND);
    for (const MarkGroup& g : groups) {
      cairo_set_source_rgb(cr.get(), g.colour.r, g.colour.g, g.colour.b);
      for (const Polyline& s : g.strokes) {
        if (s.points.empty()) continue;
        cairo_move_to(cr.get(), s.points[0].x, s.points[0].y);
        for (std::size_t i = 1; i < s.points.size(); ++i) cairo_line_to(cr.get(), s.points[i].x, s.points[i].y);
        if (s.closed) cairo_close_path(cr.get());
        cairo_stroke(cr.get());
      }
      int in_path = 0;  // 16 dots to a fill, as in drawing_writer.cpp
      for (const Vec2& p : g.dots) {
        cairo_new_sub_path(cr.get());
        cairo_arc(cr.get(), p.x, p.y, 0.5 * pen_px, 0, 2 * kPi);
        if (++in_path == 16) {
          cairo_fill(cr.get());
          in_path = 0;
        }
      }
      cairo_fill(cr.get());
    }
  }
  cairo_surface_flush(surface.get());
  Image out = Image::rgb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint32_t p;
      std::memcpy(&p, data + static_cast<std::size_t>(y) * stride + 4 * static_cast<std::size_t>(x), sizeof p);
      for (int c = 0; c < 3; ++c) out.at(x, y, c) = static_cast<float>((p >> (16 - 8 * c)) & 0xffu) / 255.0f;
    }
  return out;
}

Image render_drawing(const Drawing& d, double pen_px, double scale) {
  MarkGroup all{{}, {}, kInk};
  for (const DrawingLayer& l : d.layers) {
    all.strokes.insert(all.strokes.end(), l.strokes.begin(), l.strokes.end());
    all.dots.insert(all.dots.end(), l.dots.begin(), l.dots.end());
  }
  return render_marks(d.width, d.height, {all}, pen_px, scale);
}

std::vector<std::pair<std::string, Image>> ink_stage_pictures(const Abstraction& a, const InkStages& st, double pen_px) {
  std::vector<std::pair<std::string, Image>> out;
  const int W = a.mask.width(), H = a.mask.height();

  Image target = Image::gray(st.coverage_target.width(), st.coverage_target.height());
  for (int y = 0; y < target.height(); ++y)
    for (int x = 0; x < target.width(); ++x) target.at(x, y) = 1 - st.coverage_target.at(x, y);
  out.emplace_back("1_coverage_target.png", target);

  // One tile of the material, its intensity faded, the prototypes in ink. Small tiles are
  // enlarged so that the lines can be seen.
  {
    const int tw = std::max(1, static_cast<int>(std::lround(st.tile_width_px)));
    const int th = std::max(1, static_cast<int>(std::lround(st.tile_height_px)));
    const double scale = std::max(1.0, 512.0 / std::max(tw, th));
    Image bg;
    if (!a.intensity.empty() && st.tile_width_px > 0) {
      bg = Image::gray(tw, th);
      const Image f = faded(a.intensity);
      for (int y = 0; y < th; ++y)
        for (int x = 0; x < tw; ++x)
          bg.at(x, y) = f.at(std::min(f.width() - 1, x * f.width() / tw), std::min(f.height() - 1, y * f.height() / th));
    }
    out.emplace_back("2_prototype_lines.png",
                     render_marks(tw, th, {{strokes_of(st.prototypes), {}, kInk}}, std::max(1.0, 1.5 / scale), scale,
                                  bg.empty() ? nullptr : &bg));
  }

  Image object_bg = Image::gray(W, H);  // the object in light grey, for orientation
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) object_bg.at(x, y) = a.mask.at(x, y) >= 0.5f ? 0.93f : 1.0f;
  out.emplace_back("3_texture_layer.png", render_marks(W, H, {{strokes_of(st.texture_lines), {}, kInk}}, pen_px, 1, &object_bg));

  auto labelled = [&](const std::vector<MarkLabel>& labels, bool show_clipped) {
    MarkGroup tone{{}, {}, kToneRed}, highlight{{}, {}, kHighlightBlue}, removed{{}, {}, kRemovedGrey};
    for (std::size_t i = 0; i < st.marks.size() && i < labels.size(); ++i) {
      MarkGroup& g = (show_clipped && i < st.clipped.size() && st.clipped[i]) ? removed
                     : labels[i] == MarkLabel::highlight                    ? highlight
                                                                            : tone;
      if (st.mark_dashes.empty()) g.dots.push_back(st.marks[i]);
      else g.strokes.push_back({st.mark_dashes[i].points, false});
    }
    return render_marks(W, H, {tone, removed, highlight}, pen_px, 1, &object_bg);
  };
  out.emplace_back("4_marks_initial.png", labelled(st.gloss.initial, false));
  out.emplace_back("5_marks_swapped.png", labelled(st.gloss.swapped, true));
  out.emplace_back("6_final.png", render_drawing(st.drawing, pen_px));
  return out;
}

std::vector<std::string> write_ink_stages(const Abstraction& a, const InkStages& stages, double pen_px,
                                          const std::string& dir) {
  create_output_folder(dir);
  std::vector<std::string> paths;
  for (const auto& [name, image] : ink_stage_pictures(a, stages, pen_px)) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    write_png(image, path);
    paths.push_back(path);
  }
  return paths;
}

}  // namespace inkmat
