// The pen-and-ink engine of paper §5 (engine.h): the stages in the paper's order.
#include <inkmat/ink/engine.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <limits>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/budget.h>
#include <inkmat/core/hash.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/sampling.h>
#include <inkmat/ink/direction_field.h>
#include <inkmat/ink/flow_hatch.h>
#include <inkmat/ink/hatch.h>
#include <inkmat/ink/highlight.h>
#include <inkmat/ink/prototype_lines.h>
#include <inkmat/core/blur.h>
#include <inkmat/core/raster.h>
#include <inkmat/ink/sketchy.h>
#include <inkmat/ink/stipple.h>
#include <inkmat/ink/texture_distance.h>
#include <inkmat/ink/warp.h>

namespace inkmat {

namespace {

// Sub-seeds, so that changing one stage's randomness leaves the others' alone.
enum class SeedStream : std::uint64_t { stipple = 1, hatch = 2, contour = 3, demarcation = 4, highlight = 5 };
std::uint64_t sub_seed(std::uint64_t seed, SeedStream s) { return mix64(seed ^ mix64(static_cast<std::uint64_t>(s))); }

bool on_object(const Image& mask, const Vec2& p) {
  const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
  return x >= 0 && y >= 0 && x < mask.width() && y < mask.height() && mask.at(x, y) >= 0.5f;
}

// f(x, y) at every pixel on the object (mask >= 1/2), rows on both cores: for per-pixel
// updates that read and write that pixel alone.
template <class F>
void for_each_object_pixel(const Image& mask, const F& f) {
  parallel_for_rows(mask.height(), 64, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < mask.width(); ++x)
        if (mask.at(x, y) >= 0.5f) f(x, y);
  });
}

double sample_nearest(const Image& img, const Vec2& p) {
  const int x = std::clamp(static_cast<int>(std::floor(p.x)), 0, img.width() - 1);
  const int y = std::clamp(static_cast<int>(std::floor(p.y)), 0, img.height() - 1);
  return img.at(x, y);
}

/// Splits `pts` into runs of consecutive points for which keep(point) holds; runs shorter than
/// `min_length` are dropped.
template <typename Keep>
void split_runs(const std::vector<Vec2>& pts, double min_length, Keep keep, std::vector<Polyline>& out) {
  std::vector<Vec2> run;
  auto flush = [&] {
    if (run.size() >= 2 && polyline_length(run) >= min_length) out.push_back({run, false});
    run.clear();
  };
  for (const Vec2& p : pts) {
    if (keep(p)) run.push_back(p);
    else flush();
  }
  flush();
}

/// Douglas–Peucker through OpenCV: the SVG need not carry every 1 px sample of a warped line.
std::vector<Vec2> simplify(const std::vector<Vec2>& pts, double epsilon) {
  if (pts.size() < 3) return pts;
  std::vector<cv::Point2f> in;
  in.reserve(pts.size());
  for (const Vec2& p : pts) in.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
  std::vector<cv::Point2f> simplified;
  cv::approxPolyDP(in, simplified, epsilon, false);
  std::vector<Vec2> out;
  out.reserve(simplified.size());
  for (const auto& q : simplified) out.push_back({q.x, q.y});
  return out;
}

/// §5.4's distances to the texture lines are measured on a 2x grid (ink/texture_distance.h).
/// Both errors of the grid (the point to its cell's centre, the line to the centres of the
/// cells it crosses) are at most half a cell diagonal, 0.354 px each; the clearance adds
/// kGridMargin so that it holds for the exact geometry.
constexpr double kGridMargin = 0.75;

/// §5.2: the prototypes tiled over the object's bounding box with the texture's period,
/// anchored so that the texture's uv at the most camera-facing pixel matches the view, then
/// resampled, warped by alpha w(nx, ny) and clipped to the object.
std::vector<Polyline> lay_out_texture(const Abstraction& a, const std::vector<Polyline>& prototypes, double tile_w,
                                      double tile_h, double scale, double omega_warp, double min_length,
                                      std::vector<int>& prototype_of) {
  const Image& mask = a.mask;
  const int W = mask.width(), H = mask.height();
  int x0 = W, y0 = H, x1 = -1, y1 = -1;
  int ax = -1, ay = -1;
  float best_nz = -2;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (mask.at(x, y) < 0.5f) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      if (a.normal.at(x, y, 2) > best_nz) best_nz = a.normal.at(x, y, 2), ax = x, ay = y;
    }
  std::vector<Polyline> out;
  if (x1 < 0 || prototypes.empty() || !(tile_w > 0) || !(tile_h > 0)) return out;

  // The texture position (texture px) at the anchor: u right, v up, so image rows run down.
  const double su = a.inputs.uv_scale_u, sv = a.inputs.uv_scale_v;
  const double tw = a.intensity.width(), th = a.intensity.height();
  const double u = static_cast<double>(a.uv.at(ax, ay, 0)) * su, v = static_cast<double>(a.uv.at(ax, ay, 1)) * sv;
  const double tex_x = (u - std::floor(u)) * tw, tex_y = (1.0 - (v - std::floor(v))) * th;
  const double origin_x = ax + 0.5 - tex_x * scale, origin_y = ay + 0.5 - tex_y * scale;

  // Tiles whose prototypes can reach the object after the warp (at most omega_warp / 16).
  const double reach = omega_warp / 16 + 1;
  const int i0 = static_cast<int>(std::floor((x0 - reach - origin_x) / tile_w)) - 1;
  const int i1 = static_cast<int>(std::floor((x1 + 1 + reach - origin_x) / tile_w));
  const int j0 = static_cast<int>(std::floor((y0 - reach - origin_y) / tile_h)) - 1;
  const int j1 = static_cast<int>(std::floor((y1 + 1 + reach - origin_y) / tile_h));
  std::vector<std::pair<int, int>> tiles;
  for (int j = j0; j <= j1; ++j)
    for (int i = i0; i <= i1; ++i) tiles.emplace_back(i, j);

  std::vector<std::vector<Polyline>> per_tile(tiles.size());
  std::vector<std::vector<int>> per_tile_proto(tiles.size());
  parallel_for(tiles.size(), 1, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t t = b; t < e; ++t) {
      const double ox = origin_x + tiles[t].first * tile_w, oy = origin_y + tiles[t].second * tile_h;
      for (std::size_t pi = 0; pi < prototypes.size(); ++pi) {
        const Polyline& proto = prototypes[pi];
        std::vector<Vec2> pts;
        pts.reserve(proto.points.size() + (proto.closed ? 1 : 0));
        bool near = false;
        for (const Vec2& p : proto.points) {
          const Vec2 q{p.x + ox, p.y + oy};
          near = near || (q.x >= x0 - reach && q.x <= x1 + 1 + reach && q.y >= y0 - reach && q.y <= y1 + 1 + reach);
          pts.push_back(q);
        }
        if (!near) continue;
        if (proto.closed && !pts.empty()) pts.push_back(pts.front());
        std::vector<Vec2> dense = subdivide_polyline(pts, 1.0);
        for (Vec2& q : dense) q = warp_point(q, a.normal, mask, omega_warp);
        std::vector<Polyline> pieces;
        split_runs(dense, min_length, [&](const Vec2& q) { return on_object(mask, q); }, pieces);
        for (Polyline& piece : pieces) {
          per_tile[t].push_back({simplify(piece.points, 0.2), false});
          per_tile_proto[t].push_back(static_cast<int>(pi));
        }
      }
    }
  });
  prototype_of.clear();
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    for (auto& l : per_tile[t]) out.push_back(std::move(l));
    prototype_of.insert(prototype_of.end(), per_tile_proto[t].begin(), per_tile_proto[t].end());
  }
  return out;
}

