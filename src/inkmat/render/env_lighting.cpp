#include <inkmat/render/env_lighting.h>

#include <inkmat/core/cache.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <inkmat/core/parallel.h>
#include <inkmat/core/sampling.h>

namespace inkmat {

namespace {

constexpr int kWideSamples = 160;    // filtered-importance samples per wide-lobe evaluation
constexpr int kSharpSamples = 32;    // samples per texel of a pre-convolved sharp-lobe map
constexpr double kFilterBias = 0.5;  // extra mip level (in log2 of solid angle) against aliasing
constexpr double kSharpTexelsPerSigma = 0.5;
constexpr double kWideMomentTexelsPerSigma = 8;  // the perspective correction's maps (texels per lobe width)  // pre-convolved map texel size over the lobe width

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
  if (mu > 7 * s) return mu;  // the lobe is wholly above the horizon (erfc < 1e-12)
  if (s < 1e-12) return std::max(0.0, mu);
  const double z = mu / s;
  const double cdf = 0.5 * std::erfc(-z / std::sqrt(2.0));
  const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2 * kPi);
  return mu * cdf + s * pdf;
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0); }

// A table at (s, t) in [0, 1]^2 (texel centres at (i + 0.5) / size), clamped in t.
Vec3 table_bilinear(const Image& img, double s, double t, Edge edge_s) {
  return sample_bilinear_rgb(img, s * img.width(), t * img.height(), edge_s, Edge::clamp);
}

// What a pre-convolved sharp-lobe map stores per texel r: the lobe-weighted mean radiance
// P = ∫ L (w·r)^n dw / (2pi/(n+1)) and, per colour channel, the first moment
// M = ∫ L w (w·r)^n dw / (2pi/(n+1)) (map space). Then ∫ L (w·r)^n (w·n) dw = (2pi/(n+1)) n·M
// exactly, whatever the radiance inside the lobe: a bright source off the lobe's axis gets its
// own cosine, not the lobe's mean.
struct LobeMoments {
  Vec3 radiance;
  Vec3 moment[3];
  void add(const Vec3& L, const Vec3& dir) {
    radiance += L;
    moment[0] += dir * L.x;
    moment[1] += dir * L.y;
    moment[2] += dir * L.z;
  }
  void scale(double k) {
    radiance *= k;
    for (auto& m : moment) m *= k;
  }
  void store(Image& img, int x, int y) const {
    for (int c = 0; c < 3; ++c) img.at(x, y, c) = static_cast<float>(radiance[c]);
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) img.at(x, y, 3 + 3 * c + k) = static_cast<float>(moment[c][k]);
  }
  static LobeMoments load(const Image& img, int x, int y) {
    LobeMoments m;
    m.radiance = {img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2)};
    for (int c = 0; c < 3; ++c) m.moment[c] = {img.at(x, y, 3 + 3 * c), img.at(x, y, 4 + 3 * c), img.at(x, y, 5 + 3 * c)};
    return m;
  }
  // Bilinear in a lat-long image (wrapping in longitude, clamped in latitude).
  static LobeMoments bilinear(const Image& img, double s, double t) {
    const auto acc = sample_bilinear_channels<12>(img, s * img.width(), t * img.height(), Edge::wrap, Edge::clamp);
    LobeMoments m;
    m.radiance = {acc[0], acc[1], acc[2]};
    for (int c = 0; c < 3; ++c) m.moment[c] = {acc[3 + 3 * c], acc[4 + 3 * c], acc[5 + 3 * c]};
    return m;
  }
};

