#pragma once
// The one 1-D Gaussian smoother of a sequence of samples along a line (the hatchers' lateral
// wiggles and moves): ends clamped, so a line's first and last samples are not pulled to 0.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <vector>

namespace inkmat {

/// v smoothed by a Gaussian of `sigma` samples truncated at `radius` samples (weights
/// normalised over the window; samples beyond the ends repeat the end sample).
inline std::vector<double> gaussian_smooth_clamped(const std::vector<double>& v, double sigma, int radius) {
  std::vector<double> w(static_cast<std::size_t>(radius) + 1);
  double wsum = 0;
  for (int k = 0; k <= radius; ++k)
    wsum += (w[static_cast<std::size_t>(k)] = std::exp(-0.5 * k * k / (sigma * sigma))) * (k ? 2 : 1);
  std::vector<double> out(v.size());
  const int n = static_cast<int>(v.size());
  for (int i = 0; i < n; ++i) {
    double acc = 0;
    for (int k = -radius; k <= radius; ++k)
      acc += w[static_cast<std::size_t>(std::abs(k))] * v[static_cast<std::size_t>(std::clamp(i + k, 0, n - 1))];
    out[static_cast<std::size_t>(i)] = acc / wsum;
  }
  return out;
}

}  // namespace inkmat