/// §5.4 asks texture to stay a visible, dominant element; a finely speckled map (granite,
/// rubber) gives hundreds of small feature lines whose marks, with the clearance tone marks keep
/// from them, would leave no room for the tone or the highlight. The texture's claim on the
/// object — the area within the clearance (at the object's median tone) of a texture mark — is
/// capped: prototypes are taken longest first, each with all its tiled copies, until the next
/// one would go over the cap; it and every shorter one are dropped. Tangled lines (no dominant
/// orientation, §5.1's curved prototypes) get the lower cap; parallel ones (grain, scratches)
/// leave regular room for tone between them. Measured claims before thinning, default scene
/// at 256² / 512²: glossy-bumps 0.15 / 0.17, granite 0.61 / 0.51, rough-rubber 0.56 / 0.63
/// (tangled); bark 0.10 / 0.10, oak 0.30 / 0.26, brushed-metal 0.42 / 0.37, burlap 0.07 / 0.06
/// (oriented). 0.35 keeps granite's and rubber's speckle visible with tone between it.
constexpr double kMaxTextureClaimTangled = 0.35;
constexpr double kMaxTextureClaimOriented = 0.5;

struct TextureThinning {
  double claimed = 0;       // fraction of the object within the clearance of the kept marks
  double coverage = 0;      // fraction of the object covered by texture ink (pen x length)
  int dropped_prototypes = 0;
};

TextureThinning thin_texture(const Image& mask, const std::vector<Polyline>& prototypes, std::vector<Polyline>& lines,
                             const std::vector<int>& prototype_of, double band_px, double pen_px, double cap) {
  TextureThinning r;
  const int W = mask.width(), H = mask.height();
  cv::Mat object(H, W, CV_8U);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) object.at<std::uint8_t>(y, x) = mask.at(x, y) >= 0.5f ? 255 : 0;
  const double area = cv::countNonZero(object);
  if (!(area > 0) || lines.empty()) return r;
  std::vector<std::vector<std::size_t>> copies(prototypes.size());
  for (std::size_t i = 0; i < lines.size(); ++i) copies[static_cast<std::size_t>(prototype_of[i])].push_back(i);
  std::vector<std::size_t> order(prototypes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) {
    return polyline_length(prototypes[p]) > polyline_length(prototypes[q]);
  });
  cv::Mat claimed(H, W, CV_8U, cv::Scalar(0));
  const int thickness = std::max(1, static_cast<int>(std::lround(2 * band_px)));
  std::vector<bool> keep(lines.size(), false);
  double ink_length = 0;
  bool full = false;
  for (std::size_t p : order) {
    if (copies[p].empty()) continue;
    if (full) {
      ++r.dropped_prototypes;
      continue;
    }
    // The claim on the object only: the claimed pixels are held to it in place.
    cv::Mat next = claimed.clone();
    for (std::size_t i : copies[p]) {
      std::vector<cv::Point> pts;
      for (const Vec2& q : lines[i].points) pts.emplace_back(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
      cv::polylines(next, pts, false, cv::Scalar(255), thickness, cv::LINE_8);
    }
    cv::bitwise_and(next, object, next);
    const double fraction = cv::countNonZero(next) / area;
    if (fraction > cap) {
      full = true;
      ++r.dropped_prototypes;
      continue;
    }
    claimed = next;
    r.claimed = fraction;
    for (std::size_t i : copies[p]) {
      keep[i] = true;
      ink_length += polyline_length(lines[i]);
    }
  }
  std::vector<Polyline> kept;
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (keep[i]) kept.push_back(std::move(lines[i]));
  lines = std::move(kept);
  r.coverage = ink_length * pen_px / area;
  return r;
}

/// Dots along lines, `spacing` apart (the stipple rendering of texture marks).
std::vector<Vec2> dots_along(const std::vector<Polyline>& lines, double spacing) {
  std::vector<Vec2> dots;
  for (const Polyline& l : lines) {
    if (l.points.empty()) continue;
    dots.push_back(l.points.front());
    double carry = 0;
    for (std::size_t i = 1; i < l.points.size(); ++i) {
      const Vec2 a = l.points[i - 1], b = l.points[i];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      double s = spacing - carry;
      while (s <= len) {
        const double t = s / len;
        dots.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        s += spacing;
      }
      carry = len - (s - spacing);
    }
  }
  return dots;
}

/// Cuts lines into dashes of about `length` px: the marks that hatching labels and swaps.
void cut_into_dashes(const std::vector<Polyline>& lines, double length, std::vector<Polyline>& dashes,
                     std::vector<Vec2>& midpoints, std::vector<int>& line_of) {
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const std::vector<Vec2> dense = subdivide_polyline(lines[li].points, 0.5);
    std::vector<Vec2> dash;
    double len = 0;
    auto flush = [&] {
      if (dash.size() >= 2) {
        midpoints.push_back(dash[dash.size() / 2]);
        dashes.push_back({dash, false});
        line_of.push_back(static_cast<int>(li));
      }
    };
    for (std::size_t i = 0; i < dense.size(); ++i) {
      if (!dash.empty()) len += std::hypot(dense[i].x - dash.back().x, dense[i].y - dash.back().y);
      dash.push_back(dense[i]);
      if (len >= length && i + 1 < dense.size()) {
        flush();
        dash = {dense[i]};  // the next dash starts where this one ended: no gap when both stay
        len = 0;
      }
    }
    flush();
  }
}

/// Consecutive kept dashes of one line joined again into strokes (each stroke simplified).
std::vector<Polyline> join_dashes(const std::vector<Polyline>& dashes, const std::vector<int>& line_of,
                                const std::vector<bool>& kept) {
  std::vector<Polyline> strokes;
  std::vector<Vec2> cur;
  int cur_line = -1;
  auto flush = [&] {
    if (cur.size() >= 2) strokes.push_back({simplify(cur, 0.2), false});
    cur.clear();
  };
  for (std::size_t i = 0; i < dashes.size(); ++i) {
    if (!kept[i]) {
      flush();
      continue;
    }
    if (line_of[i] != cur_line) flush();
    cur_line = line_of[i];
    const auto& pts = dashes[i].points;
    cur.insert(cur.end(), cur.empty() ? pts.begin() : pts.begin() + 1, pts.end());
  }
  flush();
  return strokes;
}

