// The direction field of flow hatching (direction_field.h). Directions are kept as
// double-angle vectors (cos 2 phi, sin 2 phi) in the view's y-down frame, phi = atan2(dy, dx),
// so that a line and its reverse are the same vector and averaging is meaningful.
#include <inkmat/ink/direction_field.h>

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <inkmat/core/blur.h>
#include <inkmat/core/parallel.h>
#include <inkmat/core/sampling.h>

namespace inkmat {

namespace {

cv::Mat plane_mat(const Image& img, int c) {
  return cv::Mat(img.height(), img.width(), CV_32F, const_cast<float*>(img.plane(c))).clone();
}

cv::Mat shrink(const cv::Mat& m, int gw, int gh) {
  cv::Mat out;
  cv::resize(m, out, cv::Size(gw, gh), 0, 0, cv::INTER_AREA);
  return out;
}

// A Gaussian blur; very wide ones (the crossing families' field) on a grid shrunk to keep sigma
// at 4 cells (area averaging in, bilinear out): the same cost at any sigma, and nothing lost of
// so smooth a result.
// The field is held at the frame (replicate): a reflected one would bend lines at the border.
constexpr BlurOptions kHoldTheEdge{BlurBorder::replicate};

void blur(cv::Mat& m, double sigma) {
  if (!(sigma > 0.3)) return;
  CV_Assert(m.isContinuous() && m.type() == CV_32F);
  const double shrink_by = sigma / 4;
  if (sigma < 12 || m.cols < 16 || m.rows < 16) {
    gaussian_blur_plane(m.ptr<float>(), m.cols, m.rows, sigma, kHoldTheEdge);
    return;
  }
  const cv::Size full = m.size(), small(std::max(4, static_cast<int>(std::lround(full.width / shrink_by))),
                                        std::max(4, static_cast<int>(std::lround(full.height / shrink_by))));
  cv::Mat s;
  cv::resize(m, s, small, 0, 0, cv::INTER_AREA);
  const double ss = sigma * small.width / full.width;
  gaussian_blur_plane(s.ptr<float>(), s.cols, s.rows, ss, kHoldTheEdge);
  cv::resize(s, m, full, 0, 0, cv::INTER_LINEAR);
}

// Structure tensor (E, F, G) of a set of planes' gradient on the grid, where the grid mask is
// full at both neighbours (central differences), else one-sided, else nothing.
void add_gradient_tensor(const std::vector<cv::Mat>& planes, const cv::Mat& full, cv::Mat& E, cv::Mat& F, cv::Mat& G) {
  const int gw = full.cols, gh = full.rows;
  auto ok = [&](int x, int y) { return x >= 0 && y >= 0 && x < gw && y < gh && full.at<float>(y, x) > 0.99f; };
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      if (!ok(x, y)) continue;
      const bool l = ok(x - 1, y), r = ok(x + 1, y), u = ok(x, y - 1), d = ok(x, y + 1);
      if (!(l || r) || !(u || d)) continue;
      double e = 0, f = 0, g = 0;
      for (const cv::Mat& p : planes) {
        const double gx = (r ? p.at<float>(y, x + 1) : p.at<float>(y, x)) - (l ? p.at<float>(y, x - 1) : p.at<float>(y, x));
        const double gy = (d ? p.at<float>(y + 1, x) : p.at<float>(y, x)) - (u ? p.at<float>(y - 1, x) : p.at<float>(y, x));
        const double sx = (l && r) ? 0.5 : 1.0, sy = (u && d) ? 0.5 : 1.0;
        e += gx * gx * sx * sx;
        f += gx * gy * sx * sy;
        g += gy * gy * sy * sy;
      }
      E.at<float>(y, x) += static_cast<float>(e);
      F.at<float>(y, x) += static_cast<float>(f);
      G.at<float>(y, x) += static_cast<float>(g);
    }
}

// The line direction (minor axis) of a tensor as a double-angle vector whose length is the
// coherence (lambda1 - lambda2) / (lambda1 + lambda2 + floor).
void add_minor_axis(const cv::Mat& E, const cv::Mat& F, const cv::Mat& G, double floor, double weight, cv::Mat& vc,
                    cv::Mat& vs) {
  for (int y = 0; y < E.rows; ++y)
    for (int x = 0; x < E.cols; ++x) {
      const double e = E.at<float>(y, x), f = F.at<float>(y, x), g = G.at<float>(y, x), tr = e + g;
      if (!(tr > 0)) continue;
      vc.at<float>(y, x) += static_cast<float>(weight * (g - e) / (tr + floor));
      vs.at<float>(y, x) += static_cast<float>(weight * -2 * f / (tr + floor));
    }
}

}  // namespace

