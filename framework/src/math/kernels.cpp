#include "poegrasp/math/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace poegrasp {

double logBesselI1(double kappa) {
  if (kappa <= 0.0) return -std::numeric_limits<double>::infinity();
  if (kappa < 500.0) return std::log(std::cyl_bessel_i(1.0, kappa));
  // Asymptotic expansion I_1(x) ~ e^x / sqrt(2 pi x) (1 - 3/(8x) - 15/(128x^2) - 315/(3072 x^3));
  // at x >= 500 the truncation error is below 1e-12 relative.
  const double x = kappa;
  const double series = 1.0 - 3.0 / (8.0 * x) - 15.0 / (128.0 * x * x) - 315.0 / (3072.0 * x * x * x);
  return x - 0.5 * std::log(2.0 * M_PI * x) + std::log(series);
}

double logVmfC4(double kappa) { return std::log(kappa) - std::log(4.0 * M_PI * M_PI) - logBesselI1(kappa); }

double logVmfAntipodalFromDot(double abs_dot, double kappa) {
  const double d = std::min(1.0, std::abs(abs_dot));
  // (e^{kd} + e^{-kd}) / 2 = e^{kd} (1 + e^{-2kd}) / 2, computed without overflow.
  return logVmfC4(kappa) + kappa * d + std::log1p(std::exp(-2.0 * kappa * d)) - std::log(2.0);
}

double logVmfAntipodal(const Quat& q, const Quat& mu, double kappa) {
  return logVmfAntipodalFromDot(quatAbsDot(q, mu), kappa);
}

Quat sampleVmf(Rng& rng, const Quat& mu, double kappa) {
  // Wood (1994) for the dimension p = 4: sample w = cos(angle to mu) by rejection, then a
  // uniform direction in the tangent space. The sample about the identity is then rotated onto
  // mu by left multiplication, an isometry of S^3, so the density becomes C e^{k mu.q}.
  if (kappa <= 1e-9) return rng.uniformRotation();
  constexpr double m = 3.0;  // p - 1
  // Wood's constants depend on kappa only; callers alternate between few concentrations (Alg. 1
  // draws two per sample: the object model's and the contact model's), so the last two are kept
  // per thread: a sqrt and a log a call saved, the same values.
  struct Constants {
    double kappa = -1.0, b = 0.0, x0 = 0.0, c = 0.0;
  };
  thread_local Constants cache[2];
  thread_local int next = 0;
  const Constants* k = cache[0].kappa == kappa ? &cache[0] : cache[1].kappa == kappa ? &cache[1] : nullptr;
  if (!k) {
    Constants& n = cache[next];
    next ^= 1;
    n.kappa = kappa;
    n.b = (-2.0 * kappa + std::sqrt(4.0 * kappa * kappa + m * m)) / m;
    n.x0 = (1.0 - n.b) / (1.0 + n.b);
    n.c = kappa * n.x0 + m * std::log(1.0 - n.x0 * n.x0);
    k = &n;
  }
  const double b = k->b, x0 = k->x0, c = k->c;
  double w = 1.0;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    // z ~ Beta(3/2, 3/2): (1 + x) / 2 with x the first coordinate of a uniform point in the disc.
    double x, y;
    do {
      x = rng.uniform(-1.0, 1.0);
      y = rng.uniform(-1.0, 1.0);
    } while (x * x + y * y > 1.0);
    const double z = 0.5 * (1.0 + x);
    w = (1.0 - (1.0 + b) * z) / (1.0 - (1.0 - b) * z);
    const double u = rng.uniform();
    // Accept if log(t) >= log(u), t the acceptance ratio. log u <= u - 1, so log(t) >= u - 1
    // accepts without the second log (most draws: t is near 1 for the concentrations used); the
    // same decisions, so the same samples.
    const double log_t = kappa * w + m * std::log(1.0 - x0 * w) - c;
    if (log_t >= u - 1.0 || log_t >= std::log(std::max(u, 1e-300))) break;
  }
  const Vec3 v = rng.unitVector() * std::sqrt(std::max(0.0, 1.0 - w * w));
  const Quat around_identity(w, v.x(), v.y(), v.z());
  return (mu * around_identity).normalized();
}

double logKernel(const Pose& x, const Eigen::Vector2d& rx, const Pose& mu, const Eigen::Vector2d& rmu,
                 const KernelBandwidth& bw) {
  return logGaussianIso((x.p - mu.p).squaredNorm(), bw.sigma_p, 3) + logVmfAntipodal(x.q, mu.q, bw.kappa_q) +
         logGaussianDiag2(rx, rmu, bw.sigma_r);
}

double logSumExp(const double* a, std::size_t n) {
  double mx = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) mx = std::max(mx, a[i]);
  if (!std::isfinite(mx)) return mx;
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += std::exp(a[i] - mx);
  return mx + std::log(s);
}

}  // namespace poegrasp
