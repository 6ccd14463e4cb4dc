#include <inkmat/ink/warp.h>

#include <cmath>

namespace inkmat {

double warp_alpha(double nz, double omega_warp_px) {
  const double a = std::abs(nz);
  const double s = a * (1 - a);
  return omega_warp_px * s * s;
}

Vec2 warp_point(const Vec2& p, const Image& normals, const Image& mask, double omega_warp_px) {
  const int x = static_cast<int>(std::floor(p.x)), y = static_cast<int>(std::floor(p.y));
  if (x < 0 || y < 0 || x >= normals.width() || y >= normals.height() || mask.at(x, y) <= 0) return p;
  const double nx = normals.at(x, y, 0), ny = normals.at(x, y, 1), nz = normals.at(x, y, 2);
  const double len = std::hypot(nx, ny);
  if (!(len > 0)) return p;
  const double alpha = warp_alpha(nz, omega_warp_px);
  // Camera y is up, image rows go down.
  return {p.x + alpha * nx / len, p.y - alpha * ny / len};
}

}  // namespace inkmat
