// Highlight measures (highlight_quality.h): photoreal highlight regions, the drawn highlight,
// and how they match.
#include <inkmat/reports/highlight_quality.h>

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include <inkmat/core/error.h>
#include <inkmat/ink/highlight.h>
#include <inkmat/reports/quality.h>

namespace inkmat {

namespace {

bool on(const Image& mask, int x, int y) { return mask.empty() || mask.at(x, y) >= 0.5f; }

// Euclidean distance (px) from each pixel to the nearest set pixel of `set` (255 where set).
cv::Mat distance_to(const cv::Mat& set) {
  cv::Mat free_space;
  cv::compare(set, 0, free_space, cv::CMP_EQ);  // 255 where not set: distanceTransform's non-zero
  cv::Mat dist;
  cv::distanceTransform(free_space, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  return dist;
}

cv::Mat points_image(const std::vector<Vec2>& pts, int w, int h) {
  cv::Mat m(h, w, CV_8U, cv::Scalar(0));
  for (const Vec2& p : pts) {
    const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
    if (x >= 0 && y >= 0 && x < w && y < h) m.at<unsigned char>(y, x) = 255;
  }
  return m;
}

}  // namespace

HighlightRegions photoreal_highlights(const Image& luminance, const Image& mask, int window_px, double excess,
                                      int min_area_px, const Image& specular) {
  const int w = luminance.width(), h = luminance.height();
  INKMAT_CHECK(mask.empty() || (mask.width() == w && mask.height() == h), "mask and luminance differ in size");
  INKMAT_CHECK(specular.empty() || (specular.width() == w && specular.height() == h), "specular and luminance differ in size");
  HighlightRegions r;
  r.width = w;
  r.height = h;
  r.label.assign(static_cast<std::size_t>(w) * h, 0);
  if (w == 0 || h == 0) return r;
  // The object less its outermost 2 px: a supersampled photoreal pixel on the silhouette mixes
  // in the backdrop behind it, which is not the object's brightness.
  Image inner = distance_to_edge(mask, w, h);
  for (std::size_t i = 0; i < inner.pixel_count(); ++i) inner.data()[i] = inner.data()[i] > 2.0f ? 1.0f : 0.0f;
  const Image median = object_median(luminance, inner, std::max(3, window_px | 1));
  cv::Mat bright(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!on(inner, x, y)) continue;
      const float v = luminance.at(x, y);
      const double linear = std::isfinite(v) ? std::max(0.0, static_cast<double>(v)) : 0.0;
      const double e = linear - static_cast<double>(median.at(x, y));
      if (!specular.empty() && !(static_cast<double>(specular.at(x, y)) >= std::max(excess, e))) continue;
      if (e > r.brightest_excess) r.brightest_excess = e, r.brightest_x = x, r.brightest_y = y;
      if (e >= excess) bright.at<unsigned char>(y, x) = 255;
    }
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(bright, labels, stats, centroids, 8, CV_32S);
  std::vector<int> remap(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) >= min_area_px) {
      r.area_px.push_back(stats.at<int>(i, cv::CC_STAT_AREA));
      remap[static_cast<std::size_t>(i)] = r.count();
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) r.label[static_cast<std::size_t>(y) * w + x] = remap[static_cast<std::size_t>(labels.at<int>(y, x))];
  return r;
}

