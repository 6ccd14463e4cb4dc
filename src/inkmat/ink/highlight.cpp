// The highlight's local contrast and its small regions (highlight.h).
#include <inkmat/ink/highlight.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>

#include <opencv2/imgproc.hpp>

#include <inkmat/core/error.h>
#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

// The background window, as a fraction of R (highlight.h).
constexpr double kBackgroundWindow = 0.12;
// Specular (exposed luminance) below which a pixel is the surface round a highlight.
constexpr double kSurfaceBelow = 0.05;
// How near the object's edge (a fraction of R) an island of specular reaches it.
constexpr double kEdgeNear = 0.02;

bool on(const Image& mask, int x, int y) { return mask.empty() || mask.at(x, y) >= 0.5f; }

// Values >= 0 to 8 bits through v / (1 + v): a median commutes with a monotone map, so the
// median of the codes is the code of the median, and the step stays under 0.01 up to v = 0.6
// (against a threshold of about 0.1), growing where a highlight's own peak lies.
unsigned char encode(float v) {
  const double u = std::isfinite(v) && v > 0 ? static_cast<double>(v) : 0.0;
  return static_cast<unsigned char>(std::lround(255 * u / (1 + u)));
}
float decode(double code) {
  const double q = std::min(code / 255, 254.5 / 255);
  return static_cast<float>(q / (1 - q));
}

// The median of `values` on `mask` over a square window of `window_px`. It is taken on a copy
// shrunk by f (the window there about 31 px: a background needs no finer grid), each block the
// mean of its masked pixels, the blocks with none filled with the nearest block that has some
// (breadth-first over 4-neighbours, so that neither the world off the object nor a left-out
// island drags the median), encoded to 8 bits (encode), and brought back by bilinear
// interpolation, decoded.
// `value(x, y)` and `included(x, y)` are read per pixel (no image of the values is needed);
// the result is written into `out` (w x h, one channel).
template <class Value, class Included>
void masked_median(int w, int h, const Value& value, const Included& included, double window_px, Image& out) {
  const int f = std::max(1, static_cast<int>(std::floor(window_px / 31)));
  const int sw = std::max(1, w / f), sh = std::max(1, h / f);
  std::vector<double> sum(static_cast<std::size_t>(sw) * sh, 0.0), weight(sum.size(), 0.0);
  for (int y = 0; y < h; ++y) {
    const int by = std::min(sh - 1, y / f);
    for (int x = 0; x < w; ++x) {
      if (!included(x, y)) continue;
      const float v = value(x, y);
      const std::size_t j = static_cast<std::size_t>(by) * sw + std::min(sw - 1, x / f);
      sum[j] += std::isfinite(v) ? std::max(0.0, static_cast<double>(v)) : 0.0;
      weight[j] += 1;
    }
  }
  cv::Mat small(sh, sw, CV_8U, cv::Scalar(0));
  std::vector<char> done(sum.size(), 0);
  std::deque<int> queue;
  for (int y = 0; y < sh; ++y)
    for (int x = 0; x < sw; ++x) {
      const std::size_t j = static_cast<std::size_t>(y) * sw + x;
      if (!(weight[j] > 0)) continue;
      small.at<unsigned char>(y, x) = encode(static_cast<float>(sum[j] / weight[j]));
      done[j] = 1;
      queue.push_back(y * sw + x);
    }
  while (!queue.empty()) {
    const int i = queue.front();
    queue.pop_front();
    const int x = i % sw, y = i / sw;
    const unsigned char v = small.at<unsigned char>(y, x);
    const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
    for (int k = 0; k < 4; ++k) {
      if (nx[k] < 0 || ny[k] < 0 || nx[k] >= sw || ny[k] >= sh) continue;
      const std::size_t j = static_cast<std::size_t>(ny[k]) * sw + nx[k];
      if (done[j]) continue;
      done[j] = 1;
      small.at<unsigned char>(ny[k], nx[k]) = v;
      queue.push_back(ny[k] * sw + nx[k]);
    }
  }
  const int k = std::max(3, static_cast<int>(std::lround(window_px / f)) | 1);
  cv::Mat med;
  cv::medianBlur(small, med, k);
  cv::Mat decoded(sh, sw, CV_32F);
  for (int y = 0; y < sh; ++y)
    for (int x = 0; x < sw; ++x) decoded.at<float>(y, x) = decode(med.at<unsigned char>(y, x));
  if (out.width() != w || out.height() != h || out.channels() != 1) out = Image::gray(w, h);
  cv::Mat into(h, w, CV_32F, out.data().data());
  if (f > 1) cv::resize(decoded, into, cv::Size(w, h), 0, 0, cv::INTER_LINEAR);
  else decoded.copyTo(into);
  INKMAT_CHECK(into.data == reinterpret_cast<unsigned char*>(out.data().data()), "median written in place");
}

}  // namespace

