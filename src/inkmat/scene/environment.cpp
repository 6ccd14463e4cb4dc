#include <inkmat/scene/environment.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <inkmat/core/parallel.h>
#include <inkmat/core/sampling.h>

namespace inkmat {

void latlong_coords(const Vec3& d, double& s, double& t) {
  const double lon = fast_atan2(d.x, d.z);
  const double y = std::clamp(d.y, -1.0, 1.0);
  const double lat = fast_atan2(y, std::sqrt(std::max(0.0, 1 - y * y)));
  s = (kPi - lon) / (2 * kPi);
  t = (kPi / 2 - lat) / kPi;
}

Vec3 latlong_direction(double s, double t) {
  const double lon = kPi - 2 * kPi * s;
  const double lat = kPi / 2 - kPi * t;
  return {std::cos(lat) * std::sin(lon), std::sin(lat), std::cos(lat) * std::cos(lon)};
}

void angular_coords(const Vec3& d, double& s, double& t) {
  const double theta = std::acos(std::clamp(-d.z, -1.0, 1.0));  // angle from -z
  const double r2d = std::sqrt(d.x * d.x + d.y * d.y);
  const double r = theta / kPi;  // 0 at the centre, 1 on the rim
  const double cx = r2d > 0 ? d.x / r2d * r : 0, cy = r2d > 0 ? d.y / r2d * r : 0;
  s = 0.5 * (1 + cx);
  t = 0.5 * (1 - cy);
}

bool angular_direction(double s, double t, Vec3& d) {
  const double cx = 2 * s - 1, cy = 1 - 2 * t;
  const double r = std::sqrt(cx * cx + cy * cy);
  if (r > 1) return false;
  const double theta = r * kPi;
  const double k = r > 0 ? std::sin(theta) / r : 0;
  d = {cx * k, cy * k, -std::cos(theta)};
  return true;
}

namespace {

Image to_latlong(const Image& src, EnvMapping mapping) {
  if (mapping == EnvMapping::latlong) {
    Image out = Image::rgb(src.width(), src.height());
    for (int y = 0; y < src.height(); ++y)
      for (int x = 0; x < src.width(); ++x) out.set_rgb(x, y, src.rgb_at(x, y));
    return out;
  }
  // Angular → lat-long at twice the disc diameter in width, 2x2 supersampled.
  const int w = std::max(8, 2 * src.width()), h = w / 2;
  Image out = Image::rgb(w, h);
  parallel_for_rows(h, 8, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        Vec3 sum;
        for (int sy = 0; sy < 2; ++sy)
          for (int sx = 0; sx < 2; ++sx) {
            const Vec3 d = latlong_direction((x + 0.25 + 0.5 * sx) / w, (y + 0.25 + 0.5 * sy) / h);
            double s, t;
            angular_coords(d, s, t);
            const int px = std::clamp(static_cast<int>(s * src.width()), 0, src.width() - 1);
            const int py = std::clamp(static_cast<int>(t * src.height()), 0, src.height() - 1);
            sum += src.rgb_at(px, py);
          }
        out.set_rgb(x, y, sum * 0.25);
      }
  });
  return out;
}

Image downsample(const Image& src) {
  const int w = std::max(1, src.width() / 2), h = std::max(1, src.height() / 2);
  Image out = Image::rgb(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int x0 = std::min(2 * x, src.width() - 1), x1 = std::min(2 * x + 1, src.width() - 1);
      const int y0 = std::min(2 * y, src.height() - 1), y1 = std::min(2 * y + 1, src.height() - 1);
      // Lat-long texels shrink towards the poles: weight rows by their solid angle.
      auto row_w = [&](int yy) { return std::cos(kPi * ((yy + 0.5) / src.height() - 0.5)); };
      const double w0 = row_w(y0), w1 = row_w(y1), ws = w0 + w1;
      const Vec3 top = (src.rgb_at(x0, y0) + src.rgb_at(x1, y0)) * 0.5;
      const Vec3 bottom = (src.rgb_at(x0, y1) + src.rgb_at(x1, y1)) * 0.5;
      out.set_rgb(x, y, ws > 0 ? (top * w0 + bottom * w1) / ws : (top + bottom) * 0.5);
    }
  return out;
}

}  // namespace

EnvironmentMap::EnvironmentMap(const Image& image, EnvMapping mapping, double rotation_deg, double intensity)
    : rotation_deg_(rotation_deg) {
  if (image.empty()) throw std::invalid_argument("the environment image is empty");
  for (float v : image.data())
    if (!std::isfinite(v) || v < 0) throw std::invalid_argument("the environment image has negative or non-finite values");
  Image base = to_latlong(image, mapping);
  for (float& v : base.data()) v = static_cast<float>(static_cast<double>(v) * intensity);
  pyramid_.push_back(std::move(base));
  while (pyramid_.back().width() > 1 || pyramid_.back().height() > 1) pyramid_.push_back(downsample(pyramid_.back()));
  const double r = rotation_deg * kPi / 180;
  cos_r_ = std::cos(r);
  sin_r_ = std::sin(r);
}