DrawnHighlight drawn_highlight(const InkStages& stages, const Drawing& drawing, const Image& mask, double pen_px,
                               double reach_px, double close_px) {
  const int w = drawing.width, h = drawing.height;
  DrawnHighlight d;
  d.holes = Image::gray(w, h);
  d.enclosed = Image::gray(w, h);
  d.either = Image::gray(w, h);
  if (w == 0 || h == 0) return d;

  // Paper holes: nearer a removed mark than any other placed mark.
  std::vector<Vec2> removed, others;
  const std::vector<bool>& keep = stages.gloss.keep;
  for (std::size_t i = 0; i < stages.marks.size(); ++i)
    (i < keep.size() && !keep[i] ? removed : others).push_back(stages.marks[i]);
  if (!removed.empty()) {
    const cv::Mat to_removed = distance_to(points_image(removed, w, h));
    const cv::Mat to_others = others.empty() ? cv::Mat(h, w, CV_32F, cv::Scalar(1e9)) : distance_to(points_image(others, w, h));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float dr = to_removed.at<float>(y, x), dk = to_others.at<float>(y, x);
        if (on(mask, x, y) && dr < dk && static_cast<double>(dr) <= reach_px) d.holes.at(x, y) = 1;
      }
  }

  // Enclosed by the demarcation: free pixels the outside of the object cannot reach.
  std::vector<Polyline> strokes;
  for (const DrawingLayer& l : drawing.layers)
    if (l.id == "highlight")
      for (const Polyline& s : l.strokes) strokes.push_back({s.points, s.closed});
  if (!strokes.empty()) {
    const Image ink = rasterize_strokes(strokes, pen_px + 2 * close_px, w, h);
    cv::Mat free_space(h, w, CV_8U, cv::Scalar(0));
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (ink.at(x, y) < 0.5f) free_space.at<unsigned char>(y, x) = 255;
    cv::Mat labels;
    const int n = cv::connectedComponents(free_space, labels, 4, CV_32S);
    std::vector<bool> outside(static_cast<std::size_t>(n), false);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (!on(mask, x, y) || x == 0 || y == 0 || x == w - 1 || y == h - 1)
          outside[static_cast<std::size_t>(labels.at<int>(y, x))] = true;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int l = labels.at<int>(y, x);
        if (l > 0 && !outside[static_cast<std::size_t>(l)]) d.enclosed.at(x, y) = 1;
      }
  }
  for (std::size_t i = 0; i < d.either.pixel_count(); ++i)
    d.either.data()[i] = std::max(d.holes.data()[i], d.enclosed.data()[i]);
  return d;
}

HighlightMatch match_highlights(const HighlightRegions& photoreal, const DrawnHighlight& drawn, const Image& mask,
                                double near_px) {
  const int w = photoreal.width, h = photoreal.height;
  INKMAT_CHECK(drawn.either.width() == w && drawn.either.height() == h, "drawn highlight and photoreal differ in size");
  HighlightMatch m;
  m.photoreal_regions = photoreal.count();
  cv::Mat drawn_set(h, w, CV_8U, cv::Scalar(0)), photo_set(h, w, CV_8U, cv::Scalar(0));
  double area = 0, holes = 0, enclosed = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (drawn.either.at(x, y) > 0.5f) drawn_set.at<unsigned char>(y, x) = 255;
      if (photoreal.label[static_cast<std::size_t>(y) * w + x] > 0) photo_set.at<unsigned char>(y, x) = 255;
      if (!on(mask, x, y)) continue;
      area += 1;
      holes += drawn.holes.at(x, y) > 0.5f ? 1 : 0;
      enclosed += drawn.enclosed.at(x, y) > 0.5f ? 1 : 0;
    }
  m.hole_fraction = area > 0 ? holes / area : 0;
  m.enclosed_fraction = area > 0 ? enclosed / area : 0;
  const cv::Mat to_drawn = distance_to(drawn_set), to_photo = distance_to(photo_set);
  std::vector<bool> found(static_cast<std::size_t>(m.photoreal_regions), false);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int l = photoreal.label[static_cast<std::size_t>(y) * w + x];
      if (l > 0 && static_cast<double>(to_drawn.at<float>(y, x)) <= near_px) found[static_cast<std::size_t>(l - 1)] = true;
      if (drawn_set.at<unsigned char>(y, x)) {
        m.drawn_px += 1;
        if (static_cast<double>(to_photo.at<float>(y, x)) <= near_px) m.drawn_near_px += 1;
      }
    }
  m.found_regions = static_cast<int>(std::count(found.begin(), found.end(), true));
  if (photoreal.brightest_x >= 0)
    m.brightest_drawn = static_cast<double>(to_drawn.at<float>(photoreal.brightest_y, photoreal.brightest_x)) <= near_px;
  m.recall = m.photoreal_regions > 0 ? static_cast<double>(m.found_regions) / m.photoreal_regions : 1;
  m.precision = m.drawn_px > 0 ? m.drawn_near_px / m.drawn_px : 1;
  return m;
}

}  // namespace inkmat