Image moment_image(int w, int h) {
  return Image(w, h, {"P.R", "P.G", "P.B", "MR.x", "MR.y", "MR.z", "MG.x", "MG.y", "MG.z", "MB.x", "MB.y", "MB.z"});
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
                                             const Vec3& camera_up, std::optional<Vec3> view_axis)
    : env_(std::move(env)),
      cam_right_(camera_right),
      cam_up_(camera_up),
      cam_back_(camera_back.value_or(view_axis.value_or(Vec3{0, 0, 1}))) {
  // --- irradiance: each coarse source texel is a point light at the radiance-weighted
  // centroid of its level-0 texels, which keeps its first moment exact (so normals that see
  // the whole texel get the exact cosine integral). The same for every render under this
  // environment (core/cache.h); version 1: bump it when the table changes.
  const Image& base = env_->level(0);
  env_key_ = CacheKeyBuilder("environment", 1).add(base).add(env_->rotation_deg()).key();
  irradiance_table_ = std::move(cached_images(CacheKeyBuilder("env-irradiance", 1).add(&env_key_.hash, sizeof env_key_.hash).key(), [&] {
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
    // Rows are vertex-centred (row 0 is the north pole, the last row the south pole) so that
    // normals near the poles interpolate instead of clamping to the nearest row.
    constexpr int kTableW = 64, kTableH = 33;
    Image table = Image::rgb(kTableW, kTableH);
    parallel_for_rows(kTableH, 2, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < kTableW; ++x) {
          const Vec3 n = latlong_direction((x + 0.5) / kTableW, static_cast<double>(y) / (kTableH - 1));
          Vec3 e;
          for (std::size_t k = 0; k < power.size(); ++k) {
            const double c = dot(centroid[k], n);
            if (c > 0) e += power[k] * c;
          }
          table.set_rgb(x, y, e);
        }
    });
    return std::vector<Image>{std::move(table)};
  }).at(0));

  extract_spikes();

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
    const double sigma = 1 / std::sqrt(l.n);
    const double texel = 2 * kPi / base.width();
    if (sigma < 0.5 * texel) {
      s.direct = true;
    } else {
      // The same at every view and for every material with this exponent under this
      // environment: shared by the renders of a batch, a turntable, the gallery (core/cache.h).
      // Version 2 (the separable convolution): bump it when convolved_moments,
      // convolve_separably, extract_spikes or splat_spikes change.
      const CacheKey key = CacheKeyBuilder("env-sharp-lobe", 2)
                               .add(&env_key_.hash, sizeof env_key_.hash)
                               .add(l.n)
                               .add(static_cast<std::int64_t>(kSharpSamples))
                               .add(kFilterBias)
                               .add(kSharpTexelsPerSigma)
                               .key();
      std::vector<Image> maps = cached_images(key, [&] {
        std::vector<Image> made{convolved_moments(l, 1 / kSharpTexelsPerSigma)};
        if (!spikes_.empty()) {
          // The spikes' part is as sharp as the lobe itself: twice the resolution, so that
          // bilinear interpolation stays within ~1% of the peak.
          const int ws = std::clamp(2 * made[0].width(), 16, 1024);  // 1024 x 512 x 12 floats = 25 MB at most
          made.push_back(moment_image(ws, ws / 2));
          splat_spikes(l, made[1]);
        }
        return made;
      });
      s.convolved = std::move(maps.at(0));
      if (maps.size() > 1) s.spike_map = std::move(maps[1]);
    }
    sharp_.push_back(std::move(s));
  }

  // Perspective (view_axis): the same table at the camera's axis, and per wide lobe a
  // pre-convolved moment map for the correction from the axis to each pixel's view.
  if (!wide_.empty() && !camera_back && view_axis) {
    corrected_ = true;
    for (const SpecularLobe& l : wide_) {
      SharpLobe m;
      m.lobe = l;
      // Finer than a sharp lobe's: the correction is a difference of two lookups, whose
      // interpolation errors do not cancel.
      m.convolved = convolved_moments(l, kWideMomentTexelsPerSigma);
      wide_moments_.push_back(std::move(m));
    }
  }
  if (!wide_.empty() && (camera_back || view_axis)) {
    has_table_ = true;
    const int r = std::clamp(static_cast<int>(std::ceil(32 * std::sqrt(max_wide_n + 1))), 32, 256);
    wide_table_ = Image::rgb(r, r);
    parallel_for_rows(r, 4, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < r; ++x) {
          const Vec3 nc = octahedral_direction((x + 0.5) / r, (y + 0.5) / r);
          const Vec3 n = cam_right_ * nc.x + cam_up_ * nc.y + cam_back_ * nc.z;
          // Perspective: less the terms each pixel adds back at its own view (view_terms).
          wide_table_.set_rgb(x, y, wide_lobes_sampled(n, cam_back_) - (corrected_ ? view_terms(n, cam_back_) : Vec3{}));
        }
    });
  }
}

