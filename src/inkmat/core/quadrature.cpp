#include <inkmat/core/quadrature.h>

#include <cmath>
#include <utility>

#include <inkmat/core/vec.h>

namespace inkmat {

namespace {

// P_n(z) and P_n'(z) by the three-term recurrence.
std::pair<double, double> legendre_with_derivative(int n, double z) {
  double p1 = 1, p0 = 0;
  for (int j = 1; j <= n; ++j) {
    const double pm = p0;
    p0 = p1;
    p1 = ((2.0 * j - 1) * z * p0 - (j - 1.0) * pm) / j;
  }
  return {p1, n * (z * p1 - p0) / (z * z - 1)};
}

}  // namespace

// Gauss–Legendre nodes and weights on [-1, 1], by Newton on P_n from Tricomi-like guesses.
GaussLegendre::GaussLegendre(int n) : x(static_cast<std::size_t>(n), 0.0), w(static_cast<std::size_t>(n), 0.0) {
  for (int i = 0; i < (n + 1) / 2; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      const auto [p, dp] = legendre_with_derivative(n, z);
      const double dz = p / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    // The derivative at the converged node gives the weight.
    const double dp = legendre_with_derivative(n, z).second;
    const double wi = 2 / ((1 - z * z) * dp * dp);
    const std::size_t lo = static_cast<std::size_t>(i), hi = static_cast<std::size_t>(n - 1 - i);
    x[lo] = z;
    x[hi] = -z;
    w[lo] = wi;
    w[hi] = wi;
    if (lo == hi) x[lo] = 0;
  }
}

}  // namespace inkmat