std::vector<Polyline> to_strokes(const std::vector<Polyline>& lines) {
  std::vector<Polyline> s;
  s.reserve(lines.size());
  for (const Polyline& l : lines) s.push_back({l.points, l.closed});
  return s;
}

SketchyOptions sketchy_options(const InkStyle& style, double mm_per_px) {
  SketchyOptions o;
  o.strokes = style.sketchy_strokes;
  o.jitter_px = style.sketchy_jitter_mm / mm_per_px;
  o.wobble_period_px = style.sketchy_wobble_mm / mm_per_px;
  o.overshoot_px = style.sketchy_overshoot_mm / mm_per_px;
  o.max_stroke_px = style.sketchy_max_stroke_mm / mm_per_px;
  return o;
}

HatchOptions hatch_options(const InkStyle& style, double pen_px, double resolution, double omega_warp) {
  HatchOptions h;
  h.direction = style.hatch_direction == InkStyle::Direction::vertical ? HatchOptions::Direction::vertical
                                                                       : HatchOptions::Direction::horizontal;
  h.pen_width_px = pen_px;
  h.resolution_px = resolution;
  h.spacing_fraction = style.hatch_spacing_fraction;
  h.warp_px = omega_warp;
  h.seed = sub_seed(style.seed, SeedStream::hatch);
  return h;
}

/// The element at n / 2 of the object's n values sorted (what nth_element gives), selected
/// through a histogram of their float bits rather than a list of them: two passes, a few
/// thousand values kept. Empty without an object.
std::optional<float> median_on_object(const Image& values, const Image& mask) {
  // Floats in the order of their values, as unsigned keys (-0 before +0, which compare equal).
  const auto key = [](float v) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
  };
  std::vector<std::size_t> histogram(1 << 16, 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < values.pixel_count(); ++i)
    if (mask.data()[i] >= 0.5f) ++histogram[key(values.data()[i]) >> 16], ++n;
  if (n == 0) return std::nullopt;
  std::size_t rank = n / 2, bin = 0;
  while (rank >= histogram[bin]) rank -= histogram[bin++];
  std::vector<float> in_bin;
  in_bin.reserve(histogram[bin]);
  for (std::size_t i = 0; i < values.pixel_count(); ++i)
    if (mask.data()[i] >= 0.5f && (key(values.data()[i]) >> 16) == bin) in_bin.push_back(values.data()[i]);
  std::nth_element(in_bin.begin(), in_bin.begin() + static_cast<long>(rank), in_bin.end());
  return in_bin[rank];
}

/// tone − untextured specular on the object, 1 off it. The tone map is clipped at white, so
/// where a highlight saturates it the difference says nothing about the diffuse tone under the
/// highlight (it would come out black); there the diffuse tone is filled in from around the
/// saturated region by normalised convolution at growing scales (the diffuse tone is smooth:
/// geometric normals). With `release` (a itself), a's tone map is freed once read.
Image diffuse_tone(const Abstraction& a, Abstraction* release) {
  const int W = a.mask.width(), H = a.mask.height();
  // t holds the known values (0 elsewhere) while the unknown ones are filled in, then 1 off
  // the object: the normalised convolution reads it in place of a copy. Its other input, the
  // known pixels' indicator, is made once; the blurred grids (full size at the first scales)
  // are made for each scale and freed again.
  Image t = Image::gray(W, H);
  std::vector<std::size_t> unknown;
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      if (a.mask.at(x, y) < 0.5f) continue;
      const float tone = a.tone.at(x, y);
      if (tone >= 0.999f && a.specular_untextured.at(x, y) > 0) {
        unknown.push_back(static_cast<std::size_t>(y) * W + x);
        continue;
      }
      t.at(x, y) = std::clamp(tone - a.specular_untextured.at(x, y), 0.0f, 1.0f);
    }
  if (release) release->tone = {};  // read above alone
  std::vector<float> fill(unknown.size(), 1.0f);  // 1 where no scale reaches
  if (!unknown.empty()) {
    cv::Mat known(H, W, CV_32F);
    {
      auto* p = known.ptr<float>();
      parallel_for(t.pixel_count(), std::size_t{1} << 18, [&](std::size_t b, std::size_t e, int) {
        for (std::size_t i = b; i < e; ++i) p[i] = a.mask.data()[i] >= 0.5f ? 1.0f : 0.0f;
      });
      for (std::size_t k : unknown) p[k] = 0;
    }
    // Coarse scales are blurred on a grid shrunk by sigma / 4 (area averaging keeps the sums'
    // ratio), then read back bilinearly: every scale costs about the same.
    const cv::Mat value_m(H, W, CV_32F, t.data().data());
    std::vector<bool> filled(unknown.size(), false);
    std::vector<double> weight(unknown.size());
    for (double sigma = 2; sigma <= 2.0 * std::max(W, H); sigma *= 2) {
      const double shrink = std::max(1.0, sigma / 4);
      const cv::Size small(std::max(1, static_cast<int>(std::lround(W / shrink))), std::max(1, static_cast<int>(std::lround(H / shrink))));
      const double s = sigma / shrink;
      // Bilinear read of a small grid at an unknown pixel's centre.
      const auto bilinear = [&](const cv::Mat& m, std::size_t k) {
        const int x = static_cast<int>(unknown[k] % W), y = static_cast<int>(unknown[k] / W);
        const BilinearTaps taps = bilinear_taps((x + 0.5) * small.width / W, (y + 0.5) * small.height / H, small.width,
                                                small.height, Edge::clamp, Edge::clamp);
        return taps.mix([&](int gx, int gy) { return static_cast<double>(m.at<float>(gy, gx)); });
      };
      {
        // (To its own size a resize is a copy: the blur reads the plane itself.)
        cv::Mat den;
        if (small == known.size()) {
          den.create(small, CV_32F);
          gaussian_blur_plane(known.ptr<float>(), den.ptr<float>(), den.cols, den.rows, s);
        } else {
          cv::resize(known, den, small, 0, 0, cv::INTER_AREA);
          gaussian_blur_plane(den.ptr<float>(), den.cols, den.rows, s);
        }
        for (std::size_t k = 0; k < unknown.size(); ++k)
          if (!filled[k]) weight[k] = bilinear(den, k);
      }
      cv::Mat num;
      if (small == value_m.size()) {
        num.create(small, CV_32F);
        gaussian_blur_plane(value_m.ptr<float>(), num.ptr<float>(), num.cols, num.rows, s);
      } else {
        cv::resize(value_m, num, small, 0, 0, cv::INTER_AREA);
        gaussian_blur_plane(num.ptr<float>(), num.cols, num.rows, s);
      }
      bool all = true;
      for (std::size_t k = 0; k < unknown.size(); ++k) {
        if (filled[k]) continue;
        if (weight[k] > 0.05) {
          fill[k] = static_cast<float>(std::clamp(bilinear(num, k) / weight[k], 0.0, 1.0));
          filled[k] = true;
        } else {
          all = false;
        }
      }
      if (all) break;
    }
  }
  parallel_for(t.pixel_count(), std::size_t{1} << 18, [&](std::size_t b, std::size_t e, int) {
    for (std::size_t i = b; i < e; ++i)
      if (a.mask.data()[i] < 0.5f) t.data()[i] = 1;
  });
  for (std::size_t k = 0; k < unknown.size(); ++k) t.data()[unknown[k]] = fill[k];
  return t;
}

}  // namespace

