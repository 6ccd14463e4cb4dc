#include <inkmat/render/env_lighting.h>

#include <cmath>
#include <random>

#include <inkmat/core/parallel.h>

namespace inkmat {

namespace {

constexpr int kWideSamples = 160;    // filtered-importance samples per wide-lobe evaluation
constexpr int kSharpSamples = 48;    // samples per texel of a pre-convolved sharp-lobe map
constexpr double kFilterBias = 0.5;  // extra mip level (in log2 of solid angle) against aliasing

// A stratified set of directions distributed as cos^n about +z: Fibonacci lattice in
// (cos^(n+1) theta, phi), so the radial density is uniform in the lobe's CDF.
struct LobeSamples {
  std::vector<Vec3> local;
  std::vector<double> solid_angle;  // 1 / (S pdf): the solid angle each sample stands for
  LobeSamples(double n, int count) {
    const double golden = 0.5 * (std::sqrt(5.0) - 1);
    for (int i = 0; i < count; ++i) {
      const double u = (i + 0.5) / count;
      const double v = std::fmod(i * golden, 1.0);
      const double cos_t = std::pow(u, 1.0 / (n + 1));
      const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
      const double phi = 2 * kPi * v;
      local.push_back({sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t});
      const double pdf = (n + 1) / (2 * kPi) * std::pow(cos_t, n);
      solid_angle.push_back(1.0 / (count * std::max(pdf, 1e-300)));
    }
  }
};

// Mean of max(0, w·n) over a cos^n lobe about axis a with a·n = c: a Gaussian approximation
// of the lobe across the horizon, E[max(0, x)] for x ~ N(mu, s^2).
double lobe_mean_cosine(double c, double n) {
  const double mu = c * (n + 1) / (n + 2);
  const double s = std::sqrt(std::max(0.0, 1 - c * c) / (n + 3));
  if (s < 1e-12) return std::max(0.0, mu);
  const double z = mu / s;
  const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * kPi);
  return mu * cdf + s * pdf;
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }

Vec3 bilinear_clamped(const Image& img, double s, double t, bool wrap_x) {
  const int w = img.width(), h = img.height();
  const double fx = s * w - 0.5, fy = t * h - 0.5;
  const double x0f = std::floor(fx), y0f = std::floor(fy);
  const double tx = fx - x0f, ty = fy - y0f;
  auto cx = [&](long x) {
    if (wrap_x) { long m = x % w; return static_cast<int>(m < 0 ? m + w : m); }
    return static_cast<int>(std::clamp<long>(x, 0, w - 1));
  };
  const int xa = cx(static_cast<long>(x0f)), xb = cx(static_cast<long>(x0f) + 1);
  const int ya = std::clamp(static_cast<int>(y0f), 0, h - 1), yb = std::clamp(static_cast<int>(y0f) + 1, 0, h - 1);
  const Vec3 a = img.rgb_at(xa, ya), b = img.rgb_at(xb, ya), c = img.rgb_at(xa, yb), d = img.rgb_at(xb, yb);
  return (a * (1 - tx) + b * tx) * (1 - ty) + (c * (1 - tx) + d * tx) * ty;
}

}  // namespace

void octahedral_coords(const Vec3& n, double& s, double& t) {
  const double l1 = std::abs(n.x) + std::abs(n.y) + std::abs(n.z);
  double x = n.x / l1, y = n.y / l1;
  if (n.z < 0) {
    const double ox = x, oy = y;
    x = (1 - std::abs(oy)) * (ox >= 0 ? 1 : -1);
    y = (1 - std::abs(ox)) * (oy >= 0 ? 1 : -1);
  }
  s = 0.5 * (x + 1);
  t = 0.5 * (y + 1);
}

Vec3 octahedral_direction(double s, double t) {
  double x = 2 * s - 1, y = 2 * t - 1;
  const double z = 1 - std::abs(x) - std::abs(y);
  if (z < 0) {
    const double ox = x, oy = y;
    x = (1 - std::abs(oy)) * (ox >= 0 ? 1 : -1);
    y = (1 - std::abs(ox)) * (oy >= 0 ? 1 : -1);
  }
  return normalize(Vec3{x, y, z});
}