Image distance_to_edge(const Image& mask, int w, int h) {
  Image out = Image::gray(w, h);
  if (w == 0 || h == 0) return out;
  cv::Mat object(h + 2, w + 2, CV_8U, cv::Scalar(0)), dist;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (on(mask, x, y)) object.at<unsigned char>(y + 1, x + 1) = 255;
  cv::distanceTransform(object, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = dist.at<float>(y + 1, x + 1);
  return out;
}

bool farther_from_edge(const Image& mask, int w, int h, int x, int y, double limit_px) {
  if (x < 0 || y < 0 || x >= w || y >= h || !on(mask, x, y)) return 0 > limit_px;
  if (!(limit_px >= 0)) return true;  // an object pixel is at least 1 from the edge
  // The nearest off-object pixel centre within the square of half-width R (pixels beyond the
  // view are off): if there is none, every one is more than R > limit away; if there is, one
  // outside the square is more than R away, so only a nearer one can answer no.
  const int R = static_cast<int>(std::min<double>(std::ceil(limit_px) + 1, std::max(w, h) + 1.0));
  std::int64_t best = -1;
  for (int yy = y - R; yy <= y + R; ++yy)
    for (int xx = x - R; xx <= x + R; ++xx) {
      const bool off = xx < 0 || yy < 0 || xx >= w || yy >= h || !on(mask, xx, yy);
      if (!off) continue;
      const std::int64_t dx = xx - x, dy = yy - y, d2 = dx * dx + dy * dy;
      if (best < 0 || d2 < best) best = d2;
    }
  if (best < 0) return true;
  // As the transform (DIST_MASK_PRECISE) gives it: the float root of the squared distance.
  return static_cast<double>(std::sqrt(static_cast<float>(best))) > limit_px;
}

Image object_median(const Image& values, const Image& mask, double window_px) {
  const int w = values.width(), h = values.height();
  Image out = Image::gray(w, h);
  if (w == 0 || h == 0) return out;
  masked_median(w, h, [&](int x, int y) { return values.at(x, y); }, [&](int x, int y) { return on(mask, x, y); },
                window_px, out);
  return out;
}

HighlightContrast highlight_contrast(const Image& diffuse_tone, const Image& specular_untextured,
                                     const Image& specular_textured, const Image& mask, double resolution_px) {
  const int w = diffuse_tone.width(), h = diffuse_tone.height();
  INKMAT_CHECK(specular_untextured.width() == w && specular_untextured.height() == h &&
                   specular_textured.width() == w && specular_textured.height() == h &&
                   (mask.empty() || (mask.width() == w && mask.height() == h)),
               "highlight maps differ in size");
  HighlightContrast c;
  if (w == 0 || h == 0) {
    c.untextured = c.textured = Image::gray(w, h);
    return c;
  }
  // The buffers are made as late and freed as early as they can be: this runs beside the
  // whole abstraction of a view (docs/BENCHMARKS.md, "Memory").
  auto shown = [&](const Image& s, int x, int y) {
    const double v = static_cast<double>(diffuse_tone.at(x, y)) + std::max(0.0, static_cast<double>(s.at(x, y)));
    return std::isfinite(v) ? std::max(0.0, v) : 0.0;
  };
  const double R = std::max(1.0, resolution_px);
  // Two backgrounds: the plain median of L, and the median of the surface round a highlight,
  // where the specular adds little (pixels whose specular reaches kSurfaceBelow are left out and
  // filled from the surface round them). A highlight wider than half the window (a window's
  // reflection, flat inside) raises its own plain median and comes out hollow, so inside each
  // island of specular the surface surrounds (not touching the object's edge) the surface's
  // median is the background. A specular that reaches the edge is not an island: a sheen along
  // a rim, or a mirror whose reflection is all of it, keeps the plain median.
  const auto surface = [&](int x, int y) {
    return on(mask, x, y) && static_cast<double>(specular_untextured.at(x, y)) < kSurfaceBelow;
  };
  // The specular pixels (the islands' pixels) and their bounding box.
  cv::Mat specular(h, w, CV_8U, cv::Scalar(0));
  int bx0 = w, by0 = h, bx1 = -1, by1 = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (on(mask, x, y) && !surface(x, y)) {
        specular.at<unsigned char>(y, x) = 255;
        bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y), by1 = std::max(by1, y);
      }
  // Near the edge: within kEdgeNear x R of it (a grazing lobe may fade in the last pixels
  // before the silhouette), by distance_to_edge's distances: the image's edge counts as the
  // object's. Only the islands' pixels ask, so the transform is taken over their bounding box
  // widened by more than that distance, zero round it: an edge within reach of an island lies
  // inside, and the frame is farther than reach from every island pixel, so each answer is
  // the whole view's.
  cv::Mat near_edge(h, w, CV_8U, cv::Scalar(0));
  if (bx1 >= 0) {
    const int reach = static_cast<int>(std::ceil(kEdgeNear * R)) + 2;
    const int cx0 = std::max(0, bx0 - reach), cy0 = std::max(0, by0 - reach);
    const int cx1 = std::min(w - 1, bx1 + reach), cy1 = std::min(h - 1, by1 + reach);
    cv::Mat object(cy1 - cy0 + 3, cx1 - cx0 + 3, CV_8U, cv::Scalar(0)), to_edge;
    for (int y = cy0; y <= cy1; ++y)
      for (int x = cx0; x <= cx1; ++x)
        if (on(mask, x, y)) object.at<unsigned char>(y - cy0 + 1, x - cx0 + 1) = 255;
    cv::distanceTransform(object, to_edge, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    object.release();
    for (int y = by0; y <= by1; ++y)
      for (int x = bx0; x <= bx1; ++x)
        if (specular.at<unsigned char>(y, x) &&
            static_cast<double>(to_edge.at<float>(y - cy0 + 1, x - cx0 + 1)) <= kEdgeNear * R)
          near_edge.at<unsigned char>(y, x) = 1;
  }
  cv::Mat islands;
  const int n = cv::connectedComponents(specular, islands, 8, CV_32S);
  specular.release();
  // An island reaching the edge is open.
  std::vector<char> open(static_cast<std::size_t>(n), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const int l = islands.at<int>(y, x); l > 0 && near_edge.at<unsigned char>(y, x)) open[static_cast<std::size_t>(l)] = 1;
  near_edge.release();
  // The islands the surface surrounds, as one byte a pixel (the labels are four).
  const bool any_closed = std::any_of(open.begin() + 1, open.end(), [](char o) { return !o; });
  cv::Mat closed;
  if (any_closed) {
    closed = cv::Mat(h, w, CV_8U, cv::Scalar(0));
    parallel_for_rows(h, 64, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < w; ++x)
          if (const int l = islands.at<int>(y, x); l > 0 && !open[static_cast<std::size_t>(l)]) closed.at<unsigned char>(y, x) = 1;
    });
  }
  islands.release();
  const double window = kBackgroundWindow * R;
  const auto L = [&](int x, int y) { return static_cast<float>(shown(specular_untextured, x, y)); };
  // The background B, then K in place of it: c.untextured holds B until the last loop. The
  // surface's median is needed inside the closed islands only: taken there and freed before
  // the plain median is made.
  std::vector<float> surface_median;  // at the closed islands' pixels, in row order
  if (any_closed) {
    Image on_surface;
    masked_median(w, h, L, surface, window, on_surface);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (closed.at<unsigned char>(y, x)) surface_median.push_back(on_surface.at(x, y));
  }
  Image& median = c.untextured;
  masked_median(w, h, L, [&](int x, int y) { return on(mask, x, y); }, window, median);
  if (any_closed) {
    std::size_t k = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (closed.at<unsigned char>(y, x)) median.at(x, y) = surface_median[k++];
  }
  closed.release();
  std::vector<float>().swap(surface_median);
  c.textured = Image::gray(w, h);
  parallel_for_rows(h, 64, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        if (!on(mask, x, y)) {
          median.at(x, y) = 0;
          continue;
        }
        const double B = median.at(x, y);
        const double Su = std::max(0.0, static_cast<double>(specular_untextured.at(x, y)));
        const double St = std::max(0.0, static_cast<double>(specular_textured.at(x, y)));
        const double Lu = shown(specular_untextured, x, y), Lt = shown(specular_textured, x, y);
        c.untextured.at(x, y) = static_cast<float>(std::min(Lu - B, Su));
        c.textured.at(x, y) = static_cast<float>(std::min(Lt - B, St));
      }
  });
  return c;
}