FlowHatchOptions flow_hatch_options(const InkStyle& style, double pen_px, double resolution_px, double mm_per_px) {
  FlowHatchOptions f;
  f.pen_width_px = pen_px;
  f.families = style.hatch_families;
  f.cross_angle_rad = style.hatch_cross_angle_deg * kPi / 180;
  f.taper_px = style.hatch_taper_mm / mm_per_px;
  f.stagger = style.hatch_stagger;
  f.white_spacing_px = resolution_px;
  f.seed = sub_seed(style.seed, SeedStream::hatch);
  return f;
}

double tone_mark_spacing_px(double tone, const InkStyle& style, double pen_width_px, double resolution_px) {
  tone = std::isfinite(tone) ? std::clamp(tone, 0.0, 1.0) : 1.0;
  if (style.marks == InkStyle::Marks::stipple) {
    // Mean dot spacing at this coverage: one dot per (dot area / nominal ink) of paper.
    const double ink = stipple_ink_for_coverage(1 - tone);
    const double dot_area = kPi * 0.25 * pen_width_px * pen_width_px;
    return ink > 0 ? std::sqrt(dot_area / ink) : std::numeric_limits<double>::infinity();
  }
  if (style.hatch_layout == InkStyle::HatchLayout::flow) {
    // The first family's spacing: the tone marks nearest a texture mark.
    const double c = family_coverages_model(1 - tone, style.hatch_families, FlowHatchOptions{}.min_spacing_pens)[0];
    return c > 0 ? pen_width_px / c : std::numeric_limits<double>::infinity();
  }
  HatchOptions h;
  h.pen_width_px = pen_width_px;
  h.resolution_px = resolution_px;
  h.spacing_fraction = style.hatch_spacing_fraction;
  return hatch_spacing_px(tone, h);
}

double texture_clearance_px(double tone, const InkStyle& style, double pen_width_px, double resolution_px) {
  // A light tone's marks are far apart: its clearance is capped at a few pens, or the texture
  // would stand in a white moat.
  const double spacing = std::min(tone_mark_spacing_px(tone, style, pen_width_px, resolution_px), 8 * pen_width_px);
  return pen_width_px + style.texture_gap * spacing;
}

double measure_texture_scale(const Abstraction& a) {
  const Image& m = a.mask;
  const int W = m.width(), H = m.height();
  const double tw = a.intensity.width() * a.inputs.uv_scale_u, th = a.intensity.height() * a.inputs.uv_scale_v;
  if (a.intensity.empty() || a.feature_lines.empty() || a.uv.empty() || !(tw > 0) || !(th > 0)) return 0;
  // Wrapped difference of a periodic coordinate (u wraps at 1 on the sphere's seam).
  auto wrapped = [](double d, double period) { return d - period * std::round(d / period); };
  // The scales of the pixels facing the camera (n_z > 0.7), or of all where too few face it:
  // two passes rather than one list of both, which would be 8 bytes an object pixel more.
  // Gathered by bands of rows on both cores (a median does not depend on the values' order):
  // each band's values counted, then written straight to its place in one list.
  const auto scales = [&](bool facing_only) {
    const auto scale_at = [&](int x, int y) {  // 0 where the pixel gives none
      if (m.at(x, y) < 0.5f || m.at(x + 1, y) < 0.5f || m.at(x, y + 1) < 0.5f) return 0.0;
      if (facing_only && !(a.normal.at(x, y, 2) > 0.7f)) return 0.0;
      const double dux = wrapped(a.uv.at(x + 1, y, 0) - a.uv.at(x, y, 0), 1) * tw;
      const double dvx = wrapped(a.uv.at(x + 1, y, 1) - a.uv.at(x, y, 1), 1) * th;
      const double duy = wrapped(a.uv.at(x, y + 1, 0) - a.uv.at(x, y, 0), 1) * tw;
      const double dvy = wrapped(a.uv.at(x, y + 1, 1) - a.uv.at(x, y, 1), 1) * th;
      const double area = std::abs(dux * dvy - dvx * duy);  // texture px² per drawing px²
      if (!(area > 0) || !std::isfinite(area)) return 0.0;
      return 1 / std::sqrt(area);
    };
    constexpr int kBand = 64;
    const int rows = std::max(0, H - 1);
    std::vector<std::size_t> start(static_cast<std::size_t>((rows + kBand - 1) / kBand) + 1, 0);
    parallel_for_rows(rows, kBand, [&](int y0, int y1, int) {
      std::size_t n = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x + 1 < W; ++x) n += scale_at(x, y) > 0 ? 1 : 0;
      start[static_cast<std::size_t>(y0 / kBand) + 1] = n;
    });
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    std::vector<double> out(start.back());
    parallel_for_rows(rows, kBand, [&](int y0, int y1, int) {
      std::size_t k = start[static_cast<std::size_t>(y0 / kBand)];
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x + 1 < W; ++x)
          if (const double v = scale_at(x, y); v > 0) out[k++] = v;
    });
    return out;
  };
  std::vector<double> v = scales(true);
  if (v.size() < 16) v = scales(false);
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Costs of the tone marks on the reference machine (docs/BENCHMARKS.md "Resource estimates"):
// a stipple with its share of the relaxation's grids; a drawing px of hatching line with its
// points and occupancy. Measured as peak memory and time over mark counts from 1e4 to 5e6.
constexpr double kBytesPerStipple = 140, kSecondsPerStipple = 5e-6;
constexpr double kBytesPerHatchPoint = 85, kSecondsPerHatchPoint = 4e-6;
// The engine's rasters per view pixel, beside the abstraction's maps it reads: the target tone,
// the two highlight contrasts and the coverage, with the stipples' ink and weights (their peak,
// 28 bytes); the maps freed as the drawing goes, 12 bytes more than the maps it keeps (measured
// peaks: docs/BENCHMARKS.md, "Memory"). The flow layout's direction field and streamline grids
// take the hatching's extra time.
constexpr double kDrawingBytesPerPixel = 28, kReleasingDrawingBytesPerPixel = 12;
constexpr double kStippleSecondsPerPixel = 1e-6, kHatchSecondsPerPixel = 2e-6;