EnvironmentIntegrator::EnvironmentIntegrator(std::shared_ptr<const EnvironmentMap> env, const LafortuneBrdf& brdf,
                                             std::optional<Vec3> camera_back, const Vec3& camera_right,
                                             const Vec3& camera_up)
    : env_(std::move(env)), cam_right_(camera_right), cam_up_(camera_up), cam_back_(camera_back.value_or(Vec3{0, 0, 1})) {
  // --- irradiance: each coarse source texel is a point light at the radiance-weighted
  // centroid of its level-0 texels, which keeps its first moment exact (so normals that see
  // the whole texel get the exact cosine integral).
  {
    const Image& base = env_->level(0);
    const int bw = std::min(base.width(), 128), bh = std::max(1, bw / 2);
    const int fx = std::max(1, base.width() / bw), fy = std::max(1, base.height() / bh);
    std::vector<Vec3> power(static_cast<std::size_t>(bw * bh)), centroid(static_cast<std::size_t>(bw * bh));
    for (int y = 0; y < base.height(); ++y) {
      const double lat_top = kPi / 2 - kPi * y / base.height(), lat_bottom = kPi / 2 - kPi * (y + 1) / base.height();
      const double d_omega = (2 * kPi / base.width()) * (std::sin(lat_top) - std::sin(lat_bottom));
      for (int x = 0; x < base.width(); ++x) {
        const std::size_t k = static_cast<std::size_t>(std::min(y / fy, bh - 1) * bw + std::min(x / fx, bw - 1));
        const Vec3 L = base.rgb_at(x, y) * d_omega;
        const Vec3 d = latlong_direction((x + 0.5) / base.width(), (y + 0.5) / base.height());
        power[k] += L;
        centroid[k] += d * (luminance(L) + 1e-30 * d_omega);
      }
    }
    for (auto& c : centroid) c = normalize(c);
    irradiance_table_ = Image::rgb(64, 32);
    parallel_for_rows(32, 2, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < 64; ++x) {
          const Vec3 n = latlong_direction((x + 0.5) / 64, (y + 0.5) / 32);
          Vec3 e;
          for (std::size_t k = 0; k < power.size(); ++k) {
            const double c = dot(centroid[k], n);
            if (c > 0) e += power[k] * c;
          }
          irradiance_table_.set_rgb(x, y, e);
        }
    });
  }

  // --- lobes
  double max_wide_n = 0;
  for (const auto& l : brdf.lobes()) {
    if (l.n < kSharpExponent) {
      wide_.push_back(l);
      max_wide_n = std::max(max_wide_n, l.n);
      continue;
    }
    SharpLobe s;
    s.lobe = l;
    const Image& base = env_->level(0);
    const double sigma = 1 / std::sqrt(l.n);
    const double texel = 2 * kPi / base.width();
    if (sigma < 0.5 * texel) {
      s.direct = true;
    } else {
      int w = static_cast<int>(std::ceil(2 * kPi / (0.5 * sigma)));
      w = std::clamp(w + (w & 1), 16, base.width());
      const int h = std::max(8, w / 2);
      s.convolved = Image::rgb(w, h);
      const LobeSamples samples(l.n, kSharpSamples);
      parallel_for_rows(h, 4, [&](int y0, int y1, int) {
        for (int y = y0; y < y1; ++y)
          for (int x = 0; x < w; ++x) {
            const Vec3 r = latlong_direction((x + 0.5) / w, (y + 0.5) / h);  // map space
            const Frame f = Frame::around(r);
            Vec3 sum;
            for (std::size_t i = 0; i < samples.local.size(); ++i) {
              const Vec3 d = env_->to_world(f.to_world(samples.local[i]));
              sum += env_->radiance_filtered(d, samples.solid_angle[i] * std::exp2(kFilterBias));
            }
            s.convolved.set_rgb(x, y, sum / static_cast<double>(samples.local.size()));
          }
      });
    }
    sharp_.push_back(std::move(s));
  }

  if (!wide_.empty() && camera_back) {
    has_table_ = true;
    const int r = std::clamp(static_cast<int>(std::ceil(32 * std::sqrt(max_wide_n + 1))), 32, 256);
    wide_table_ = Image::rgb(r, r);
    parallel_for_rows(r, 4, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < r; ++x) {
          const Vec3 nc = octahedral_direction((x + 0.5) / r, (y + 0.5) / r);
          const Vec3 n = cam_right_ * nc.x + cam_up_ * nc.y + cam_back_ * nc.z;
          wide_table_.set_rgb(x, y, wide_lobes_sampled(n, cam_back_));
        }
    });
  }
}

