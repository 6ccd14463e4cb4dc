// Measures of hatched drawings against their target (hatch_quality.h): tone error of the
// blurred coverage, the staircase energy, line ends binned by tone, blobs; the orientation
// histogram of the lines, their angle to a direction field and to their neighbours (a uniform
// grid of segments for the nearest-point search). Per-pixel sums are kept per row and added in
// row order, so that no result depends on the thread count.
#include <inkmat/reports/hatch_quality.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/parallel.h>
#include <inkmat/reports/quality.h>

namespace inkmat {

namespace {

constexpr int kRowsPerTile = 16;
constexpr int kToneBands = 50;  // bands of 0.02 in tone

bool is_finite_point(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The segments rasterize_strokes draws: consecutive points both finite, and the closing one of
// a closed line of more than two points. f(a, b) per segment.
template <typename F>
void for_each_segment(const Polyline& line, F&& f) {
  const std::vector<Vec2>& p = line.points;
  for (std::size_t i = 0; i + 1 < p.size(); ++i)
    if (is_finite_point(p[i]) && is_finite_point(p[i + 1])) f(p[i], p[i + 1]);
  if (line.closed && p.size() > 2 && is_finite_point(p.back()) && is_finite_point(p.front())) f(p.back(), p.front());
}

// The pixel (x, y) under point p, false when p lies outside the w x h image.
bool pixel_under(const Vec2& p, int w, int h, int* x, int* y) {
  if (!(p.x >= 0 && p.x < w && p.y >= 0 && p.y < h)) return false;
  *x = std::min(w - 1, static_cast<int>(p.x));
  *y = std::min(h - 1, static_cast<int>(p.y));
  return true;
}

// The angle in [0, pi/2] between two undirected lines along u and v.
double axial_angle(const Vec2& u, const Vec2& v) {
  return std::atan2(std::abs(u.x * v.y - u.y * v.x), std::abs(u.x * v.x + u.y * v.y));
}

// Quantile q of `values` (reordered), linear between order statistics (position q (n - 1)).
double quantile_of(std::vector<double>& values, double q) {
  if (values.empty()) return 0;
  q = std::isfinite(q) ? std::clamp(q, 0.0, 1.0) : 0.5;
  const double pos = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
  const double v_lo = values[lo];
  if (lo + 1 >= values.size()) return v_lo;
  const double v_hi = *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(lo) + 1, values.end());
  return v_lo + (pos - static_cast<double>(lo)) * (v_hi - v_lo);
}

// Per pixel, the distance from its centre to the object's edge (pixels outside the image
// count as off the object): the Euclidean distance to the nearest off-object pixel centre less
// half a pixel; 0 off the object.
std::vector<float> edge_distance(const std::vector<std::uint8_t>& object, int w, int h) {
  cv::Mat src(h + 2, w + 2, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    std::uint8_t* row = src.ptr<std::uint8_t>(y + 1) + 1;
    for (int x = 0; x < w; ++x) row[x] = object[static_cast<std::size_t>(y) * w + x] ? 1 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  std::vector<float> out(static_cast<std::size_t>(w) * h, 0.0f);
  parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y) {
      const float* row = dist.ptr<float>(y + 1) + 1;
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        out[i] = object[i] ? std::max(0.0f, row[x] - 0.5f) : 0.0f;
      }
    }
  });
  return out;
}

// The tone band (0 .. kToneBands - 1) of a target coverage: tone 1 - coverage, clamped to
// [0, 1], in bands of 0.02, tone 1 in the last band. The tiny offset keeps float coverages
// such as 0.6f (tone 0.39999998) in the band their decimal value names.
int tone_band(float coverage) {
  const double tone = std::clamp(1.0 - static_cast<double>(coverage), 0.0, 1.0);
  return std::min(kToneBands - 1, static_cast<int>(std::floor(tone * kToneBands + 1e-6)));
}

}  // namespace