ToneMarkEstimate estimate_tone_marks(const Image& coverage, const InkStyle& style, double pen_width_px) {
  ToneMarkEstimate e;
  const double pen = std::max(pen_width_px, 1e-9);
  if (style.marks == InkStyle::Marks::stipple) {
    // stipple_total_ink_area inverts the calibration per pixel (a bisection); a table of it,
    // interpolated, is as good for an estimate and a hundred times faster.
    static const std::vector<double> ink_of = [] {
      std::vector<double> t(1025);
      for (std::size_t i = 0; i < t.size(); ++i) t[i] = stipple_ink_for_coverage(static_cast<double>(i) / 1024);
      return t;
    }();
    double ink = 0;
    for (float c : coverage.data()) {
      const double x = std::isfinite(c) ? std::clamp(static_cast<double>(c), 0.0, 1.0) * 1024 : 0;
      const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), 1023);
      ink += c > 0 ? ink_of[i] + (ink_of[i + 1] - ink_of[i]) * (x - static_cast<double>(i)) : 0;
    }
    e.marks = ink / (kPi * 0.25 * pen * pen);
    e.bytes = e.marks * kBytesPerStipple;
    e.seconds = e.marks * kSecondsPerStipple;
  } else {
    double ink = 0;  // lines of the pen's width that cover the coverage
    for (float c : coverage.data()) ink += std::isfinite(c) ? std::clamp(static_cast<double>(c), 0.0, 1.0) : 0;
    e.marks = ink / pen;
    // Lines keep a point every pixel, and every pen width where the pen is thinner.
    const double points = e.marks / std::min(pen, 1.0);
    e.bytes = points * kBytesPerHatchPoint;
    e.seconds = points * kSecondsPerHatchPoint;
  }
  return e;
}

void add_drawing_estimate(JobEstimate& job, int width, int height, const InkStyle& style, bool releasing_maps,
                          std::size_t parts) {
  const double px = static_cast<double>(width) * height;
  const double maps = kViewMapBytesPerPixel + (parts > 1 ? 4 + kViewMapBytesPerPixel : 0);
  job.add("the drawing's maps and rasters", px * (maps + (releasing_maps ? kReleasingDrawingBytesPerPixel : kDrawingBytesPerPixel)),
          px * (style.marks == InkStyle::Marks::hatch ? kHatchSecondsPerPixel : kStippleSecondsPerPixel), "lower the resolution");
}

namespace {
// Refuses a drawing whose tone marks would not fit the budget, before any is placed.
void enforce_tone_mark_budget(const Image& coverage, const InkStyle& style, double pen, const Drawing& d, bool releasing_maps) {
  const ToneMarkEstimate e = estimate_tone_marks(coverage, style, pen);
  JobEstimate job;
  add_drawing_estimate(job, d.width, d.height, style, releasing_maps);
  char what[160], lower[200];
  std::snprintf(what, sizeof what, "about %.3g %s of a %.3g px pen", e.marks,
                style.marks == InkStyle::Marks::stipple ? "stipples" : "px of hatching line", pen);
  std::snprintf(lower, sizeof lower,
                "raise page.pen_width_mm or lower page.width_mm (the %.2f mm pen is %.3g drawing px on a %.0f mm page)",
                style.page.pen_width_mm, pen, d.width * mm_per_pixel(d, style.page));
  job.add(what, e.bytes, e.seconds, lower);
  enforce_budget(job, "", "style.page");
}
}  // namespace

namespace {
/// One material's drawing. `release` is null, or `a` itself when its view maps may be freed
/// as the drawing goes (draw_ink_releasing_maps).
Drawing draw_one_material(const Abstraction& a, const InkStyle& style, InkStats* stats_out, InkStages* stages,
                          Progress* progress, const std::string& progress_stage, Abstraction* release);

/// The boundaries between parts, each once: part k's outline where a part above k lies within
/// 1.5 px across it (the object's own outline, against the paper, is the contour's).
std::vector<Polyline> material_boundaries(const Abstraction& a, double pen) {
  std::vector<Polyline> out;
  const int W = a.mask.width(), H = a.mask.height();
  for (std::size_t k = 0; k + 1 < a.part_count(); ++k) {
    const auto part = static_cast<float>(k);
    Image mask = Image::gray(W, H);
    for (std::size_t i = 0; i < mask.pixel_count(); ++i)
      mask.data()[i] = a.mask.data()[i] >= 0.5f && a.material_id.data()[i] == part ? 1.0f : 0.0f;
    const auto beside_a_higher_part = [&](const Vec2& p) {
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = static_cast<int>(std::floor(p.x + 1.5 * dx)), y = static_cast<int>(std::floor(p.y + 1.5 * dy));
          if (x >= 0 && y >= 0 && x < W && y < H && a.mask.at(x, y) >= 0.5f && a.material_id.at(x, y) > part) return true;
        }
      return false;
    };
    for (const Polyline& loop : object_contour(mask, 2 * pen)) {
      std::vector<Vec2> points = loop.points;
      if (loop.closed && !points.empty()) points.push_back(points.front());
      split_runs(points, 2 * pen, beside_a_higher_part, out);
    }
  }
  return out;
}

void add_stats(InkStats& total, const InkStats& part) {
  total.prototype_lines += part.prototype_lines;
  total.texture_marks += part.texture_marks;
  total.texture_dropped_prototypes += part.texture_dropped_prototypes;
  total.initial_tone_marks += part.initial_tone_marks;
  total.highlight_marks += part.highlight_marks;
  total.small_highlights += part.small_highlights;
  total.swaps += part.swaps;
  total.clipped_by_texture += part.clipped_by_texture;
  total.tone_marks += part.tone_marks;
  total.demarcation = total.demarcation || part.demarcation;
  total.demarcation_strokes += part.demarcation_strokes;
  for (const auto& stage : part.timings) {
    const auto same =
        std::find_if(total.timings.begin(), total.timings.end(), [&](const auto& t) { return t.first == stage.first; });
    if (same == total.timings.end()) total.timings.push_back(stage);
    else same->second += stage.second;
  }
}
}  // namespace