EnvironmentMap::EnvironmentMap(std::vector<Image> pyramid, double rotation_deg)
    : pyramid_(std::move(pyramid)), rotation_deg_(rotation_deg) {
  if (pyramid_.empty() || pyramid_.front().empty()) throw std::invalid_argument("the environment pyramid is empty");
  for (std::size_t i = 0; i < pyramid_.size(); ++i) {
    const Image& level = pyramid_[i];
    const bool shrinks = i == 0 || (level.width() <= pyramid_[i - 1].width() && level.height() <= pyramid_[i - 1].height());
    if (level.empty() || level.channels() != 3 || !shrinks)
      throw std::invalid_argument("the environment pyramid's level " + std::to_string(i) + " is not a smaller 3-channel image");
  }
  if (pyramid_.back().width() != 1 || pyramid_.back().height() != 1)
    throw std::invalid_argument("the environment pyramid does not end at 1 x 1");
  const double r = rotation_deg * kPi / 180;
  cos_r_ = std::cos(r);
  sin_r_ = std::sin(r);
}

namespace {

// A lat-long level at (s, t) in [0, 1]^2: wrapping in longitude, clamped at the poles.
Vec3 latlong_bilinear(const Image& img, double s, double t) {
  const auto c = sample_bilinear_channels<3>(img, s * img.width(), t * img.height(), Edge::wrap, Edge::clamp);
  return {c[0], c[1], c[2]};
}

}  // namespace

Vec3 EnvironmentMap::to_world(const Vec3& m) const {
  return {cos_r_ * m.x + sin_r_ * m.z, m.y, -sin_r_ * m.x + cos_r_ * m.z};
}
Vec3 EnvironmentMap::to_map(const Vec3& w) const {
  return {cos_r_ * w.x - sin_r_ * w.z, w.y, sin_r_ * w.x + cos_r_ * w.z};
}

Vec3 EnvironmentMap::radiance(const Vec3& dir) const {
  double s, t;
  latlong_coords(to_map(dir), s, t);
  return latlong_bilinear(pyramid_[0], s, t);
}

Vec3 EnvironmentMap::radiance_nearest(const Vec3& dir) const {
  double s, t;
  latlong_coords(to_map(dir), s, t);
  const Image& img = pyramid_[0];
  const int x = std::clamp(static_cast<int>(s * img.width()), 0, img.width() - 1);
  const int y = std::clamp(static_cast<int>(t * img.height()), 0, img.height() - 1);
  return img.rgb_at(x, y);
}

Vec3 EnvironmentMap::radiance_filtered(const Vec3& dir, double solid_angle) const {
  double s, t;
  latlong_coords(to_map(dir), s, t);
  const Image& base = pyramid_[0];
  // Level where one texel covers `solid_angle` (texels at the equator; the pole rows are
  // narrower, which only makes the filter a little sharper there).
  const double texel = (2 * kPi / base.width()) * (kPi / base.height());
  const double level = std::clamp(0.5 * std::log2(std::max(solid_angle, 1e-30) / texel), 0.0, levels() - 1.0);
  const int l0 = static_cast<int>(level);
  const int l1 = std::min(l0 + 1, levels() - 1);
  const double f = level - l0;
  const Vec3 a = latlong_bilinear(pyramid_[static_cast<std::size_t>(l0)], s, t);
  if (f <= 1e-6 || l1 == l0) return a;
  return a * (1 - f) + latlong_bilinear(pyramid_[static_cast<std::size_t>(l1)], s, t) * f;
}

double EnvironmentMap::mean_luminance() const {
  const Image& img = pyramid_[0];
  double sum = 0, wsum = 0;
  for (int y = 0; y < img.height(); ++y) {
    const double w = std::cos(kPi * ((y + 0.5) / img.height() - 0.5));
    for (int x = 0; x < img.width(); ++x) sum += w * luminance(img.rgb_at(x, y));
    wsum += w * img.width();
  }
  return wsum > 0 ? sum / wsum : 0;
}