std::vector<ContrastRegion> contrast_regions(const Image& contrast, const Image& mask, double threshold) {
  const int w = contrast.width(), h = contrast.height();
  std::vector<ContrastRegion> out;
  if (w == 0 || h == 0) return out;
  cv::Mat above(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (on(mask, x, y) && static_cast<double>(contrast.at(x, y)) >= threshold) above.at<unsigned char>(y, x) = 255;
  cv::Mat labels;
  const int n = cv::connectedComponents(above, labels, 8, CV_32S);
  out.resize(static_cast<std::size_t>(std::max(0, n - 1)));
  for (ContrastRegion& r : out) r.peak_contrast = -1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = labels.at<int>(y, x);
      if (l <= 0) continue;
      ContrastRegion& r = out[static_cast<std::size_t>(l - 1)];
      ++r.area_px;
      if (static_cast<double>(contrast.at(x, y)) > r.peak_contrast) {
        r.peak_contrast = contrast.at(x, y);
        r.peak = {x + 0.5, y + 0.5};
      }
    }
  return out;
}

std::vector<SmallHighlight> small_highlights(const Image& contrast_untextured, const Image& diffuse_tone,
                                             const Image& mask, double threshold,
                                             const std::function<double(double)>& spacing_px) {
  std::vector<SmallHighlight> out;
  const int w = contrast_untextured.width(), h = contrast_untextured.height();
  if (w == 0 || h == 0) return out;
  const double edge = kEdgeNear * std::max(w, h);
  for (const ContrastRegion& r : contrast_regions(contrast_untextured, mask, kSmallFrom * threshold)) {
    const int x = static_cast<int>(r.peak.x), y = static_cast<int>(r.peak.y);
    if (r.peak_contrast < kSmallPeakAbove * threshold || !farther_from_edge(mask, w, h, x, y, edge)) continue;
    const double coverage = 1 - std::clamp(static_cast<double>(diffuse_tone.at(x, y)), 0.0, 1.0);
    const double s = spacing_px(coverage);
    if (!(s > 0) || !std::isfinite(s)) continue;
    if (r.area_px >= kPi * 4 * s * s) continue;
    SmallHighlight hl;
    hl.peak = r.peak;
    hl.peak_contrast = r.peak_contrast;
    hl.area_px = r.area_px;
    hl.clear_radius_px = s;
    hl.outline = coverage < kOutlineBelowCoverage;
    out.push_back(hl);
  }
  return out;
}