Drawing draw_ink(const Abstraction& a, const InkStyle& style, InkStats* stats_out, InkStages* stages,
                 Progress* progress, const std::string& progress_stage) {
  if (a.further_materials.empty()) return draw_one_material(a, style, stats_out, stages, progress, progress_stage, nullptr);
  // Several materials: each part is drawn alone, with its own tone, gloss and texture
  // parameters, over its own pixels (part_view); the contour round the whole object and the
  // boundaries between the parts are drawn once, after them. Parts after the first take seeds
  // of their own, so that their texture tiles and stipples do not repeat the first's.
  Drawing d;
  d.width = a.mask.width();
  d.height = a.mask.height();
  for (const std::string& id : drawing_layer_ids()) d.layers.push_back({id, {}, {}});
  InkStats stats;
  InkStyle part_style = style;
  part_style.contour = false;
  const std::size_t parts = a.part_count();
  for (std::size_t k = 0; k < parts; ++k) {
    Abstraction view = part_view(a, k);
    if (std::none_of(view.mask.data().begin(), view.mask.data().end(), [](float m) { return m >= 0.5f; })) continue;
    part_style.seed = k == 0 ? style.seed : mix64(style.seed ^ (0x9e3779b97f4a7c15ull * k));
    InkStats part_stats;
    // The part's view is a copy of the maps: freed as it is drawn, unless its stages are kept.
    InkStages* part_stages = k == 0 ? stages : nullptr;
    const Drawing part = draw_one_material(view, part_style, &part_stats, part_stages, progress,
                                           progress_stage + " part " + std::to_string(k + 1) + " of " + std::to_string(parts),
                                           part_stages ? nullptr : &view);
    for (std::size_t l = 0; l < d.layers.size(); ++l) {
      d.layers[l].strokes.insert(d.layers[l].strokes.end(), part.layers[l].strokes.begin(), part.layers[l].strokes.end());
      d.layers[l].dots.insert(d.layers[l].dots.end(), part.layers[l].dots.begin(), part.layers[l].dots.end());
    }
    if (k == 0) {
      const StageTimings timings = std::move(stats.timings);
      stats = part_stats;  // part 0's scale, sharpness and fractions stand for the view's
      stats.timings = timings;
      stats.prototype_lines = stats.texture_marks = stats.texture_dropped_prototypes = stats.initial_tone_marks = 0;
      stats.highlight_marks = stats.small_highlights = stats.swaps = stats.clipped_by_texture = stats.tone_marks = 0;
      stats.demarcation_strokes = 0;
    }
    add_stats(stats, part_stats);
  }
  StageTimer timer(&stats.timings);
  if (style.contour) {
    const double pen = pen_width_px(d, style.page);
    std::vector<Polyline> curves = object_and_occluding_contours(a.mask, a.normal, 4 * pen);
    if (style.material_boundaries) {
      const std::vector<Polyline> boundaries = material_boundaries(a, pen);
      curves.insert(curves.end(), boundaries.begin(), boundaries.end());
    }
    d.layers[0].strokes = to_strokes(sketchy_strokes(curves, sketchy_options(style, mm_per_pixel(d, style.page)),
                                                     sub_seed(style.seed, SeedStream::contour)));
  }
  stats.contour_strokes = static_cast<int>(d.layers[0].strokes.size());
  timer.lap("contour and material boundaries (§5.3)");
  if (stages) stages->drawing = d;
  if (stats_out) *stats_out = stats;
  return d;
}

Drawing draw_ink_releasing_maps(Abstraction& a, const InkStyle& style, InkStats* stats, Progress* progress,
                                const std::string& progress_stage) {
  if (!a.further_materials.empty()) return draw_ink(a, style, stats, nullptr, progress, progress_stage);
  return draw_one_material(a, style, stats, nullptr, progress, progress_stage, &a);
}