Image EnvironmentIntegrator::convolved_moments(const SpecularLobe& l, double texels_per_sigma) const {
  const Image& base = env_->level(0);
  const double sigma = 1 / std::sqrt(l.n);
  int w = static_cast<int>(std::ceil(2 * kPi * texels_per_sigma / sigma));
  w = std::clamp(w + (w & 1), 16, std::max(16, std::min(2048, 2 * base.width())));
  const int h = std::max(8, w / 2);
  Image convolved = moment_image(w, h);
  // Sharp lobes away from the poles: a separable convolution (exact to second order in the
  // lobe's width there); the rows it cannot do, and wide lobes, by filtered samples.
  const std::vector<bool> done = l.n >= kSharpExponent ? convolve_separably(l, convolved) : std::vector<bool>(static_cast<std::size_t>(h), false);
  const LobeSamples samples(l.n, kSharpSamples);
  parallel_for_rows(h, 4, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y) {
      if (done[static_cast<std::size_t>(y)]) continue;
      for (int x = 0; x < w; ++x) {
        const Vec3 r = latlong_direction((x + 0.5) / w, (y + 0.5) / h);  // map space
        const Frame f = Frame::around(r);
        LobeMoments m;
        for (std::size_t i = 0; i < samples.local.size(); ++i) {
          const Vec3 d = f.to_world(samples.local[i]);
          m.add(residual_->radiance_filtered(env_->to_world(d), samples.solid_angle[i] * std::exp2(kFilterBias)), d);
        }
        m.scale(1.0 / static_cast<double>(samples.local.size()));
        m.store(convolved, x, y);
      }
    }
  });
  return convolved;
}