Image make_sky_image(const SkyParams& p) {
  const int w = std::max(16, p.width), h = w / 2;
  Image img = Image::rgb(w, h);
  const Vec3 sun = normalize(p.to_sun);
  const double sun_r = p.sun_radius_deg * kPi / 180;
  const Vec3 zenith{0.35, 0.55, 1.0}, horizon{1.0, 1.0, 1.0}, ground{0.30, 0.26, 0.22};
  // latlong_direction's factors, per sub-sample column and row (the same expressions, so the
  // same texels as computing them per sample, at a fraction of the sines).
  std::vector<double> sin_lon(4 * static_cast<std::size_t>(w)), cos_lon(sin_lon.size());
  for (std::size_t i = 0; i < sin_lon.size(); ++i) {
    const double lon = kPi - 2 * kPi * ((static_cast<double>(i / 4) + (static_cast<double>(i % 4) + 0.5) / 4) / w);
    sin_lon[i] = std::sin(lon);
    cos_lon[i] = std::cos(lon);
  }
  parallel_for_rows(h, 8, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        // Average 4x4 sub-samples so that the sun's edge is antialiased into the texels.
        Vec3 sum;
        for (int sy = 0; sy < 4; ++sy) {
          const double lat = kPi / 2 - kPi * ((y + (sy + 0.5) / 4) / h);
          const double cos_lat = std::cos(lat), sin_lat = std::sin(lat);
          Vec3 sky_or_ground;  // the same for the row's four sub-samples
          if (sin_lat >= 0) {
            const double k = std::pow(sin_lat, 0.45);
            sky_or_ground = (horizon * (1 - k) + zenith * k) * 1.0;
          } else {
            const double k = std::min(1.0, -sin_lat * 6);
            sky_or_ground = horizon * 0.55 * (1 - k) + ground * k;
          }
          for (int sx = 0; sx < 4; ++sx) {
            const std::size_t i = 4 * static_cast<std::size_t>(x) + static_cast<std::size_t>(sx);
            const Vec3 d{cos_lat * sin_lon[i], sin_lat, cos_lat * cos_lon[i]};
            Vec3 c = sky_or_ground;
            const double ang = std::acos(std::clamp(dot(d, sun), -1.0, 1.0));
            if (ang < sun_r) c = Vec3{1.0, 0.97, 0.9} * p.sun_radiance;
            else c += Vec3{1.0, 0.9, 0.7} * (0.6 * std::exp(-(ang - sun_r) / 0.12));  // glow
            sum += c;
          }
        }
        img.set_rgb(x, y, sum / 16.0);
      }
  });
  return img;
}

namespace {

double smoothstep(double e0, double e1, double x) {
  if (e1 <= e0) return x < e0 ? 0.0 : 1.0;
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// One soft box: its frame and its extent, in radians.
struct SoftBox {
  Vec3 c, r, u;
  double half_w, half_h, soft, radiance;
  SoftBox(const Vec3& centre, double half_w_deg, double half_h_deg, double soft_deg, double radiance_)
      : c(normalize(centre)), half_w(half_w_deg * kPi / 180), half_h(half_h_deg * kPi / 180),
        soft(std::max(0.0, soft_deg) * kPi / 180), radiance(radiance_) {
    const Vec3 h = cross(c, Vec3{0, 1, 0});
    r = length(h) > 1e-6 ? normalize(h) : Vec3{1, 0, 0};
    u = normalize(cross(r, c));
  }
  // 1 inside, 0 outside, a smoothstep across each edge.
  double mask(const Vec3& d) const {
    const double dc = dot(d, c);
    if (dc <= 0) return 0;
    const double a = std::abs(std::atan2(dot(d, r), dc)), b = std::abs(std::atan2(dot(d, u), dc));
    const double ma = 1 - smoothstep(half_w - soft / 2, half_w + soft / 2, a);
    const double mb = 1 - smoothstep(half_h - soft / 2, half_h + soft / 2, b);
    return ma * mb;
  }
};

struct Studio {
  SoftBox key, fill;
  double wall, floor;
  explicit Studio(const StudioParams& p)
      : key(p.key_direction, p.key_half_width_deg, p.key_half_height_deg, p.edge_softness_deg, p.key_radiance),
        fill(p.fill_direction, p.fill_half_width_deg, p.fill_half_height_deg, p.edge_softness_deg, p.fill_radiance),
        wall(p.wall_radiance), floor(p.floor_radiance) {}
  double operator()(const Vec3& d) const {
    // The cyc's curve: floor below -8 degrees, wall from the horizon up.
    const double k = smoothstep(std::sin(-8 * kPi / 180), 0.0, d.y);
    const double bg = floor * (1 - k) + wall * k;
    const double mk = key.mask(d), mf = fill.mask(d);
    return std::max(0.0, bg + (key.radiance - bg) * mk + (fill.radiance - bg) * mf);
  }
};

}  // namespace

double studio_radiance(const StudioParams& p, const Vec3& dir) { return Studio(p)(normalize(dir)); }

Image make_studio_image(const StudioParams& p) {
  const int w = std::max(16, p.width), h = w / 2;
  Image img = Image::rgb(w, h);
  const Studio studio(p);
  parallel_for_rows(h, 4, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < w; ++x) {
        // 4x4 sub-samples: the soft edges and the cyc's curve are antialiased into the texels.
        double sum = 0;
        for (int sy = 0; sy < 4; ++sy)
          for (int sx = 0; sx < 4; ++sx)
            sum += studio(latlong_direction((x + (sx + 0.5) / 4) / w, (y + (sy + 0.5) / 4) / h));
        const double v = sum / 16;
        img.set_rgb(x, y, {v, v, v});
      }
  });
  return img;
}

}  // namespace inkmat
