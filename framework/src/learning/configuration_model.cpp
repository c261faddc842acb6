#include "poegrasp/learning/configuration_model.hpp"

#include <algorithm>
#include <cmath>

#include "poegrasp/core/error.hpp"
#include "poegrasp/math/kernels.hpp"

namespace poegrasp {

void ConfigurationModelOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("configuration model option '") + f + "': " + why); };
  if (num_kernels < 2 || num_kernels > 100000) bad("num_kernels", "must be in [2, 100000]");
  if (!(beta > 0 && beta <= 10)) bad("beta", "must be in (0, 10]");
  if (!(sigma > 0 && sigma <= 1)) bad("sigma", "must be in (0, 1] rad");
  if (!(alpha >= 0 && std::isfinite(alpha))) bad("alpha", "must be >= 0");
}

ConfigurationModel::ConfigurationModel(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma,
                                       Eigen::VectorXd grasp, bool normalised)
    : kernels_(std::move(kernels)), weights_(std::move(weights)), sigma_(sigma), grasp_(std::move(grasp)) {
  double total = 0.0;
  for (double w : weights_) total += w;
  if (!(total > 0)) throw InputError("configuration model: weights sum to zero");
  cumulative_.resize(weights_.size());
  double acc = 0.0;
  for (std::size_t i = 0; i < weights_.size(); ++i) {
    if (!normalised) weights_[i] /= total;
    acc += weights_[i];
    cumulative_[i] = acc;
  }
}

double ConfigurationModel::logDensity(const Eigen::VectorXd& q) const {
  const int d = dimension();
  std::vector<double> terms(kernels_.size());
  for (std::size_t j = 0; j < kernels_.size(); ++j)
    terms[j] = std::log(weights_[j]) + logGaussianIso((q - kernels_[j]).squaredNorm(), sigma_, d);
  return logSumExp(terms.data(), terms.size());
}

Eigen::VectorXd ConfigurationModel::sample(Rng& rng) const {
  const double x = rng.uniform();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), x);
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), kernels_.size() - 1);
  Eigen::VectorXd q = kernels_[j];
  for (int i = 0; i < q.size(); ++i) q[i] += sigma_ * rng.normal();
  return q;
}

ConfigurationModel learnConfigurationModel(const Hand& hand, const Eigen::VectorXd& pregrasp, const Eigen::VectorXd& grasp,
                                           const ConfigurationModelOptions& o) {
  o.validate();
  const int d = hand.description().numJoints();
  if (pregrasp.size() != d || grasp.size() != d)
    throw InputError("configuration model: joint vectors must have " + std::to_string(d) + " entries");
  std::vector<Eigen::VectorXd> kernels;
  std::vector<double> weights;
  kernels.reserve(static_cast<std::size_t>(o.num_kernels));
  for (int k = 0; k < o.num_kernels; ++k) {
    const double gamma = -o.beta + 2.0 * o.beta * k / (o.num_kernels - 1);
    // Eq. 14; gamma < 0 extrapolates past the grasp, clamped to the joint limits.
    const Eigen::VectorXd h = hand.clampAndCouple((1.0 - gamma) * grasp + gamma * pregrasp);
    const double w = o.weight == ConfigurationModelOptions::Weight::Paper ? std::exp(-o.alpha * (h - grasp).squaredNorm())
                                                                           : std::exp(-std::abs(gamma));
    kernels.push_back(h);
    weights.push_back(w);
  }
  return ConfigurationModel(std::move(kernels), std::move(weights), o.sigma, grasp);
}

}  // namespace poegrasp