std::vector<bool> EnvironmentIntegrator::convolve_separably(const SpecularLobe& l, Image& convolved) const {
  // P(r) = ∫ L(d) cos^n(r, d) dd / ∫ cos^n(r, d) dd and its moments (the same with L d). For a
  // lobe of width sigma = 1/sqrt(n), the angle between r (latitude lat) and d is, to second
  // order, dlat² + cos(lat) cos(lat') dlon²; taking cos(lat) for cos(lat') (first order in
  // dlat tan(lat), odd in dlat, so that it cancels over the lobe) makes the kernel
  // cos^n(dlat) cos^n(cos(lat) dlon): one pass along the meridians, one along each row.
  // Where (sigma tan lat)² > 1% or the lobe reaches the pole, the rows are left to the caller.
  const int w = convolved.width(), h = convolved.height();
  const double n = l.n;
  const double support = std::acos(std::pow(1e-5, 1 / n));  // cos^n below 1e-5 beyond it
  const double lat_max = std::min(kPi / 2 - support, std::atan(0.1 * std::sqrt(n)));
  std::vector<bool> done(static_cast<std::size_t>(h), false);
  for (int y = 0; y < h; ++y) done[static_cast<std::size_t>(y)] = std::abs(kPi / 2 - kPi * (y + 0.5) / h) <= lat_max;

  // The residual map on the output grid, area-weighted from its coarsest level at least as fine
  // (level 0 where none is): per output texel, sums of dΩ times 1, L and L d (d the source
  // texel's direction).
  int level = 0;
  while (level + 1 < residual_->levels() && residual_->level(level + 1).width() >= w) ++level;
  const Image& src = residual_->level(level);
  const int ws = src.width(), hs = src.height();
  constexpr int kChannels = 13;  // dΩ, L (3), L d (9)
  const std::size_t plane = static_cast<std::size_t>(w) * h;
  std::vector<float> g(kChannels * plane, 0.0f);
  // Overlaps of source cells with output cells along one axis: (output index, weight) pairs.
  const auto overlaps = [](int from, int to) {
    std::vector<std::vector<std::pair<int, double>>> o(static_cast<std::size_t>(from));
    for (int i = 0; i < from; ++i) {
      const double a = static_cast<double>(i) * to / from, b = static_cast<double>(i + 1) * to / from;
      for (int j = static_cast<int>(a); j < to && j < b; ++j) {
        const double part = std::min(b, j + 1.0) - std::max(a, static_cast<double>(j));
        if (part > 0) o[static_cast<std::size_t>(i)].push_back({j, part / (b - a)});
      }
    }
    return o;
  };
  const auto ox = overlaps(ws, w), oy = overlaps(hs, h);
  std::vector<double> lon_sin(static_cast<std::size_t>(ws)), lon_cos(static_cast<std::size_t>(ws));
  for (int xs = 0; xs < ws; ++xs) {
    const double lon = kPi - 2 * kPi * (xs + 0.5) / ws;
    lon_sin[static_cast<std::size_t>(xs)] = std::sin(lon);
    lon_cos[static_cast<std::size_t>(xs)] = std::cos(lon);
  }
  // Output rows are written only from the source rows over them: split the work by output row.
  parallel_for_rows(h, 8, [&](int y0, int y1, int) {
    for (int ys = 0; ys < hs; ++ys) {
      const double lat_top = kPi / 2 - kPi * ys / hs, lat_bottom = kPi / 2 - kPi * (ys + 1) / hs;
      const double d_omega = (2 * kPi / ws) * (std::sin(lat_top) - std::sin(lat_bottom));
      for (const auto& [yo, wy] : oy[static_cast<std::size_t>(ys)]) {
        if (yo < y0 || yo >= y1) continue;
        const double lat = kPi / 2 - kPi * (ys + 0.5) / hs, cos_lat = std::cos(lat), sin_lat = std::sin(lat);
        for (int xs = 0; xs < ws; ++xs) {
          const Vec3 L = src.rgb_at(xs, ys);
          // latlong_direction, from the columns' table
          const Vec3 d{cos_lat * lon_sin[static_cast<std::size_t>(xs)], sin_lat, cos_lat * lon_cos[static_cast<std::size_t>(xs)]};
          const double f[kChannels] = {1, L.x, L.y, L.z, L.x * d.x, L.x * d.y, L.x * d.z,
                                       L.y * d.x, L.y * d.y, L.y * d.z, L.z * d.x, L.z * d.y, L.z * d.z};
          for (const auto& [xo, wx] : ox[static_cast<std::size_t>(xs)]) {
            const double weight = d_omega * wy * wx;
            const std::size_t i = static_cast<std::size_t>(yo) * w + xo;
            for (int c = 0; c < kChannels; ++c) g[c * plane + i] += static_cast<float>(weight * f[c]);
          }
        }
      }
    }
  });

  // Per output row: along the meridians (rows within the support, weights cos^n(dlat)), then
  // along the row, wrapping (weights cos^n(cos(lat) dlon)); then the ratios.
  const double dlat = kPi / h, dlon = 2 * kPi / w;
  const int reach_y = static_cast<int>(support / dlat) + 1;
  std::vector<float> k_lat(static_cast<std::size_t>(reach_y) + 1);
  for (int j = 0; j <= reach_y; ++j)
    k_lat[static_cast<std::size_t>(j)] = j * dlat < support ? static_cast<float>(std::pow(std::cos(j * dlat), n)) : 0.0f;
  parallel_for_rows(h, 4, [&](int y0, int y1, int) {
    std::vector<float> column(static_cast<std::size_t>(kChannels) * w), padded, sum(static_cast<std::size_t>(kChannels) * w), k_lon;
    for (int y = y0; y < y1; ++y) {
      if (!done[static_cast<std::size_t>(y)]) continue;
      std::fill(column.begin(), column.end(), 0.0f);
      for (int j = -reach_y; j <= reach_y; ++j) {
        const int ys = y + j;
        const float k = k_lat[static_cast<std::size_t>(std::abs(j))];
        if (ys < 0 || ys >= h || !(k > 0)) continue;
        for (int c = 0; c < kChannels; ++c) {
          float* out = &column[static_cast<std::size_t>(c) * w];
          const float* in = &g[c * plane + static_cast<std::size_t>(ys) * w];
          for (int x = 0; x < w; ++x) out[x] += k * in[x];
        }
      }
      const double c_lat = std::cos(kPi / 2 - kPi * (y + 0.5) / h);
      const int reach_x = std::min(w / 2 - 1, static_cast<int>(support / (c_lat * dlon)) + 1);
      k_lon.assign(static_cast<std::size_t>(reach_x) + 1, 0.0f);
      for (int i = 0; i <= reach_x; ++i)
        if (c_lat * i * dlon < support) k_lon[static_cast<std::size_t>(i)] = static_cast<float>(std::pow(std::cos(c_lat * i * dlon), n));
      std::fill(sum.begin(), sum.end(), 0.0f);
      padded.resize(static_cast<std::size_t>(w + 2 * reach_x));
      for (int c = 0; c < kChannels; ++c) {
        const float* row = &column[static_cast<std::size_t>(c) * w];
        std::copy(row + w - reach_x, row + w, padded.begin());
        std::copy(row, row + w, padded.begin() + reach_x);
        std::copy(row, row + reach_x, padded.begin() + reach_x + w);
        float* out = &sum[static_cast<std::size_t>(c) * w];
        for (int i = -reach_x; i <= reach_x; ++i) {
          const float k = k_lon[static_cast<std::size_t>(std::abs(i))];
          if (!(k > 0)) continue;
          const float* in = &padded[static_cast<std::size_t>(reach_x + i)];
          for (int x = 0; x < w; ++x) out[x] += k * in[x];
        }
      }
      for (int x = 0; x < w; ++x) {
        const double norm = static_cast<double>(sum[static_cast<std::size_t>(x)]);
        for (int c = 1; c < kChannels; ++c)
          convolved.at(x, y, c - 1) =
              norm > 0 ? static_cast<float>(static_cast<double>(sum[static_cast<std::size_t>(c) * w + x]) / norm) : 0.0f;
      }
    }
  });
  return done;
}

