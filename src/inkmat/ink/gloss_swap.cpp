// Paper §5.3's gloss-preserving swap (gloss_swap.h).
#include <inkmat/ink/gloss_swap.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <inkmat/core/error.h>
#include <inkmat/core/hash.h>
#include <inkmat/core/sampling.h>

namespace inkmat {

namespace {

// Bilinear lookup at pixel coordinates (pixel (x, y) has its centre at (x + 0.5, y + 0.5)),
// clamped at the borders; 0 outside the image.
double lookup(const Image& img, const Vec2& p) {
  const int w = img.width(), h = img.height();
  if (!(p.x >= 0 && p.y >= 0 && p.x <= w && p.y <= h)) return 0;
  return sample_bilinear(img, p.x, p.y, Edge::clamp, Edge::clamp);
}

}  // namespace

double mark_highlight_threshold(double threshold, double softness, std::uint64_t seed, std::size_t i) {
  if (softness <= 0) return threshold;
  const std::uint64_t h = mix64(seed ^ mix64(static_cast<std::uint64_t>(i) + 0x9E3779B97F4A7C15ull));
  const double xi = unit_double(h);
  return threshold * (1 + softness * xi);
}

GlossSwap gloss_preserving_swap(const std::vector<Vec2>& marks, const Image& specular_textured,
                                const Image& specular_untextured, double highlight_threshold, double softness,
                                std::uint64_t seed, const std::vector<bool>& forced) {
  INKMAT_CHECK(forced.empty() || forced.size() == marks.size(), "forced labels: " << forced.size() << " for " << marks.size() << " marks");
  INKMAT_CHECK(specular_textured.width() == specular_untextured.width() &&
                   specular_textured.height() == specular_untextured.height(),
               "specular maps differ in size");
  const std::size_t n = marks.size();
  GlossSwap r;
  r.initial.assign(n, MarkLabel::tone);
  std::vector<double> diff(n);
  const double w = specular_untextured.width(), h = specular_untextured.height();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = marks[i];
    if (!(p.x >= 0 && p.y >= 0 && p.x <= w && p.y <= h)) continue;  // off the view: a tone mark
    const double u = lookup(specular_untextured, marks[i]);
    diff[i] = lookup(specular_textured, marks[i]) - u;
    if (u > mark_highlight_threshold(highlight_threshold, softness, seed, i) || (!forced.empty() && forced[i]))
      r.initial[i] = MarkLabel::highlight;
  }
  r.swapped = r.initial;

  // Candidates: highlight marks where texture dims the highlight, most negative first; tone
  // marks where texture brightens it, most positive first.
  std::vector<std::size_t> dimmed, brightened;
  for (std::size_t i = 0; i < n; ++i) {
    const bool must = !forced.empty() && forced[i];  // stays a highlight mark
    if (r.initial[i] == MarkLabel::highlight && diff[i] < 0 && !must) dimmed.push_back(i);
    if (r.initial[i] == MarkLabel::tone && diff[i] > 0) brightened.push_back(i);
  }
  std::stable_sort(dimmed.begin(), dimmed.end(), [&](std::size_t a, std::size_t b) { return diff[a] < diff[b]; });
  std::stable_sort(brightened.begin(), brightened.end(), [&](std::size_t a, std::size_t b) { return diff[a] > diff[b]; });
  const std::size_t pairs = std::min(dimmed.size(), brightened.size());
  for (std::size_t k = 0; k < pairs; ++k) {
    r.swapped[dimmed[k]] = MarkLabel::tone;
    r.swapped[brightened[k]] = MarkLabel::highlight;
  }
  r.swaps = static_cast<int>(pairs);

  r.keep.assign(n, true);
  for (std::size_t i = 0; i < n; ++i)
    if (r.swapped[i] == MarkLabel::highlight) {
      r.keep[i] = false;
      ++r.highlight_count;
    }
  return r;
}

}  // namespace inkmat