HatchToneQuality measure_hatch_tone(const std::vector<Polyline>& lines, const Image& target_coverage, const Image& mask,
                                    double pen_px) {
  HatchToneQuality q;
  const int w = target_coverage.width(), h = target_coverage.height();
  if (target_coverage.empty() || !(pen_px > 0) || !std::isfinite(pen_px)) return q;
  const bool whole = mask.empty();
  if (!whole && (mask.width() != w || mask.height() != h)) return q;
  const std::size_t n = target_coverage.pixel_count();

  // The target (channel 0, non-finite values read 0) and the object.
  Image target = Image::gray(w, h);
  std::vector<std::uint8_t> object(n, 0);
  std::vector<std::size_t> row_count(static_cast<std::size_t>(h), 0);
  parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y) {
      std::size_t c = 0;
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const float t = target_coverage.plane(0)[i];
        target.plane(0)[i] = std::isfinite(t) ? t : 0.0f;
        const bool on = whole || mask.plane(0)[i] >= 0.5f;
        object[i] = on ? 1 : 0;
        c += on ? 1 : 0;
      }
      row_count[static_cast<std::size_t>(y)] = c;
    }
  });
  std::size_t count = 0;
  for (std::size_t c : row_count) count += c;
  if (count == 0) return q;
  const double area = static_cast<double>(count);
  const Image drawn = rasterize_strokes(lines, pen_px, w, h);

  // Tone error at sigma 2.5 pens, blobs at sigma 2 pens, ink over the object.
  {
    const Image d25 = gaussian_blur(drawn, 2.5 * pen_px), t25 = gaussian_blur(target, 2.5 * pen_px);
    const Image d2 = gaussian_blur(drawn, 2 * pen_px), t2 = gaussian_blur(target, 2 * pen_px);
    struct Row {
      double abs_error = 0, ink_drawn = 0, ink_target = 0;
      std::size_t blobs = 0;
    };
    std::vector<Row> rows(static_cast<std::size_t>(h));
    std::vector<double> error(n, -1.0);  // -1 off the object
    parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y) {
        Row r;
        for (int x = 0; x < w; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          if (!object[i]) continue;
          const double e = std::abs(static_cast<double>(d25.plane(0)[i]) - static_cast<double>(t25.plane(0)[i]));
          error[i] = e;
          r.abs_error += e;
          r.ink_drawn += static_cast<double>(drawn.plane(0)[i]);
          r.ink_target += static_cast<double>(target.plane(0)[i]);
          r.blobs += (d2.plane(0)[i] > 0.95f && t2.plane(0)[i] <= 0.95f) ? 1 : 0;
        }
        rows[static_cast<std::size_t>(y)] = r;
      }
    });
    Row sum;
    for (const Row& r : rows) {
      sum.abs_error += r.abs_error;
      sum.ink_drawn += r.ink_drawn;
      sum.ink_target += r.ink_target;
      sum.blobs += r.blobs;
    }
    q.mae = sum.abs_error / area;
    q.blob_fraction = static_cast<double>(sum.blobs) / area;
    q.ink_ratio = sum.ink_target > 0 ? sum.ink_drawn / sum.ink_target : 0;
    error.erase(std::remove(error.begin(), error.end(), -1.0), error.end());
    q.p95 = quantile_of(error, 0.95);
  }

  const std::vector<float> dist = edge_distance(object, w, h);

  // Staircase energy at sigma 4 pens over the interior.
  {
    const double sigma = 4 * pen_px;
    Image diff = Image::gray(w, h);
    parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
      for (std::size_t i = static_cast<std::size_t>(y0) * w; i < static_cast<std::size_t>(y1) * w; ++i)
        diff.plane(0)[i] = drawn.plane(0)[i] - target.plane(0)[i];
    });
    const Image e = gaussian_blur(diff, sigma), t = gaussian_blur(target, sigma);
    double inset = 4 * sigma;
    if (std::none_of(dist.begin(), dist.end(), [&](float d) { return static_cast<double>(d) >= inset; })) inset = sigma;
    std::vector<std::pair<double, double>> rows(static_cast<std::size_t>(h), {0.0, 0.0});
    parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
      auto grad2 = [&](const Image& f, int x, int y) {  // central differences, one-sided at the image's border
        const int xl = std::max(0, x - 1), xr = std::min(w - 1, x + 1), yu = std::max(0, y - 1), yd = std::min(h - 1, y + 1);
        const double gx = xr > xl ? (static_cast<double>(f.at(xr, y)) - static_cast<double>(f.at(xl, y))) / (xr - xl) : 0.0;
        const double gy = yd > yu ? (static_cast<double>(f.at(x, yd)) - static_cast<double>(f.at(x, yu))) / (yd - yu) : 0.0;
        return gx * gx + gy * gy;
      };
      for (int y = y0; y < y1; ++y) {
        double num = 0, den = 0;
        for (int x = 0; x < w; ++x) {
          if (!(static_cast<double>(dist[static_cast<std::size_t>(y) * w + x]) >= inset)) continue;
          num += grad2(e, x, y);
          den += grad2(t, x, y);
        }
        rows[static_cast<std::size_t>(y)] = {num, den};
      }
    });
    double num = 0, den = 0;
    for (const auto& [a, b] : rows) num += a, den += b;
    q.staircase_energy_ratio = den > 0 ? num / den : 0;
  }

  // Interior line ends by the tone under them, against the object's area by tone.
  {
    std::vector<std::array<std::size_t, kToneBands>> rows(static_cast<std::size_t>(h));
    parallel_for_rows(h, kRowsPerTile, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y) {
        std::array<std::size_t, kToneBands> r{};
        for (int x = 0; x < w; ++x) {
          const std::size_t i = static_cast<std::size_t>(y) * w + x;
          // The area where ends are counted (below): a band's share of the object's interior.
          if (static_cast<double>(dist[i]) > 2 * pen_px) ++r[static_cast<std::size_t>(tone_band(target.plane(0)[i]))];
        }
        rows[static_cast<std::size_t>(y)] = r;
      }
    });
    std::array<double, kToneBands> area_in{}, ends_in{};
    double interior = 0;
    for (const auto& r : rows)
      for (int b = 0; b < kToneBands; ++b) {
        area_in[static_cast<std::size_t>(b)] += static_cast<double>(r[static_cast<std::size_t>(b)]);
        interior += static_cast<double>(r[static_cast<std::size_t>(b)]);
      }
    int ends = 0;
    auto end_at = [&](const Vec2& p) {
      int x = 0, y = 0;
      if (!pixel_under(p, w, h, &x, &y)) return;
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!(static_cast<double>(dist[i]) > 2 * pen_px)) return;  // off the object, or near its edge
      ++ends;
      ends_in[static_cast<std::size_t>(tone_band(target.plane(0)[i]))] += 1;
    };
    for (const Polyline& line : lines) {
      if (line.closed) continue;
      const auto first = std::find_if(line.points.begin(), line.points.end(), is_finite_point);
      if (first == line.points.end()) continue;
      const auto last = std::find_if(line.points.rbegin(), line.points.rend(), is_finite_point);
      end_at(*first);
      end_at(*last);
    }
    q.interior_ends = ends;
    if (ends > 0 && interior > 0) {
      double worst = 0;
      for (int b = 0; b < kToneBands; ++b) {
        const double area_share = area_in[static_cast<std::size_t>(b)] / interior;
        if (area_share < 0.01) continue;
        worst = std::max(worst, ends_in[static_cast<std::size_t>(b)] / ends / area_share);
      }
      q.worst_end_band_ratio = worst;
    }
  }
  return q;
}