void EnvironmentIntegrator::extract_spikes() {
  const Image& base = env_->level(0);
  const int w = base.width(), h = base.height();
  const double threshold = 8 * env_->mean_luminance();
  Image residual = Image::rgb(w, h);
  // Clusters for the wide lobes: cells of 5.6 degrees, under the widest sharp-ish lobe's width
  // (n = 50: 8 degrees); 11-degree cells put the studio's glossy lobes 2.6% off Monte Carlo.
  constexpr int kClusterW = 64, kClusterH = 32;
  std::vector<Spike> bins(kClusterW * kClusterH);
  std::vector<Vec3> centroid(bins.size());
  for (int y = 0; y < h; ++y) {
    const double lat_top = kPi / 2 - kPi * y / h, lat_bottom = kPi / 2 - kPi * (y + 1) / h;
    const double d_omega = (2 * kPi / w) * (std::sin(lat_top) - std::sin(lat_bottom));
    for (int x = 0; x < w; ++x) {
      const Vec3 L = base.rgb_at(x, y);
      const double lum = luminance(L);
      if (threshold > 0 && lum > threshold) {
        const Vec3 kept = L * (threshold / lum);
        residual.set_rgb(x, y, kept);
        Spike sp;
        sp.direction = latlong_direction((x + 0.5) / w, (y + 0.5) / h);
        sp.power = (L - kept) * d_omega;
        sp.x = x;
        sp.y = y;
        spikes_.push_back(sp);
        const std::size_t b = static_cast<std::size_t>(std::min(kClusterH - 1, y * kClusterH / h) * kClusterW +
                                                       std::min(kClusterW - 1, x * kClusterW / w));
        bins[b].power += sp.power;
        centroid[b] += sp.direction * luminance(sp.power);
      } else {
        residual.set_rgb(x, y, L);
      }
    }
  }
  for (std::size_t b = 0; b < bins.size(); ++b)
    if (luminance(bins[b].power) > 0) {
      bins[b].direction = normalize(centroid[b]);
      bins[b].x = bins[b].y = -1;
      clusters_.push_back(bins[b]);
    }
  residual_ = std::make_shared<EnvironmentMap>(residual, EnvMapping::latlong, env_->rotation_deg(), 1.0);
}