namespace {
Drawing draw_one_material(const Abstraction& a, const InkStyle& style, InkStats* stats_out, InkStages* stages,
                          Progress* progress, const std::string& progress_stage, Abstraction* release) {
  const int W = a.mask.width(), H = a.mask.height();
  Drawing d;
  d.width = W;
  d.height = H;
  for (const std::string& id : drawing_layer_ids()) d.layers.push_back({id, {}, {}});
  DrawingLayer& contour_layer = d.layers[0];
  DrawingLayer& texture_layer = d.layers[1];
  DrawingLayer& tone_layer = d.layers[2];
  DrawingLayer& highlight_layer = d.layers[3];

  InkStats stats;
  StageTimer stage_timer(&stats.timings);
  NullProgress no_progress;
  constexpr int kStages = 6;  // the laps below
  ProgressCounter stages_done(progress ? *progress : no_progress, progress_stage, kStages);
  const auto lap = [&](const std::string& name) {
    stage_timer.lap(name);
    stages_done.add(1);
  };
  const double R = std::max(W, H);
  const double pen = pen_width_px(d, style.page);
  const double mm_px = mm_per_pixel(d, style.page);
  stats.resolution_px = R;
  stats.specular_sharpness = a.sharpness.sharpness;
  stats.specular_contrast = a.contrast.contrast;
  stats.pen_width_px = pen;
  stats.omega_length_px = style.prototype.length_fraction * R;
  stats.omega_warp_px = style.warp_fraction * R;

  // §5.1 and §5.2: prototype lines and the texture marks, laid out first: before the engine's
  // own rasters exist, and so that uv, which the layout reads last (stipples), is freed before.
  const double scale = style.texture ? (style.texture_scale > 0 ? style.texture_scale : measure_texture_scale(a)) : 0;
  std::vector<Polyline> prototypes, texture_lines;
  std::vector<int> prototype_of;
  double tile_w = 0, tile_h = 0;
  const bool textured = scale > 0 && !a.feature_lines.empty();
  if (textured) {
    const double roughness = a.roughness.roughness_px.value_or(0);
    prototypes = prototype_lines(a.feature_lines, a.orientations.dominant_orientations_rad, roughness, R, scale,
                                 style.prototype);
    tile_w = a.intensity.width() * scale;
    tile_h = a.intensity.height() * scale;
    texture_lines = lay_out_texture(a, prototypes, tile_w, tile_h, scale, stats.omega_warp_px, 2 * pen, prototype_of);
  }
  if (release && style.marks == InkStyle::Marks::stipple) release->uv = {};
  lap("prototype lines + texture layout (§5.1, §5.2)");

  // The tone the marks reproduce (§5.3; the highlight comes later): tone − the untextured
  // highlight's local contrast K (ink/highlight.h), the part of the specular that stands out
  // from the surface round it and is drawn as paper. The rest of the specular is surface
  // brightness, a mirror's reflection of the sky say, and is drawn as tone. (The paper
  // subtracts all of the specular; where the specular is all highlight, a sharp spot on a
  // matte surface, the two are the same.)
  Image tone_draw = diffuse_tone(a, release);
  release_free_memory(static_cast<double>(W) * H);  // (each sub-stage's freed buffers, here and below: core/budget.h)
  const bool highlights = style.gloss == InkStyle::GlossMethod::swap || style.gloss == InkStyle::GlossMethod::threshold;
  HighlightContrast contrast;
  if (highlights) {
    contrast = highlight_contrast(tone_draw, a.specular_untextured, a.specular_textured, a.mask, R);
    release_free_memory(static_cast<double>(W) * H);
    for_each_object_pixel(a.mask, [&](int x, int y) {
      const float s = std::max(0.0f, a.specular_untextured.at(x, y)), k = std::clamp(contrast.untextured.at(x, y), 0.0f, s);
      tone_draw.at(x, y) = std::clamp(tone_draw.at(x, y) + s - k, 0.0f, 1.0f);
    });
  }
  if (style.gloss == InkStyle::GlossMethod::plain)
    for_each_object_pixel(a.mask, [&](int x, int y) {
      tone_draw.at(x, y) = std::min(1.0f, tone_draw.at(x, y) + std::max(0.0f, a.specular_textured.at(x, y)));
    });
  if (release) {  // the target tone is all the marks read of the speculars from here on
    release->specular_textured = {};
    release->specular_untextured = {};
    release_free_memory(static_cast<double>(W) * H);
  }
  Image coverage = Image::gray(W, H);
  for_each_object_pixel(a.mask, [&](int x, int y) { coverage.at(x, y) = 1 - tone_draw.at(x, y); });
  enforce_tone_mark_budget(coverage, style, pen, d, release != nullptr);

  // §5.4's visible texture: its claim on the object capped, at the object's median tone.
  if (textured) {
    const double median_tone = median_on_object(tone_draw, a.mask).value_or(1.0f);
    const TextureThinning thin = thin_texture(a.mask, prototypes, texture_lines, prototype_of,
                                              texture_clearance_px(median_tone, style, pen, R), pen,
                                              a.orientations.dominant_orientations_rad.empty() ? kMaxTextureClaimTangled
                                                                                               : kMaxTextureClaimOriented);
    stats.texture_claim = thin.claimed;
    stats.texture_coverage = thin.coverage;
    stats.texture_dropped_prototypes = thin.dropped_prototypes;
  }
  release_free_memory(static_cast<double>(W) * H);
  lap("target tone + texture thinning (§5.4)");
  stats.texture_scale = scale;
  stats.prototype_lines = static_cast<int>(prototypes.size());
  const bool texture_as_dots = style.texture_marks == InkStyle::TextureMarks::dots;
  if (texture_as_dots) texture_layer.dots = dots_along(texture_lines, 1.25 * pen);
  else texture_layer.strokes = to_strokes(texture_lines);
  stats.texture_marks = static_cast<int>(texture_as_dots ? texture_layer.dots.size() : texture_layer.strokes.size());

  // §5.3: tone marks over the whole object. Hatching's lines are cut into short dashes, the
  // marks that are labelled and swapped.
  std::vector<Vec2> marks;
  std::vector<Polyline> dashes;
  std::vector<int> dash_line;
  if (style.marks == InkStyle::Marks::stipple) {
    StippleOptions so;
    so.dot_diameter_px = pen;
    so.seed = sub_seed(style.seed, SeedStream::stipple);
    // Nothing reads the coverage after the stipples but the stages.
    marks = stages ? place_stipples(coverage, so) : place_stipples(std::move(coverage), so);
  } else {
    // Tone lines are taken from the nearly straight prototypes (chord >= 0.85 of the length):
    // a curl or a blob's outline turned upright repeats as a wiggle band across the object.
    std::vector<Polyline> tone_prototypes;
    for (const Polyline& p : prototypes) {
      if (p.closed || p.points.size() < 2) continue;
      const Vec2 a0 = p.points.front(), a1 = p.points.back();
      if (std::hypot(a1.x - a0.x, a1.y - a0.y) >= 0.85 * polyline_length(p)) tone_prototypes.push_back(p);
    }
    std::vector<Polyline> lines;
    std::vector<int> family;
    if (style.hatch_layout == InkStyle::HatchLayout::aligned) {
      lines = hatch_reproducing_tone(tone_draw, a.normal, a.mask, tone_prototypes,
                                     hatch_options(style, pen, R, stats.omega_warp_px));
      family.assign(lines.size(), 0);
    } else {
      DirectionFieldInputs in;
      in.mask = &a.mask;
      in.normals = &a.normal;
      in.tone = &tone_draw;
      in.uv = &a.uv;
      in.texture_width_px = a.intensity.width() * a.inputs.uv_scale_u;
      in.texture_height_px = a.intensity.height() * a.inputs.uv_scale_v;
      if (!a.orientations.dominant_orientations_rad.empty()) in.orientation_rad = a.orientations.dominant_orientations_rad.front();
      const DirectionField field = compute_direction_field(in);
      FlowHatchResult flow = hatch_flow_reproducing_tone(coverage, a.mask, field, tone_prototypes,
                                                         flow_hatch_options(style, pen, R, mm_px), kFlowToneCorrections);
      lines = std::move(flow.lines);
      family = std::move(flow.family);
      if (stages) stages->direction_field = field.to_image(a.mask);
    }
    cut_into_dashes(lines, 2 * pen, dashes, marks, dash_line);
    if (stages) {
      stages->tone_lines = std::move(lines);
      stages->tone_line_family = std::move(family);
    }
  }
  stats.initial_tone_marks = static_cast<int>(marks.size());
  lap(style.marks == InkStyle::Marks::stipple ? "tone marks: stipples (§5.3)" : "tone marks: hatching (§5.3)");

  // Gloss: highlight labels from the untextured highlight's local contrast (ink/highlight.h),
  // a clear area round each small highlight's peak (one mark spacing, at most
  // kSmallHighlightMaxSpacingPens pens: a light tone's marks are far apart), the swap, removal.
  GlossSwap gloss;
  const std::uint64_t highlight_seed = sub_seed(style.seed, SeedStream::highlight);
  std::vector<SmallHighlight> small;
  std::vector<bool> forced;
  if (highlights) {
    small = small_highlights(contrast.untextured, tone_draw, a.mask, style.highlight_threshold,
                             [&](double c) { return std::min(tone_mark_spacing_px(1 - c, style, pen, R), kSmallHighlightMaxSpacingPens * pen); });
    // Marks where the textured highlight itself stands out (a sparkle of a bumpy surface away
    // from the smooth highlight) are highlight marks too: every highlight the photoreal image
    // shows is drawn; the swap then moves only the smooth highlight's own labels.
    forced.assign(marks.size(), false);
    for (std::size_t i = 0; i < marks.size(); ++i)
      forced[i] = sample_nearest(contrast.textured, marks[i]) >= style.highlight_threshold &&
                  sample_nearest(contrast.untextured, marks[i]) < style.highlight_threshold;
    for (const SmallHighlight& h : small) {
      const double r2 = h.clear_radius_px * h.clear_radius_px;
      for (std::size_t i = 0; i < marks.size(); ++i) {
        const Vec2 off = marks[i] - h.peak;
        if (off.x * off.x + off.y * off.y <= r2) forced[i] = true;
      }
    }
  }
  if (style.gloss == InkStyle::GlossMethod::swap) {
    gloss = gloss_preserving_swap(marks, contrast.textured, contrast.untextured, style.highlight_threshold,
                                  style.highlight_softness, highlight_seed, forced);
  } else {
    // threshold: the usual removal where the textured highlight stands out; plain and none:
    // every mark stays.
    gloss.initial.assign(marks.size(), MarkLabel::tone);
    gloss.keep.assign(marks.size(), true);
    if (style.gloss == InkStyle::GlossMethod::threshold)
      for (std::size_t i = 0; i < marks.size(); ++i)
        if (forced[i] || sample_nearest(contrast.textured, marks[i]) >
                             mark_highlight_threshold(style.highlight_threshold, style.highlight_softness, highlight_seed, i)) {
          gloss.initial[i] = MarkLabel::highlight;
          gloss.keep[i] = false;
          ++gloss.highlight_count;
        }
    gloss.swapped = gloss.initial;
  }
  lap("gloss: labels, swap, removal (§5.3)");
  stats.highlight_marks = gloss.highlight_count;
  stats.small_highlights = static_cast<int>(small.size());
  stats.swaps = gloss.swaps;

  // §5.4: tone marks keep a tone-dependent distance from the texture marks.
  std::vector<bool> clipped(marks.size(), false);
  if (!texture_lines.empty()) {
    // The clearance is at most pen + texture_gap x 8 pens (texture_clearance_px).
    const TextureDistance dist(texture_lines, W, H, pen * (1 + 8 * std::max(0.0, style.texture_gap)) + kGridMargin + 1);
    auto too_close = [&](const Vec2& p) {
      return dist.at(p) < texture_clearance_px(sample_nearest(tone_draw, p), style, pen, R) + kGridMargin;
    };
    parallel_for(marks.size(), 512, [&](std::size_t b, std::size_t e, int) {
      for (std::size_t i = b; i < e; ++i) {
        if (!gloss.keep[i]) continue;
        if (dashes.empty()) clipped[i] = too_close(marks[i]);
        else clipped[i] = std::any_of(dashes[i].points.begin(), dashes[i].points.end(), too_close);
      }
    });
  }
  std::vector<bool> kept(marks.size());
  for (std::size_t i = 0; i < marks.size(); ++i) {
    kept[i] = gloss.keep[i] && !clipped[i];
    stats.clipped_by_texture += clipped[i] ? 1 : 0;
  }
  if (dashes.empty()) {
    for (std::size_t i = 0; i < marks.size(); ++i)
      if (kept[i]) tone_layer.dots.push_back(marks[i]);
    stats.tone_marks = static_cast<int>(tone_layer.dots.size());
  } else {
    tone_layer.strokes = join_dashes(dashes, dash_line, kept);
    stats.tone_marks = static_cast<int>(tone_layer.strokes.size());
  }

  lap("clearance from texture (§5.4)");

  // Demarcation of the highlight (above p_sharp) and the contour, loose and sketchy.
  const SketchyOptions sketchy = sketchy_options(style, mm_px);
  const bool demarcate = style.demarcation == InkStyle::Demarcation::always ||
                         (style.demarcation == InkStyle::Demarcation::automatic && a.sharpness.sharpness > style.p_sharp);
  if (!stages) {  // the rasters no one reads from here on, freed before the contour's own
    tone_draw = {};
    contrast.untextured = {};
    if (!demarcate) contrast.textured = {};
    release_free_memory(static_cast<double>(W) * H);
  }
  std::vector<Polyline> curves;
  if (demarcate && highlights) {
    // The textured highlight's contrast, slightly blurred so that its edge is one curve, not
    // speckle, outlined where half its marks are gone: the middle of the soft band
    // (gloss_swap.h), the hole's visible edge.
    const Image k = gaussian_blur(contrast.textured, std::max(1.0, pen));
    curves = iso_lines(k, style.highlight_threshold * (1 + 0.5 * std::max(0.0, style.highlight_softness)), 4 * pen);
  }
  // A small highlight on a light tone, where too few marks surround it for a hole to read, is
  // outlined whatever the sharpness (unless demarcation is off): a small ring just outside
  // its clear area; where several such areas overlap, one outline round their union.
  if (style.demarcation != InkStyle::Demarcation::never)
    for (Polyline& l : small_highlight_outlines(small, pen)) curves.push_back(std::move(l));
  if (!curves.empty()) {
    for (const Polyline& l : sketchy_strokes(curves, sketchy, sub_seed(style.seed, SeedStream::demarcation))) {
      std::vector<Polyline> pieces;
      split_runs(l.points, pen, [&](const Vec2& p) { return on_object(a.mask, p); }, pieces);
      for (const Polyline& piece : pieces) highlight_layer.strokes.push_back({piece.points, false});
    }
  }
  stats.demarcation = demarcate;
  stats.demarcation_strokes = static_cast<int>(highlight_layer.strokes.size());
  if (style.contour) {
    const std::vector<Polyline> outline = object_and_occluding_contours(a.mask, a.normal, 4 * pen);
    contour_layer.strokes = to_strokes(sketchy_strokes(outline, sketchy, sub_seed(style.seed, SeedStream::contour)));
  }
  stats.contour_strokes = static_cast<int>(contour_layer.strokes.size());
  lap("demarcation + contour (§5.3)");

  if (stages) {
    stages->coverage_target = std::move(coverage);
    stages->highlight = contrast;
    stages->prototypes = prototypes;
    stages->tile_width_px = tile_w;
    stages->tile_height_px = tile_h;
    stages->texture_lines = texture_lines;
    stages->marks = marks;
    stages->mark_dashes = dashes;
    stages->gloss = gloss;
    stages->highlight_seed = highlight_seed;
    stages->clipped = clipped;
    stages->drawing = d;
  }
  if (stats_out) *stats_out = stats;
  stages_done.done();
  return d;
}
}  // namespace

