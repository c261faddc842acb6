// The kernel of Eq. 4: an isotropic Gaussian on position, a pair of antipodal von Mises-Fisher
// distributions on unit quaternions (Eq. 5) and an isotropic Gaussian on the curvature descriptor.
// Values are returned as logs so that products of experts never underflow.
#pragma once
#include <Eigen/Core>

#include "poegrasp/math/pose.hpp"
#include "poegrasp/math/random.hpp"

namespace poegrasp {

/// log I_1(kappa), the modified Bessel function of the first kind, stable for large kappa.
double logBesselI1(double kappa);

/// log C_4(kappa): the normalising constant of a von Mises-Fisher density on S^3,
/// C_4(k) = k / (4 pi^2 I_1(k)), so that C_4 e^{k mu.q} integrates to 1 over S^3 (area 2 pi^2).
double logVmfC4(double kappa);

/// log N_n(x | mu, sigma): isotropic Gaussian with standard deviation sigma in each of n dims,
/// given the squared distance |x - mu|^2.
inline double logGaussianIso(double squared_distance, double sigma, int n) {
  return -0.5 * squared_distance / (sigma * sigma) - n * (std::log(sigma) + 0.5 * std::log(2.0 * M_PI));
}

/// log Theta(q | mu, kappa) of Eq. 5: C_4(kappa) (e^{k mu.q} + e^{-k mu.q}) / 2.
/// Equal for q and -q. Integrates to 1 over S^3 (so to 2 over SO(3) as a double cover).
double logVmfAntipodal(const Quat& q, const Quat& mu, double kappa);
/// Same, from the absolute quaternion dot product d = |mu.q| in [0, 1].
double logVmfAntipodalFromDot(double abs_dot, double kappa);

/// A sample of the vMF on S^3 with mean mu and concentration kappa (Wood, 1994). Since the
/// kernel is antipodal, the sample's sign is irrelevant.
Quat sampleVmf(Rng& rng, const Quat& mu, double kappa);

/// A sample of the isotropic 3-D Gaussian N(mu, sigma^2 I).
inline Vec3 sampleGaussian3(Rng& rng, const Vec3& mu, double sigma) {
  return mu + sigma * Vec3(rng.normal(), rng.normal(), rng.normal());
}

/// Bandwidth of the kernel of Eq. 4: sigma_p (m), kappa_q (vMF concentration, the paper's
/// sigma_q), sigma_r (1/m, per curvature component).
struct KernelBandwidth {
  double sigma_p = 0.005;          ///< m, (0, inf); reference-parameters.md
  double kappa_q = 200.0;          ///< dimensionless, (0, inf); reference-parameters.md
  Eigen::Vector2d sigma_r{1.0, 1.0};  ///< 1/m per component, (0, inf)
};

/// log K(x | mu, sigma) of Eq. 4 for a pose and curvature feature.
double logKernel(const Pose& x, const Eigen::Vector2d& rx, const Pose& mu, const Eigen::Vector2d& rmu,
                 const KernelBandwidth& bw);

/// log N_2 with a diagonal bandwidth (sigma_r per component).
inline double logGaussianDiag2(const Eigen::Vector2d& r, const Eigen::Vector2d& mu, const Eigen::Vector2d& sigma) {
  const Eigen::Vector2d z = (r - mu).cwiseQuotient(sigma);
  return -0.5 * z.squaredNorm() - std::log(sigma[0]) - std::log(sigma[1]) - std::log(2.0 * M_PI);
}

/// log(sum_i exp(a_i)) without overflow; -inf for an empty range or all -inf.
double logSumExp(const double* a, std::size_t n);

}  // namespace poegrasp