void EnvironmentIntegrator::splat_spikes(const SpecularLobe& lobe, Image& convolved) const {
  if (spikes_.empty()) return;
  // P(r) holds the lobe-averaged radiance, ∫ L (w·r)^n dw / (2pi/(n+1)); each spike adds its
  // power times (w·r)^n over that normalisation, at a few sub-texel points so that a texel
  // about as wide as the lobe spreads as a patch, not as a point.
  const Image& base = env_->level(0);
  const int W = convolved.width(), H = convolved.height();
  const double n = lobe.n;
  const double support = std::acos(std::pow(1e-6, 1 / n));  // angle where cos^n falls to 1e-6
  const double texel = kPi / base.height();
  const int sub = std::clamp(static_cast<int>(std::ceil(3 * texel * std::sqrt(n))), 1, 4);
  const double norm = (n + 1) / (2 * kPi);
  const double cos_support = std::cos(support);
  // Texel directions from per-row and per-column tables (no trigonometry per texel).
  std::vector<double> sin_lon(static_cast<std::size_t>(W)), cos_lon(static_cast<std::size_t>(W));
  for (int x = 0; x < W; ++x) {
    const double lon = kPi - 2 * kPi * (x + 0.5) / W;
    sin_lon[static_cast<std::size_t>(x)] = std::sin(lon);
    cos_lon[static_cast<std::size_t>(x)] = std::cos(lon);
  }
  // Sub-texel points of every spike, computed once.
  const std::size_t per = static_cast<std::size_t>(sub * sub);
  std::vector<Vec3> points(spikes_.size() * per);
  for (std::size_t k = 0; k < spikes_.size(); ++k)
    for (int j = 0; j < sub; ++j)
      for (int i = 0; i < sub; ++i)
        points[k * per + static_cast<std::size_t>(j * sub + i)] = latlong_direction(
            (spikes_[k].x + (i + 0.5) / sub) / base.width(), (spikes_[k].y + (j + 0.5) / sub) / base.height());
  parallel_for_rows(H, 2, [&](int y0, int y1, int) {
    for (std::size_t k = 0; k < spikes_.size(); ++k) {
      const Spike& sp = spikes_[k];
      const Vec3* pts = &points[k * per];
      const double lat_s = std::asin(std::clamp(sp.direction.y, -1.0, 1.0));
      double s_centre, t_centre;
      latlong_coords(sp.direction, s_centre, t_centre);
      const int xc = static_cast<int>(s_centre * W);
      for (int y = y0; y < y1; ++y) {
        const double lat = kPi / 2 - kPi * (y + 0.5) / H;
        if (std::abs(lat - lat_s) > support + texel) continue;
        const double sin_lat = std::sin(lat), cos_lat = std::cos(lat);
        // Longitude window of this row, widened towards the poles.
        const double half = std::min(kPi, (support + texel) / std::max(cos_lat, 1e-6));
        const int span = std::min(W / 2, static_cast<int>(std::ceil(half / (2 * kPi) * W)) + 1);
        for (int dx = -span; dx <= span - (2 * span + 1 > W ? 1 : 0); ++dx) {
          const int x = ((xc + dx) % W + W) % W;
          const Vec3 r{cos_lat * sin_lon[static_cast<std::size_t>(x)], sin_lat, cos_lat * cos_lon[static_cast<std::size_t>(x)]};
          LobeMoments add;
          bool any = false;
          for (std::size_t q = 0; q < per; ++q) {
            const double c = dot(r, pts[q]);
            if (c <= cos_support) continue;
            add.add(sp.power * std::exp(n * std::log(c)), pts[q]);
            any = true;
          }
          if (!any) continue;
          add.scale(norm / static_cast<double>(per));
          LobeMoments cur = LobeMoments::load(convolved, x, y);
          cur.radiance += add.radiance;
          for (int c = 0; c < 3; ++c) cur.moment[c] += add.moment[c];
          cur.store(convolved, x, y);
        }
      }
    }
  });
}