DirectionField compute_direction_field(const DirectionFieldInputs& in, const DirectionFieldOptions& o) {
  DirectionField field;
  if (!in.mask || in.mask->empty()) return field;
  const Image& mask = *in.mask;
  const int W = mask.width(), H = mask.height();
  const double R = std::max(W, H);
  field.width_ = W;
  field.height_ = H;
  field.cell_ = std::max(1.0, R / 256.0);
  const int gw = std::max(1, static_cast<int>(std::lround(W / field.cell_)));
  const int gh = std::max(1, static_cast<int>(std::lround(H / field.cell_)));
  field.grid_w_ = gw;
  field.grid_h_ = gh;
  const double Rg = std::max(gw, gh);

  cv::Mat m_full(H, W, CV_32F);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) m_full.at<float>(y, x) = mask.at(x, y) >= 0.5f ? 1.0f : 0.0f;
  const cv::Mat m = shrink(m_full, gw, gh);
  cv::Mat vc = cv::Mat::zeros(gh, gw, CV_32F), vs = cv::Mat::zeros(gh, gw, CV_32F);
  double sigma_px = o.smoothing_fraction * R;

  const bool material = in.orientation_rad && in.uv && !in.uv->empty() && in.uv->width() == W && in.uv->height() == H &&
                        in.texture_width_px > 0 && in.texture_height_px > 0;
  if (material) {
    // The texture-space stroke direction (y down in the texture image) carried to the view.
    field.from_material_ = true;
    sigma_px = o.material_smoothing_fraction * R;
    const double dtx = std::cos(*in.orientation_rad), dty = -std::sin(*in.orientation_rad);
    const Image& uv = *in.uv;
    auto wrapped = [](double d) { return d - std::round(d); };
    cv::Mat c(H, W, CV_32F, cv::Scalar(0)), s(H, W, CV_32F, cv::Scalar(0));
    parallel_for_rows(H, 16, [&](int y0, int y1, int) {
      for (int y = y0; y < y1; ++y)
        for (int x = 0; x < W; ++x) {
          if (mask.at(x, y) < 0.5f) continue;
          const int xn = x + 1 < W && mask.at(x + 1, y) >= 0.5f ? x + 1 : (x > 0 && mask.at(x - 1, y) >= 0.5f ? x - 1 : -1);
          const int yn = y + 1 < H && mask.at(x, y + 1) >= 0.5f ? y + 1 : (y > 0 && mask.at(x, y - 1) >= 0.5f ? y - 1 : -1);
          if (xn < 0 || yn < 0) continue;
          const double hx = xn - x, hy = yn - y;
          // J = d(texture px) / d(view px); texture rows run down as v runs up.
          const double a = wrapped(uv.at(xn, y, 0) - uv.at(x, y, 0)) / hx * in.texture_width_px;
          const double b = wrapped(uv.at(x, yn, 0) - uv.at(x, y, 0)) / hy * in.texture_width_px;
          const double cc = -wrapped(uv.at(xn, y, 1) - uv.at(x, y, 1)) / hx * in.texture_height_px;
          const double d = -wrapped(uv.at(x, yn, 1) - uv.at(x, y, 1)) / hy * in.texture_height_px;
          const double det = a * d - b * cc;
          if (!(std::abs(det) > 1e-12) || !std::isfinite(det)) continue;
          const double sx = (d * dtx - b * dty) / det, sy = (-cc * dtx + a * dty) / det;
          const double n2 = sx * sx + sy * sy;
          if (!(n2 > 0) || !std::isfinite(n2)) continue;
          c.at<float>(y, x) = static_cast<float>((sx * sx - sy * sy) / n2);
          s.at<float>(y, x) = static_cast<float>(2 * sx * sy / n2);
        }
    });
    vc = shrink(c, gw, gh);
    vs = shrink(s, gw, gh);
  } else {
    const double floor = std::pow(0.5 / Rg, 2);
    const double pre = 1.0;  // grid cells: the tensors are smoothed a little before normalising
    if (in.normals && !in.normals->empty() && in.normals->width() == W && in.normals->height() == H &&
        in.normals->channels() >= 3) {
      std::vector<cv::Mat> planes;
      for (int ch = 0; ch < 3; ++ch) {
        cv::Mat p = plane_mat(*in.normals, ch).mul(m_full);
        planes.push_back(shrink(p, gw, gh));
      }
      // Smoothed over the object (normalised convolution): a low-poly mesh's facets turn into
      // the smooth form they approximate.
      cv::Mat mn = m.clone();
      const double sn = o.normal_smoothing_fraction * R / field.cell_;
      blur(mn, sn);
      for (cv::Mat& p : planes) blur(p, sn);
      for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) {
          const double mm = mn.at<float>(y, x);
          double n[3];
          for (int ch = 0; ch < 3; ++ch) n[ch] = mm > 1e-3 ? static_cast<double>(planes[static_cast<std::size_t>(ch)].at<float>(y, x)) / mm : 0;
          const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
          for (int ch = 0; ch < 3; ++ch)
            planes[static_cast<std::size_t>(ch)].at<float>(y, x) = static_cast<float>(len > 0 ? n[ch] / len : 0);
        }
      cv::Mat E = cv::Mat::zeros(gh, gw, CV_32F), F = E.clone(), G = E.clone();
      add_gradient_tensor(planes, m, E, F, G);
      blur(E, pre), blur(F, pre), blur(G, pre);
      add_minor_axis(E, F, G, floor, 1.0, vc, vs);
    }
    if (in.tone && !in.tone->empty() && in.tone->width() == W && in.tone->height() == H && o.tone_weight > 0) {
      cv::Mat t = shrink(plane_mat(*in.tone, 0).mul(m_full), gw, gh);
      for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x) {
          const float mm = m.at<float>(y, x);
          t.at<float>(y, x) = mm > 1e-3f ? t.at<float>(y, x) / mm : 0;
        }
      cv::Mat E = cv::Mat::zeros(gh, gw, CV_32F), F = E.clone(), G = E.clone();
      add_gradient_tensor({t}, m, E, F, G);
      blur(E, pre), blur(F, pre), blur(G, pre);
      add_minor_axis(E, F, G, floor, o.tone_weight, vc, vs);
    }
  }

  // Normalised convolution over the object, then unit vectors; the default where nothing is.
  const double sg = sigma_px / field.cell_;
  cv::Mat mc = vc.mul(m), ms = vs.mul(m), mb = m.clone();
  blur(mc, sg), blur(ms, sg), blur(mb, sg);
  const double c0 = std::cos(-2 * o.default_angle_rad), s0 = std::sin(-2 * o.default_angle_rad);
  field.c2_.assign(static_cast<std::size_t>(gw) * gh, static_cast<float>(c0));
  field.s2_.assign(static_cast<std::size_t>(gw) * gh, static_cast<float>(s0));
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      const double wb = mb.at<float>(y, x);
      if (!(wb > 1e-4)) continue;
      double c = static_cast<double>(mc.at<float>(y, x)) / wb + 1e-3 * c0, s = static_cast<double>(ms.at<float>(y, x)) / wb + 1e-3 * s0;
      const double len = std::hypot(c, s);
      if (!(len > 0) || !std::isfinite(len)) continue;
      field.c2_[static_cast<std::size_t>(y) * gw + x] = static_cast<float>(c / len);
      field.s2_[static_cast<std::size_t>(y) * gw + x] = static_cast<float>(s / len);
    }
  // The crossing families' field: the unit field smoothed again (its vectors cancel where it
  // curls round a point; there it keeps what the default gives).
  cv::Mat cc(gh, gw, CV_32F, field.c2_.data()), cs(gh, gw, CV_32F, field.s2_.data());
  cv::Mat bc = cc.mul(m), bs = cs.mul(m), bm = m.clone();
  const double sc = o.cross_smoothing_fraction * R / field.cell_;
  blur(bc, sc), blur(bs, sc), blur(bm, sc);
  field.c2_coarse_ = field.c2_;
  field.s2_coarse_ = field.s2_;
  for (int y = 0; y < gh; ++y)
    for (int x = 0; x < gw; ++x) {
      const double wb = bm.at<float>(y, x);
      if (!(wb > 1e-4)) continue;
      const double c = static_cast<double>(bc.at<float>(y, x)) / wb + 1e-3 * c0, s = static_cast<double>(bs.at<float>(y, x)) / wb + 1e-3 * s0;
      const double len = std::hypot(c, s);
      if (!(len > 0) || !std::isfinite(len)) continue;
      field.c2_coarse_[static_cast<std::size_t>(y) * gw + x] = static_cast<float>(c / len);
      field.s2_coarse_[static_cast<std::size_t>(y) * gw + x] = static_cast<float>(s / len);
    }
  return field;
}