Vec3 EnvironmentIntegrator::irradiance(const Vec3& n) const {
  double s, t;
  latlong_coords(env_->to_map(n), s, t);
  return bilinear_clamped(irradiance_table_, s, t, true);
}

Vec3 EnvironmentIntegrator::wide_lobes_sampled(const Vec3& n, const Vec3& wo) const {
  Vec3 total;
  for (const auto& l : wide_) {
    thread_local std::vector<std::pair<double, LobeSamples>> cache;  // per exponent
    const LobeSamples* samples = nullptr;
    for (const auto& [e, s] : cache)
      if (e == l.n) samples = &s;
    if (!samples) {
      cache.emplace_back(l.n, LobeSamples(l.n, kWideSamples));
      samples = &cache.back().second;
    }
    const Vec3 d = l.axis_world(n, wo);
    const double dl = length(d);
    if (dl <= 0) continue;
    const Frame f = Frame::around(d / dl);
    Vec3 sum;
    for (std::size_t i = 0; i < samples->local.size(); ++i) {
      const Vec3 w = f.to_world(samples->local[i]);
      const double c = dot(w, n);
      if (c <= 0) continue;
      sum += env_->radiance_filtered(w, samples->solid_angle[i] * std::exp2(kFilterBias)) * c;
    }
    total += mul(l.scaled_power(dl), sum) * (2 * kPi / (l.n + 1) / static_cast<double>(samples->local.size()));
  }
  return total;
}

Vec3 EnvironmentIntegrator::sharp_lobe(const SharpLobe& s, const Vec3& n, const Vec3& wo) const {
  const Vec3 d = s.lobe.axis_world(n, wo);
  const double dl = length(d);
  if (dl <= 0) return {};
  const Vec3 axis = d / dl;
  const double mean_cos = lobe_mean_cosine(dot(axis, n), s.lobe.n);
  if (mean_cos <= 0) return {};
  Vec3 L;
  if (s.direct) {
    L = env_->radiance(axis);
  } else {
    double u, v;
    latlong_coords(env_->to_map(axis), u, v);
    L = bilinear_clamped(s.convolved, u, v, true);
  }
  return mul(s.lobe.scaled_power(dl), L) * (2 * kPi / (s.lobe.n + 1) * mean_cos);
}

Vec3 EnvironmentIntegrator::lobe_radiance(const Vec3& n, const Vec3& wo) const {
  Vec3 total;
  if (!wide_.empty()) {
    if (has_table_) {
      double s, t;
      octahedral_coords({dot(n, cam_right_), dot(n, cam_up_), dot(n, cam_back_)}, s, t);
      total += bilinear_clamped(wide_table_, s, t, false);
    } else {
      total += wide_lobes_sampled(n, wo);
    }
  }
  for (const auto& s : sharp_) total += sharp_lobe(s, n, wo);
  return total;
}

Vec3 reference_irradiance(const EnvironmentMap& env, const Vec3& n, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const Frame f = Frame::around(n);
  Vec3 sum;
  for (int i = 0; i < samples; ++i) {
    // Cosine-weighted hemisphere: estimate = pi * mean L.
    const double u = uniform01(rng), v = uniform01(rng);
    const double r = std::sqrt(u), phi = 2 * kPi * v;
    const Vec3 w = f.to_world({r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u))});
    sum += env.radiance_nearest(w);
  }
  return sum * (kPi / samples);
}

Vec3 reference_lobe_radiance(const EnvironmentMap& env, const LafortuneBrdf& brdf, const Vec3& n, const Vec3& wo,
                             int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Vec3 total;
  for (const auto& l : brdf.lobes()) {
    const Vec3 d = l.axis_world(n, wo);
    const double dl = length(d);
    if (dl <= 0) continue;
    const Frame f = Frame::around(d / dl);
    Vec3 sum;
    for (int i = 0; i < samples; ++i) {
      const double u = uniform01(rng), v = uniform01(rng);
      const double cos_t = std::pow(u, 1.0 / (l.n + 1)), sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
      const Vec3 w = f.to_world({sin_t * std::cos(2 * kPi * v), sin_t * std::sin(2 * kPi * v), cos_t});
      const double c = dot(w, n);
      if (c > 0) sum += env.radiance_nearest(w) * c;
    }
    total += mul(l.scaled_power(dl), sum) * (2 * kPi / (l.n + 1) / samples);
  }
  return total;
}

}  // namespace inkmat