Vec3 EnvironmentIntegrator::irradiance(const Vec3& n) const {
  double s, t;
  latlong_coords(env_->to_map(n), s, t);
  // Map the vertex-centred rows onto the sampler's texel-centred convention.
  const int h = irradiance_table_.height();
  const double t_texel = (t * (h - 1) + 0.5) / h;
  return table_bilinear(irradiance_table_, s, t_texel, Edge::wrap);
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
      sum += residual_->radiance_filtered(w, samples->solid_angle[i] * std::exp2(kFilterBias)) * c;
    }
    total += mul(l.scaled_power(dl), sum) * (2 * kPi / (l.n + 1) / static_cast<double>(samples->local.size()));
    for (const Spike& sp : clusters_) {
      const Vec3 w = env_->to_world(sp.direction);
      const double c = dot(w, n);
      if (c > 0) total += mul(l.scaled_power(dot(w, d)), sp.power) * c;
    }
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
  const double norm = 2 * kPi / (s.lobe.n + 1);
  if (s.direct) return mul(s.lobe.scaled_power(dl), env_->radiance(axis)) * (norm * mean_cos);
  double u, v;
  latlong_coords(env_->to_map(axis), u, v);
  LobeMoments m = LobeMoments::bilinear(s.convolved, u, v);
  if (!s.spike_map.empty()) {
    const LobeMoments sm = LobeMoments::bilinear(s.spike_map, u, v);
    m.radiance += sm.radiance;
    for (int c = 0; c < 3; ++c) m.moment[c] += sm.moment[c];
  }
  // Exact linear part n·M, plus the horizon's clipping as if L were uniform over the lobe.
  const Vec3 n_map = env_->to_map(n);
  const double clip = mean_cos - dot(axis, n) * (s.lobe.n + 1) / (s.lobe.n + 2);
  const Vec3 reflected{std::max(0.0, dot(n_map, m.moment[0]) + m.radiance.x * clip),
                       std::max(0.0, dot(n_map, m.moment[1]) + m.radiance.y * clip),
                       std::max(0.0, dot(n_map, m.moment[2]) + m.radiance.z * clip)};
  return mul(s.lobe.scaled_power(dl), reflected) * norm;
}

Vec3 EnvironmentIntegrator::view_terms(const Vec3& n, const Vec3& wo) const {
  // A control variate: the moment approximation's errors (the horizon's clipping, read as if
  // the light were uniform over the lobe) change slowly with the view, so the table holds the
  // exact value less this at the camera's axis, and each pixel adds this at its own view. The
  // small bright sources are exact point lights, here as in the table.
  Vec3 total;
  for (const SharpLobe& m : wide_moments_) total += sharp_lobe(m, n, wo);
  for (const SpecularLobe& l : wide_) {
    const Vec3 d = l.axis_world(n, wo);
    for (const Spike& sp : clusters_) {
      const Vec3 w = env_->to_world(sp.direction);
      const double c = dot(w, n);
      if (c > 0) total += mul(l.scaled_power(dot(w, d)), sp.power) * c;
    }
  }
  return total;
}

Vec3 EnvironmentIntegrator::lobe_radiance(const Vec3& n, const Vec3& wo) const {
  Vec3 total;
  if (!wide_.empty()) {
    if (has_table_) {
      double s, t;
      octahedral_coords({dot(n, cam_right_), dot(n, cam_up_), dot(n, cam_back_)}, s, t);
      total += table_bilinear(wide_table_, s, t, Edge::clamp);
      if (corrected_) total += view_terms(n, wo);
    } else {
      total += wide_lobes_sampled(n, wo);
    }
  }
  for (const auto& s : sharp_) total += sharp_lobe(s, n, wo);
  return total;
}

MonteCarloReference::MonteCarloReference(std::shared_ptr<const EnvironmentMap> env) : env_(std::move(env)) {
  const Image& b = env_->level(0);
  width_ = b.width();
  height_ = b.height();
  cdf_.resize(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
  texel_solid_angle_.resize(static_cast<std::size_t>(height_));
  double total = 0;
  const double floor = 1e-3 * env_->mean_luminance() + 1e-12;
  for (int y = 0; y < height_; ++y) {
    const double lat_top = kPi / 2 - kPi * y / height_, lat_bottom = kPi / 2 - kPi * (y + 1) / height_;
    texel_solid_angle_[static_cast<std::size_t>(y)] = (2 * kPi / width_) * (std::sin(lat_top) - std::sin(lat_bottom));
    for (int x = 0; x < width_; ++x) {
      // A floor keeps dark texels reachable, so the mixture stays unbiased everywhere.
      const double w = (luminance(b.rgb_at(x, y)) + floor) *
                       texel_solid_angle_[static_cast<std::size_t>(y)];
      total += w;
      cdf_[static_cast<std::size_t>(y * width_ + x)] = total;
    }
  }
  for (double& c : cdf_) c /= total;
}

double MonteCarloReference::env_pdf(const Vec3& world_dir) const {
  double s, t;
  latlong_coords(env_->to_map(world_dir), s, t);
  const int x = std::clamp(static_cast<int>(s * width_), 0, width_ - 1);
  const int y = std::clamp(static_cast<int>(t * height_), 0, height_ - 1);
  const std::size_t k = static_cast<std::size_t>(y * width_ + x);
  const double p = cdf_[k] - (k > 0 ? cdf_[k - 1] : 0.0);
  return p / texel_solid_angle_[static_cast<std::size_t>(y)];
}

Vec3 MonteCarloReference::sample_env(double u1, double u2, double u3) const {
  const auto it = std::lower_bound(cdf_.begin(), cdf_.end(), u1);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - cdf_.begin()), cdf_.size() - 1);
  const int y = static_cast<int>(k) / width_, x = static_cast<int>(k) % width_;
  // Uniform in solid angle inside the texel: uniform longitude and uniform sin(latitude).
  const double lat_top = kPi / 2 - kPi * y / height_, lat_bottom = kPi / 2 - kPi * (y + 1) / height_;
  const double z = std::sin(lat_bottom) + u3 * (std::sin(lat_top) - std::sin(lat_bottom));
  const double lat = std::asin(std::clamp(z, -1.0, 1.0));
  const double s = (x + u2) / width_;
  return env_->to_world(latlong_direction(s, (kPi / 2 - lat) / kPi));
}

