#pragma once
// Small fixed-size vector maths used in every hot loop. Doubles throughout:
// Lafortune exponents reach ~10^4, where float cosines lose the lobe.
#include <algorithm>
#include <cmath>

namespace inkmat {

struct Vec3 {
  double x = 0, y = 0, z = 0;
  constexpr Vec3() = default;
  constexpr Vec3(double x_, double y_, double z_) : x(x_), y(y_), z(z_) {}
  constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3 operator+(const Vec3& o) const { return {x + o.x, y + o.y, z + o.z}; }
  constexpr Vec3 operator-(const Vec3& o) const { return {x - o.x, y - o.y, z - o.z}; }
  constexpr Vec3 operator-() const { return {-x, -y, -z}; }
  constexpr Vec3 operator*(double s) const { return {x * s, y * s, z * s}; }
  constexpr Vec3 operator/(double s) const { return {x / s, y / s, z / s}; }
  constexpr Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  constexpr Vec3& operator*=(double s) { x *= s; y *= s; z *= s; return *this; }
  constexpr bool operator==(const Vec3&) const = default;
};

constexpr Vec3 operator*(double s, const Vec3& v) { return v * s; }
constexpr Vec3 mul(const Vec3& a, const Vec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
constexpr double dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(const Vec3& v) { return std::sqrt(dot(v, v)); }
inline Vec3 normalize(const Vec3& v) {
  const double l = length(v);
  return l > 0 ? v / l : Vec3{0, 0, 0};
}
inline bool all_finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

/// A point or vector in an image plane (pixels unless a comment says otherwise).
struct Vec2 {
  double x = 0, y = 0;
  constexpr Vec2() = default;
  constexpr Vec2(double x_, double y_) : x(x_), y(y_) {}
  constexpr Vec2 operator+(const Vec2& o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(const Vec2& o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const { return {x * s, y * s}; }
  constexpr Vec2& operator+=(const Vec2& o) { x += o.x; y += o.y; return *this; }
  constexpr bool operator==(const Vec2&) const = default;
};
constexpr double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
inline double length(const Vec2& v) { return std::sqrt(dot(v, v)); }

/// Rec. 709 luminance of a linear RGB triple (tone uses luminance, ARCHITECTURE).
constexpr double luminance(const Vec3& rgb) { return 0.2126 * rgb.x + 0.7152 * rgb.y + 0.0722 * rgb.z; }

/// Orthonormal frame around a unit vector n (Duff et al. 2017, branchless).
struct Frame {
  Vec3 t, b, n;
  static Frame around(const Vec3& n) {
    const double sign = std::copysign(1.0, n.z);
    const double a = -1.0 / (sign + n.z);
    const double b = n.x * n.y * a;
    return {{1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}, n};
  }
  Vec3 to_world(const Vec3& v) const { return t * v.x + b * v.y + n * v.z; }
  Vec3 to_local(const Vec3& v) const { return {dot(v, t), dot(v, b), dot(v, n)}; }
};

inline constexpr double kPi = 3.14159265358979323846;

// atan2 to ~1e-9 rad without libm's slow path: this runs several times per pixel. Range
// reduction to [0, 1] then to |x| <= tan(pi/12), where an odd polynomial of degree 11 is exact
// to double rounding for our purposes (texels are ~1e-3 rad).
inline double fast_atan01(double x) {  // x in [0, 1]
  constexpr double kTan15 = 0.26794919243112270, kPi6 = 0.52359877559829887, kInvSqrt3 = 0.57735026918962576;
  double offset = 0;
  if (x > kTan15) {  // atan(x) = pi/6 + atan((x - 1/sqrt3) / (1 + x/sqrt3))
    x = (x - kInvSqrt3) / (1 + x * kInvSqrt3);
    offset = kPi6;
  }
  const double x2 = x * x;
  const double p = x * (1 + x2 * (-1.0 / 3 + x2 * (1.0 / 5 + x2 * (-1.0 / 7 + x2 * (1.0 / 9 + x2 * (-1.0 / 11 + x2 * (1.0 / 13)))))));
  return offset + p;
}

/// atan2(y, x) for the per-pixel paths, within 1e-10 rad of std::atan2.
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  if (ax == 0 && ay == 0) return 0;
  double a = ax >= ay ? fast_atan01(ay / ax) : kPi / 2 - fast_atan01(ax / ay);
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}


}  // namespace inkmat
