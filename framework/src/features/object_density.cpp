#include "poegrasp/features/object_density.hpp"

#include <algorithm>
#include <cmath>

#include "poegrasp/core/error.hpp"

namespace poegrasp {

ObjectDensity::ObjectDensity(const FeatureCloud& features, const KernelBandwidth& bw) : kernels_(features.features), bw_(bw) {
  if (kernels_.empty()) throw InputError("ObjectDensity: the feature cloud is empty");
  if (!(bw.sigma_p > 0) || !(bw.kappa_q > 0) || !(bw.sigma_r[0] > 0) || !(bw.sigma_r[1] > 0))
    throw InputError("ObjectDensity: bandwidth sigma_p, kappa_q and sigma_r must all be > 0");
}

double ObjectDensity::logDensity(const Pose& v, const Eigen::Vector2d& r) const {
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j) terms[j] = logKernel(v, r, kernels_[j].pose(), kernels_[j].r, bw_);
  return logSumExp(terms.data(), terms.size()) - std::log(static_cast<double>(kernels_.size()));
}

double ObjectDensity::logMarginal(const Eigen::Vector2d& r) const {
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j) terms[j] = logGaussianDiag2(r, kernels_[j].r, bw_.sigma_r);
  return logSumExp(terms.data(), terms.size()) - std::log(static_cast<double>(kernels_.size()));
}

double ObjectDensity::logConditional(const Pose& v, const Eigen::Vector2d& r) const {
  return logDensity(v, r) - logMarginal(r);
}

std::vector<double> ObjectDensity::conditionalWeights(const Eigen::Vector2d& r) const {
  std::vector<double> w(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j) w[j] = logGaussianDiag2(r, kernels_[j].r, bw_.sigma_r);
  const double lse = logSumExp(w.data(), w.size());
  for (double& x : w) x = std::isfinite(lse) ? std::exp(x - lse) : 1.0 / static_cast<double>(kernels_.size());
  return w;
}

ObjectDensity::Sample ObjectDensity::sample(Rng& rng) const {
  Sample s;
  s.kernel = static_cast<std::size_t>(rng.index(kernels_.size()));
  const SurfaceFeature& k = kernels_[s.kernel];
  s.v.p = sampleGaussian3(rng, k.p, bw_.sigma_p);
  s.v.q = sampleVmf(rng, k.q, bw_.kappa_q);
  s.r = k.r + Eigen::Vector2d(bw_.sigma_r[0] * rng.normal(), bw_.sigma_r[1] * rng.normal());
  return s;
}

ObjectDensity::Sample ObjectDensity::sampleConditional(const Eigen::Vector2d& r, Rng& rng) const {
  const std::vector<double> w = conditionalWeights(r);
  double u = rng.uniform(), acc = 0;
  std::size_t j = 0;
  for (; j + 1 < w.size(); ++j) {
    acc += w[j];
    if (u < acc) break;
  }
  Sample s;
  s.kernel = j;
  s.v.p = sampleGaussian3(rng, kernels_[j].p, bw_.sigma_p);
  s.v.q = sampleVmf(rng, kernels_[j].q, bw_.kappa_q);
  s.r = r;
  return s;
}

}  // namespace poegrasp