// Both estimators combine env-map importance sampling with sampling of the integrand's own
// shape (cosine, or the lobe) by the balance heuristic, half the samples from each.
Vec3 MonteCarloReference::irradiance(const Vec3& n, int samples, std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  const Frame f = Frame::around(n);
  Vec3 sum;
  const int half = std::max(1, samples / 2);
  for (int i = 0; i < half; ++i) {
    {  // cosine sample
      const double u = uniform01(rng), v = uniform01(rng);
      const double r = std::sqrt(u), phi = 2 * kPi * v;
      const Vec3 w = f.to_world({r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0, 1 - u))});
      const double c = dot(w, n);
      if (c > 0) sum += env_->radiance_nearest(w) * (c / (c / kPi + env_pdf(w)));
    }
    {  // environment sample
      const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
      const Vec3 w = sample_env(u1, u2, u3);
      const double c = dot(w, n);
      if (c > 0) sum += env_->radiance_nearest(w) * (c / (c / kPi + env_pdf(w)));
    }
  }
  return sum / static_cast<double>(half);
}

Vec3 MonteCarloReference::lobe_radiance(const LafortuneBrdf& brdf, const Vec3& n, const Vec3& wo, int samples,
                                        std::uint64_t seed) const {
  std::mt19937_64 rng(seed);
  Vec3 total;
  const int half = std::max(1, samples / 2);
  for (const auto& l : brdf.lobes()) {
    const Vec3 d = l.axis_world(n, wo);
    const double dl = length(d);
    if (dl <= 0) continue;
    const Vec3 axis = d / dl;
    const Frame f = Frame::around(axis);
    const Vec3 peak = l.scaled_power(dl);
    auto lobe_pdf = [&](const Vec3& w) {
      const double c = dot(w, axis);
      return c > 0 ? (l.n + 1) / (2 * kPi) * std::pow(c, l.n) : 0.0;
    };
    auto contribution = [&](const Vec3& w) {
      const double c = dot(w, n), ca = dot(w, axis);
      if (c <= 0 || ca <= 0) return Vec3{};
      const double value = std::pow(ca, l.n) * c;  // lobe shape times cosine (peak applied below)
      const double pdf = lobe_pdf(w) + env_pdf(w);
      return pdf > 0 ? env_->radiance_nearest(w) * (value / pdf) : Vec3{};
    };
    Vec3 sum;
    for (int i = 0; i < half; ++i) {
      const double u = uniform01(rng), v = uniform01(rng);
      const double cos_t = std::pow(u, 1.0 / (l.n + 1)), sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
      sum += contribution(f.to_world({sin_t * std::cos(2 * kPi * v), sin_t * std::sin(2 * kPi * v), cos_t}));
      const double u1 = uniform01(rng), u2 = uniform01(rng), u3 = uniform01(rng);
      sum += contribution(sample_env(u1, u2, u3));
    }
    total += mul(peak, sum) / static_cast<double>(half);
  }
  return total;
}

}  // namespace inkmat