Vec2 DirectionField::at(const Vec2& p, double angle_rad, const Vec2& prefer) const {
  return read(c2_, s2_, p, angle_rad, prefer);
}

Vec2 DirectionField::at_coarse(const Vec2& p, double angle_rad, const Vec2& prefer) const {
  return read(c2_coarse_, s2_coarse_, p, angle_rad, prefer);
}

Vec2 DirectionField::read(const std::vector<float>& c2, const std::vector<float>& s2, const Vec2& p, double angle_rad,
                          const Vec2& prefer) const {
  if (grid_w_ == 0) return {1, 0};
  const double sx = static_cast<double>(grid_w_) / width_, sy = static_cast<double>(grid_h_) / height_;
  const BilinearTaps taps = bilinear_taps(p.x * sx, p.y * sy, grid_w_, grid_h_, Edge::clamp, Edge::clamp);
  auto lerp = [&](const std::vector<float>& v) {
    return taps.mix([&](int x, int y) { return static_cast<double>(v[static_cast<std::size_t>(y) * grid_w_ + x]); });
  };
  const double c = lerp(c2), s = lerp(s2);
  const double phi = 0.5 * std::atan2(s, c) - angle_rad;  // displayed counter-clockwise = y-down clockwise
  Vec2 d{std::cos(phi), std::sin(phi)};
  if (d.x * prefer.x + d.y * prefer.y < 0) d = Vec2{-d.x, -d.y};
  return d;
}

Image DirectionField::to_image(const Image& mask) const {
  Image out(mask.width(), mask.height(), {"X", "Y"});
  if (empty()) return out;
  parallel_for_rows(mask.height(), 16, [&](int y0, int y1, int) {
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < mask.width(); ++x) {
        if (mask.at(x, y) < 0.5f) continue;
        const Vec2 d = at({x + 0.5, y + 0.5});
        out.at(x, y, 0) = static_cast<float>(d.x);
        out.at(x, y, 1) = static_cast<float>(d.y);
      }
  });
  return out;
}

}  // namespace inkmat
