#include <inkmat/material/lafortune.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <inkmat/core/quadrature.h>

namespace inkmat {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

double safe_log(double x) { return x > 0 ? std::log(x) : kNegInf; }

// Splits a classic per-channel lobe into SpecularLobes. When the three channels' (Cxy, Cz)
// are proportional (the usual case: the same shape, another strength) one lobe serves all
// channels; otherwise each channel gets its own lobe with the other channels switched off.
void compile_classic(const LafortuneLobeParams& p, std::vector<SpecularLobe>& out) {
  auto shape = [&](int c, double& cxy, double& cz, double& k) {
    const double a = p.cxy[c], b = p.cz[c];
    k = std::max(std::abs(a), std::abs(b));
    cxy = k > 0 ? a / k : 0;
    cz = k > 0 ? b / k : 0;
  };
  double cxy[3], cz[3], k[3];
  for (int c = 0; c < 3; ++c) shape(c, cxy[c], cz[c], k[c]);
  // Compare every active channel with the first active one (not with channel 0, which may
  // be switched off: then the other two channels would share a shape without a check).
  const int ref = k[0] > 0 ? 0 : (k[1] > 0 ? 1 : 2);
  bool shared = true;
  for (int c = 0; c < 3; ++c) {
    if (k[c] == 0) continue;
    if (std::abs(cxy[c] - cxy[ref]) > 1e-9 || std::abs(cz[c] - cz[ref]) > 1e-9) shared = false;
  }
  if (shared) {
    SpecularLobe lobe;
    lobe.cxy = cxy[ref];
    lobe.cz = cz[ref];
    lobe.n = p.n;
    lobe.log_scale = {p.n * safe_log(k[0]), p.n * safe_log(k[1]), p.n * safe_log(k[2])};
    if (p.n == 0) lobe.log_scale = {k[0] > 0 ? 0.0 : kNegInf, k[1] > 0 ? 0.0 : kNegInf, k[2] > 0 ? 0.0 : kNegInf};
    if (k[0] > 0 || k[1] > 0 || k[2] > 0) out.push_back(lobe);
    return;
  }
  for (int c = 0; c < 3; ++c) {
    if (k[c] == 0) continue;
    SpecularLobe lobe;
    lobe.cxy = cxy[c];
    lobe.cz = cz[c];
    lobe.n = p.n;
    Vec3 ls{kNegInf, kNegInf, kNegInf};
    const double v = p.n * std::log(k[c]);
    if (c == 0) ls.x = v; else if (c == 1) ls.y = v; else ls.z = v;
    lobe.log_scale = ls;
    out.push_back(lobe);
  }
}

void compile_ngan(const LafortuneLobeParams& p, std::vector<SpecularLobe>& out) {
  // The shape is shared by all channels (the fits give one Cxy, Cz); we take channel 0's.
  const double a = p.cxy.x, b = p.cz.x;
  const double m = std::max(std::abs(a), std::abs(b));
  if (m == 0) return;
  SpecularLobe lobe;
  lobe.cxy = a / m;
  lobe.cz = b / m;
  lobe.n = p.n;
  const double norm = (p.n + 2) / (2 * kPi);
  lobe.log_scale = {safe_log(p.rho_s.x * norm), safe_log(p.rho_s.y * norm), safe_log(p.rho_s.z * norm)};
  if (p.rho_s.x > 0 || p.rho_s.y > 0 || p.rho_s.z > 0) out.push_back(lobe);
}

}  // namespace

Vec3 SpecularLobe::scaled_power(double base) const {
  if (!(base > 0)) return {0, 0, 0};
  const double t = n * std::log(base);
  // One exp when the channels share a scale (the usual grey or single-strength lobe).
  if (log_scale.x == log_scale.y && log_scale.y == log_scale.z) {
    const double v = std::exp(log_scale.x + t);
    return {v, v, v};
  }
  return {std::exp(log_scale.x + t), std::exp(log_scale.y + t), std::exp(log_scale.z + t)};
}

Vec3 SpecularLobe::eval(const Vec3& wi, const Vec3& wo) const { return scaled_power(dot(wi, axis(wo))); }

LafortuneBrdf::LafortuneBrdf(const LafortuneParams& params) : params_(params) {
  for (const auto& lobe : params.lobes) {
    if (!std::isfinite(lobe.n) || lobe.n < 0) throw std::invalid_argument("Lafortune exponent must be finite and >= 0");
    if (params.form == LafortuneForm::classic) compile_classic(lobe, lobes_);
    else compile_ngan(lobe, lobes_);
  }
}

double LafortuneBrdf::max_exponent() const {
  double m = 0;
  for (const auto& l : lobes_) m = std::max(m, l.n);
  return m;
}

Vec3 LafortuneBrdf::eval_lobes(const Vec3& wi, const Vec3& wo) const {
  Vec3 sum;
  for (const auto& l : lobes_) sum += l.eval(wi, wo);
  return sum;
}

Vec3 LafortuneBrdf::eval(const Vec3& wi, const Vec3& wo) const {
  return params_.rho_d / kPi + eval_lobes(wi, wo);
}

Vec3 LafortuneBrdf::lobe_albedo(const Vec3& wo) const {
  // In the lobe's frame (z along the axis D), the lobe is exp(log_scale) |D|^n cos^n(theta).
  // Substituting s = cos(theta)^(n+1) makes the radial weight uniform, so a Gauss-Legendre
  // rule in s and a uniform rule in phi integrate the remaining smooth factor max(0, wi.z):
  //   integral = exp(log_scale) |D|^n 2pi/(n+1) * mean over the lobe of max(0, wi . N).
  static const GaussLegendre radial(96);
  constexpr int kPhi = 192;
  Vec3 total;
  for (const auto& l : lobes_) {
    const Vec3 d = l.axis(wo);
    const double dl = length(d);
    if (dl <= 0) continue;
    const Frame frame = Frame::around(d / dl);
    double mean_cos = 0;
    for (std::size_t i = 0; i < radial.x.size(); ++i) {
      const double s = 0.5 * (radial.x[i] + 1);  // s in (0,1)
      const double cos_t = std::pow(s, 1.0 / (l.n + 1));
      const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
      double ring = 0;
      for (int j = 0; j < kPhi; ++j) {
        const double phi = 2 * kPi * (j + 0.5) / kPhi;
        const Vec3 wi = frame.to_world({sin_t * std::cos(phi), sin_t * std::sin(phi), cos_t});
        ring += std::max(0.0, wi.z);
      }
      mean_cos += 0.5 * radial.w[i] * ring / kPhi;
    }
    const Vec3 peak = l.scaled_power(dl);
    total += peak * (2 * kPi / (l.n + 1) * mean_cos);
  }
  return total;
}

Vec3 LafortuneBrdf::albedo(const Vec3& wo) const { return params_.rho_d + lobe_albedo(wo); }

std::string LafortuneBrdf::summary() const {
  std::ostringstream os;
  os.precision(3);
  os << (params_.form == LafortuneForm::ngan ? "ngan" : "classic") << ", rho_d=(" << params_.rho_d.x << ","
     << params_.rho_d.y << "," << params_.rho_d.z << "), " << params_.lobes.size()
     << (params_.lobes.size() == 1 ? " lobe" : " lobes");
  for (const auto& l : params_.lobes) os << " n=" << l.n;
  return os.str();
}

}  // namespace inkmat