std::vector<Polyline> small_highlight_outlines(const std::vector<SmallHighlight>& small, double pen_px) {
  struct Disk {
    Vec2 centre;
    double radius;
  };
  // Clear areas that overlap form one group; groups within two mark spacings of each other
  // form one patch. A patch of three groups or more (a weave's bumps each catching the sun) reads
  // as a highlight by its holes alone, where rings round each would read as rivets: only the
  // other patches are outlined.
  const std::size_t n_all = small.size();
  const auto reach = [&](std::size_t i) { return small[i].clear_radius_px + 0.5 * pen_px; };
  const auto find_root = [](std::vector<std::size_t>& parent, std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<std::size_t> group(n_all), patch(n_all);
  for (std::size_t i = 0; i < n_all; ++i) group[i] = patch[i] = i;
  for (std::size_t i = 0; i < n_all; ++i)
    for (std::size_t j = i + 1; j < n_all; ++j) {
      const double d = length(small[i].peak - small[j].peak);
      if (d < reach(i) + reach(j)) group[find_root(group, j)] = find_root(group, i);
      if (d < reach(i) + reach(j) + small[i].clear_radius_px + small[j].clear_radius_px)
        patch[find_root(patch, j)] = find_root(patch, i);
    }
  std::vector<std::vector<std::size_t>> groups_in_patch(n_all);
  for (std::size_t i = 0; i < n_all; ++i) {
    std::vector<std::size_t>& g = groups_in_patch[find_root(patch, i)];
    if (std::find(g.begin(), g.end(), find_root(group, i)) == g.end()) g.push_back(find_root(group, i));
  }
  std::vector<Disk> disks;
  for (std::size_t i = 0; i < n_all; ++i)
    if (small[i].outline && groups_in_patch[find_root(patch, i)].size() < 3) disks.push_back({small[i].peak, reach(i)});
  const double step = pen_px > 0 ? pen_px : 1;
  // Whether a point of disk i's circle lies inside another disk (of two equal disks, the
  // first one's circle is drawn).
  const auto covered = [&](std::size_t i, const Vec2& p) {
    for (std::size_t j = 0; j < disks.size(); ++j) {
      if (j == i) continue;
      const bool same = length(disks[j].centre - disks[i].centre) < 1e-9 && std::abs(disks[j].radius - disks[i].radius) < 1e-9;
      if (same ? j < i : length(p - disks[j].centre) < disks[j].radius) return true;
    }
    return false;
  };
  std::vector<Polyline> outlines, arcs;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const Disk& d = disks[i];
    const int n = std::max(12, static_cast<int>(std::ceil(2 * kPi * d.radius / step)));
    const auto at = [&](double t) { return d.centre + Vec2{d.radius * std::cos(t), d.radius * std::sin(t)}; };
    std::vector<Vec2> points(static_cast<std::size_t>(n));
    std::vector<bool> hidden(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      points[static_cast<std::size_t>(k)] = at(2 * kPi * k / n);
      hidden[static_cast<std::size_t>(k)] = covered(i, points[static_cast<std::size_t>(k)]);
    }
    const auto first_hidden = std::find(hidden.begin(), hidden.end(), true);
    if (first_hidden == hidden.end()) {  // the whole ring
      Polyline ring;
      ring.closed = true;
      ring.points = std::move(points);
      outlines.push_back(std::move(ring));
      continue;
    }
    // Where the circle passes into another disk, between samples at angles a (outside) and b
    // (inside), or out of it: by bisection, to well under a pixel.
    const auto crossing = [&](double a, double b) {
      for (int it = 0; it < 30; ++it) {
        const double m = 0.5 * (a + b);
        (covered(i, at(m)) ? b : a) = m;
      }
      return at(0.5 * (a + b));
    };
    // Runs of visible samples, starting after the first hidden one (so none wraps round).
    const int start = static_cast<int>(first_hidden - hidden.begin());
    Polyline arc;
    for (int s = 1; s <= n; ++s) {
      const int k = (start + s) % n, prev = (start + s - 1) % n;
      const double tk = 2 * kPi * (start + s) / n, tp = 2 * kPi * (start + s - 1) / n;
      const bool vis = !hidden[static_cast<std::size_t>(k)], prev_vis = !hidden[static_cast<std::size_t>(prev)];
      if (vis && !prev_vis) arc.points = {crossing(tk, tp)};
      if (vis) arc.points.push_back(points[static_cast<std::size_t>(k)]);
      if (!vis && prev_vis) {
        arc.points.push_back(crossing(tp, tk));
        arcs.push_back(std::move(arc));
        arc = {};
      }
    }
  }
  // The arcs, each counter-clockwise on its circle, chain into the union's closed outlines:
  // where one ends on another circle, the next begins (to bisection's precision).
  std::vector<bool> used(arcs.size(), false);
  for (std::size_t first = 0; first < arcs.size(); ++first) {
    if (used[first]) continue;
    used[first] = true;
    Polyline loop = std::move(arcs[first]);
    const Vec2 start = loop.points.front();
    for (;;) {
      if (loop.points.size() > 2 && length(loop.points.back() - start) < 1e-3 * step) {
        loop.points.pop_back();
        loop.closed = true;
        break;
      }
      std::size_t next = arcs.size();
      for (std::size_t j = 0; j < arcs.size(); ++j)
        if (!used[j] && length(arcs[j].points.front() - loop.points.back()) < 1e-3 * step) next = j;
      if (next == arcs.size()) break;  // (not expected: an open piece of outline)
      used[next] = true;
      loop.points.insert(loop.points.end(), arcs[next].points.begin() + 1, arcs[next].points.end());
    }
    // A hole in the union (a loop the other way round: negative area) smaller than a disk of
    // two pens would show as a dot inside the highlight, not as paper that keeps its marks.
    double twice_area = 0;
    for (std::size_t k = 0; k < loop.points.size(); ++k) {
      const Vec2 &p = loop.points[k], &q = loop.points[(k + 1) % loop.points.size()];
      twice_area += p.x * q.y - q.x * p.y;
    }
    if (loop.closed && twice_area < 0 && -0.5 * twice_area < kPi * 4 * step * step) continue;
    outlines.push_back(std::move(loop));
  }
  return outlines;
}

}  // namespace inkmat