namespace {

// Each segment of finite, positive length, with its direction, length and the pixel under its
// midpoint (-1, -1 when `image` is empty); with an image, segments whose midpoint lies off it
// are skipped.
template <typename F>
void for_each_measured_segment(const Polyline& line, const Image& image, F&& f) {
  for_each_segment(line, [&](const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double len = length(d);
    if (!(len > 0) || !std::isfinite(len)) return;
    int x = -1, y = -1;
    if (!image.empty() && !pixel_under((a + b) * 0.5, image.width(), image.height(), &x, &y)) return;
    f(d, len, x, y);
  });
}

}  // namespace

std::vector<double> line_orientation_peaks(const std::vector<Polyline>& lines, const Image& region, double min_share) {
  constexpr int kBins = 180;  // 1 degree, centres at whole degrees
  constexpr int kHold = 10;   // +-10 degrees
  std::array<double, kBins> hist{};
  double total = 0;
  for (const Polyline& line : lines)
    for_each_measured_segment(line, region, [&](const Vec2& d, double len, int x, int y) {
      if (!region.empty() && !(region.at(x, y) >= 0.5f)) return;
      double deg = std::fmod(std::atan2(d.y, d.x) * (180 / kPi), 180.0);
      if (deg < 0) deg += 180;
      if (!(deg < 180)) deg = 0;
      const int k = std::min(kBins - 1, static_cast<int>(deg));
      const double f = deg - k;
      hist[static_cast<std::size_t>(k)] += (1 - f) * len;
      hist[static_cast<std::size_t>((k + 1) % kBins)] += f * len;
      total += len;
    });
  if (!(total > 0)) return {};
  auto at = [](const std::array<double, kBins>& a, int i) { return a[static_cast<std::size_t>(((i % kBins) + kBins) % kBins)]; };
  std::array<double, kBins> smooth{};  // binomial 1 4 6 4 1 over 5 bins
  for (int i = 0; i < kBins; ++i)
    smooth[static_cast<std::size_t>(i)] =
        (at(hist, i - 2) + 4 * at(hist, i - 1) + 6 * at(hist, i) + 4 * at(hist, i + 1) + at(hist, i + 2)) / 16;
  struct Peak {
    double deg, held, height;
  };
  std::vector<Peak> peaks;
  for (int i = 0; i < kBins; ++i) {
    const double s0 = at(smooth, i - 1), s1 = at(smooth, i), s2 = at(smooth, i + 1);
    if (!(s1 > s0 && s1 >= s2)) continue;
    double held = 0;
    for (int j = -kHold; j <= kHold; ++j) held += at(hist, i + j);
    if (held < min_share * total) continue;
    const double curvature = s0 - 2 * s1 + s2;
    const double offset = curvature < 0 ? std::clamp(0.5 * (s0 - s2) / curvature, -0.5, 0.5) : 0.0;
    double deg = i + offset;
    if (deg < 0) deg += kBins;
    if (!(deg < kBins)) deg -= kBins;
    peaks.push_back({deg, held, s1});
  }
  std::stable_sort(peaks.begin(), peaks.end(), [](const Peak& a, const Peak& b) {
    return a.held != b.held ? a.held > b.held : a.height > b.height;
  });
  std::vector<double> out;
  std::vector<double> kept_deg;
  for (const Peak& p : peaks) {
    const bool near = std::any_of(kept_deg.begin(), kept_deg.end(), [&](double k) {
      const double d = std::abs(p.deg - k);
      return std::min(d, kBins - d) <= kHold;
    });
    if (near) continue;
    kept_deg.push_back(p.deg);
    const double rad = p.deg * (kPi / 180);
    out.push_back(rad < kPi ? rad : 0.0);
  }
  return out;
}