Drawing draw_tone_image(const Image& tone, const InkStyle& style, InkStats* stats, InkStages* stages) {
  const int W = tone.width(), H = tone.height();
  Abstraction a;
  a.tone = Image::gray(W, H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) {
      const float t = tone.at(x, y);
      a.tone.at(x, y) = std::isfinite(t) ? std::clamp(t, 0.0f, 1.0f) : 1.0f;
    }
  a.specular_textured = Image::gray(W, H);
  a.specular_untextured = Image::gray(W, H);
  a.mask = Image::gray(W, H, 1.0f);
  a.normal = Image(W, H, {"X", "Y", "Z"});
  std::fill(a.normal.plane(2), a.normal.plane(2) + a.normal.pixel_count(), 1.0f);
  a.uv = Image(W, H, {"U", "V"});
  a.inputs.view_width = W;
  a.inputs.view_height = H;
  InkStyle s = style;
  s.texture = false;
  s.gloss = InkStyle::GlossMethod::none;
  s.demarcation = InkStyle::Demarcation::never;
  s.contour = false;
  return stages ? draw_ink(a, s, stats, stages) : draw_ink_releasing_maps(a, s, stats);
}

nlohmann::json ink_stats_json(const InkStats& s) {
  return {{"resolution_px", s.resolution_px},     {"pen_width_px", s.pen_width_px},
          {"specular_sharpness", s.specular_sharpness}, {"specular_contrast", s.specular_contrast},
          {"texture_scale", s.texture_scale},     {"omega_length_px", s.omega_length_px},
          {"omega_warp_px", s.omega_warp_px},     {"prototype_lines", s.prototype_lines},
          {"texture_marks", s.texture_marks},     {"texture_dropped_prototypes", s.texture_dropped_prototypes},
          {"texture_claim", s.texture_claim},     {"texture_coverage", s.texture_coverage},
          {"initial_tone_marks", s.initial_tone_marks},
          {"highlight_marks", s.highlight_marks}, {"small_highlights", s.small_highlights}, {"swaps", s.swaps},
          {"clipped_by_texture", s.clipped_by_texture}, {"tone_marks", s.tone_marks},
          {"demarcation", s.demarcation},         {"demarcation_strokes", s.demarcation_strokes},
          {"contour_strokes", s.contour_strokes}};
}

}  // namespace inkmat
