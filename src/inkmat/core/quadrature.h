#pragma once
// Gauss–Legendre quadrature on [-1, 1]: n nodes integrate polynomials of degree 2n - 1 exactly.
// Nodes by Newton's method on the Legendre recurrence, symmetric about 0.
#include <vector>

namespace inkmat {

struct GaussLegendre {
  std::vector<double> x, w;  // nodes (descending) and weights
  explicit GaussLegendre(int n);
};

}  // namespace inkmat