double median_angle_to_field(const std::vector<Polyline>& lines, const Image& direction_field) {
  if (direction_field.empty() || direction_field.channels() < 2) return 0;
  std::vector<std::pair<double, double>> angles;  // (angle, length)
  double total = 0;
  for (const Polyline& line : lines)
    for_each_measured_segment(line, direction_field, [&](const Vec2& d, double len, int x, int y) {
      const Vec2 v(direction_field.at(x, y, 0), direction_field.at(x, y, 1));
      if (!is_finite_point(v) || (v.x == 0 && v.y == 0)) return;
      angles.emplace_back(axial_angle(d, v), len);
      total += len;
    });
  if (angles.empty() || !(total > 0)) return 0;
  std::sort(angles.begin(), angles.end());
  double cumulative = 0;
  for (const auto& [angle, len] : angles) {
    cumulative += len;
    if (cumulative >= 0.5 * total) return angle;
  }
  return angles.back().first;
}

double neighbour_line_angle(const std::vector<Polyline>& lines, double reach_px, double step_px, double quantile) {
  if (!(reach_px > 0) || !std::isfinite(reach_px) || !(step_px > 0) || !std::isfinite(step_px)) return 0;
  // Each line as runs of finite, distinct consecutive points; a closed line with every point
  // finite (and more than two) is one cyclic run. A closed line with a non-finite point is
  // rotated to start after it, so that its closing segment joins the runs like any other.
  struct Segment {
    Vec2 a, b;
    Vec2 dir_a, dir_b;  // the line's local direction at a and at b (between the vertex's neighbours)
    std::uint32_t line;
  };
  std::vector<Segment> segments;
  struct Sample {
    Vec2 p, dir;
    std::uint32_t line;
  };
  std::vector<Sample> samples;
  auto walk_run = [&](const std::vector<Vec2>& run, bool cyclic, std::uint32_t id) {
    const std::size_t m = run.size();
    if (m < 2) return;
    const std::size_t segs = cyclic ? m : m - 1;
    std::vector<Vec2> vdir(m);
    for (std::size_t i = 0; i < m; ++i) {
      const bool has_prev = cyclic || i > 0, has_next = cyclic || i + 1 < m;
      const Vec2 prev = run[(i + m - 1) % m], next = run[(i + 1) % m];
      vdir[i] = has_prev && has_next ? next - prev : (has_next ? next - run[i] : run[i] - prev);
      if (length(vdir[i]) == 0) vdir[i] = has_next ? next - run[i] : run[i] - prev;
    }
    double next_s = 0, start = 0;  // arc length of the next sample; of the segment's start
    for (std::size_t k = 0; k < segs; ++k) {
      const Vec2 a = run[k], b = run[(k + 1) % m], d = b - a;
      const double len = length(d);
      segments.push_back({a, b, vdir[k], vdir[(k + 1) % m], id});
      for (; next_s < start + len; next_s += step_px) {
        const double t = (next_s - start) / len;
        samples.push_back(t <= 0 ? Sample{a, vdir[k], id} : Sample{a + d * t, d, id});
      }
      start += len;
    }
    if (!cyclic && next_s <= start) samples.push_back({run[m - 1], vdir[m - 1], id});  // the step lands on the end
  };
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const Polyline& line = lines[li];
    const std::uint32_t id = static_cast<std::uint32_t>(li);
    std::vector<Vec2> pts = line.points;
    const bool all_finite_points = std::all_of(pts.begin(), pts.end(), is_finite_point);
    const bool cyclic = line.closed && pts.size() > 2 && all_finite_points;
    if (line.closed && pts.size() > 2 && !all_finite_points) {
      const auto bad = std::find_if_not(pts.begin(), pts.end(), is_finite_point);
      std::rotate(pts.begin(), bad + 1, pts.end());
    }
    std::vector<Vec2> run;
    auto flush = [&](bool cyc) {
      if (cyc && run.size() > 1 && run.back() == run.front()) run.pop_back();
      walk_run(run, cyc && run.size() > 2, id);
      run.clear();
    };
    for (const Vec2& p : pts) {
      if (!is_finite_point(p)) {
        flush(false);
        continue;
      }
      if (run.empty() || !(run.back() == p)) run.push_back(p);
    }
    flush(cyclic);
  }
  if (segments.empty() || samples.empty()) return 0;

  // A uniform grid of cells (side >= reach, at most 512 a side) listing the segments that pass
  // through each (a segment is cut into pieces no longer than a cell, each listed in the cells
  // its bounding box touches).
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const Segment& s : segments)
    for (const Vec2& p : {s.a, s.b}) x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  const double cell = std::max({reach_px, (x1 - x0) / 512, (y1 - y0) / 512});
  if (!std::isfinite(cell)) return 0;
  const int gx = static_cast<int>((x1 - x0) / cell) + 1, gy = static_cast<int>((y1 - y0) / cell) + 1;
  auto cell_x = [&](double x) { return std::clamp(static_cast<int>(std::floor((x - x0) / cell)), 0, gx - 1); };
  auto cell_y = [&](double y) { return std::clamp(static_cast<int>(std::floor((y - y0) / cell)), 0, gy - 1); };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;  // (cell, segment)
  for (std::size_t si = 0; si < segments.size(); ++si) {
    const Segment& s = segments[si];
    const Vec2 d = s.b - s.a;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length(d) / cell)));
    for (int k = 0; k < pieces; ++k) {
      const Vec2 p = s.a + d * (static_cast<double>(k) / pieces), r = s.a + d * (static_cast<double>(k + 1) / pieces);
      for (int cy = cell_y(std::min(p.y, r.y)); cy <= cell_y(std::max(p.y, r.y)); ++cy)
        for (int cx = cell_x(std::min(p.x, r.x)); cx <= cell_x(std::max(p.x, r.x)); ++cx)
          entries.emplace_back(static_cast<std::uint32_t>(cy * gx + cx), static_cast<std::uint32_t>(si));
    }
  }
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  std::vector<std::uint32_t> first(static_cast<std::size_t>(gx) * gy + 1, 0), listed(entries.size());
  for (std::size_t k = 0; k < entries.size(); ++k) {
    ++first[entries[k].first + 1];
    listed[k] = entries[k].second;
  }
  for (std::size_t c = 1; c < first.size(); ++c) first[c] += first[c - 1];

  // Per sample, the nearest point of another line within reach and the angle there.
  std::vector<double> angle(samples.size(), -1.0);
  const double reach2 = reach_px * reach_px;
  parallel_for(samples.size(), 256, [&](std::size_t b0, std::size_t b1, int) {
    for (std::size_t i = b0; i < b1; ++i) {
      const Sample& q = samples[i];
      double best = std::numeric_limits<double>::infinity();
      Vec2 best_dir;
      for (int cy = cell_y(q.p.y - reach_px); cy <= cell_y(q.p.y + reach_px); ++cy)
        for (int cx = cell_x(q.p.x - reach_px); cx <= cell_x(q.p.x + reach_px); ++cx) {
          const std::size_t c = static_cast<std::size_t>(cy) * gx + cx;
          for (std::uint32_t k = first[c]; k < first[c + 1]; ++k) {
            const Segment& s = segments[listed[k]];
            if (s.line == q.line) continue;
            const Vec2 d = s.b - s.a;
            const double dd = dot(d, d);
            const double t = dd > 0 ? std::clamp(dot(q.p - s.a, d) / dd, 0.0, 1.0) : 0.0;
            const Vec2 e = q.p - (s.a + d * t);
            const double e2 = dot(e, e);
            if (e2 < best) {
              best = e2;
              best_dir = t <= 0 ? s.dir_a : (t >= 1 ? s.dir_b : d);
            }
          }
        }
      if (best <= reach2) angle[i] = axial_angle(q.dir, best_dir);
    }
  });
  angle.erase(std::remove(angle.begin(), angle.end(), -1.0), angle.end());
  return quantile_of(angle, quantile);
}

}  // namespace inkmat
