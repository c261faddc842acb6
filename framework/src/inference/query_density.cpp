#include "poegrasp/inference/query_density.hpp"

#include <algorithm>
#include <cmath>

#include "poegrasp/core/error.hpp"

namespace poegrasp {

void QueryDensityOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("query density option '") + f + "': " + why); };
  if (num_kernels < 1 || num_kernels > 1000000) bad("num_kernels", "must be in [1, 1000000]");
  if (!(sigma_p_min > 0 && sigma_p_max >= sigma_p_min)) bad("sigma_p_min", "need 0 < sigma_p_min <= sigma_p_max");
  if (!(cutoff > 0 && cutoff <= 700)) bad("cutoff", "must be in (0, 700]");
  if (max_retries < 1) bad("max_retries", "must be >= 1");
  if (max_widenings < 0) bad("max_widenings", "must be >= 0");
  if (!(object_sigma_p > 0) || !(object_kappa_q > 0) || !(object_sigma_r > 0)) bad("object_sigma_p", "object bandwidths must be > 0");
}

QueryDensity::QueryDensity(int link, std::vector<Pose> kernels, std::vector<double> raw_weights, double sigma_p,
                           double kappa, double cutoff)
    : link_(link), poses_(std::move(kernels)), weights_(std::move(raw_weights)), sigma_p_(sigma_p), kappa_(kappa),
      cutoff_(cutoff) {
  if (poses_.size() != weights_.size() || poses_.empty()) throw InternalError("query density: bad kernel arrays");
  raw_weight_sum_ = 0.0;
  for (double w : weights_) raw_weight_sum_ += w;
  if (!(raw_weight_sum_ > 0)) throw InternalError("query density: weights sum to zero");
  log_weights_.resize(weights_.size());
  cumulative_.resize(weights_.size());
  double acc = 0.0;
  for (std::size_t j = 0; j < weights_.size(); ++j) {
    weights_[j] /= raw_weight_sum_;
    log_weights_[j] = std::log(weights_[j]);
    acc += weights_[j];
    cumulative_[j] = acc;
  }
  log_norm_ = -3.0 * (std::log(sigma_p_) + 0.5 * std::log(2.0 * M_PI)) + logVmfC4(kappa_) + kappa_ - std::log(2.0);
  floor_log_ = log_norm_ - std::log(static_cast<double>(poses_.size())) - cutoff_;
  // The index reports each kernel once only if its two quaternion signs cannot both be inside
  // the cut-off ball: cutoff < kappa / 2 (see pose_index.hpp). Otherwise use brute force.
  use_index_ = cutoff_ < 0.5 * kappa_;
  if (use_index_) index_ = PoseIndex(poses_, sigma_p_, kappa_);
}

double QueryDensity::logDensity(const Pose& s) const {
  if (!use_index_) return logDensityReference(s);
  // Sum relative to the largest term seen so far; exact log-sum-exp in one pass.
  double mx = -1e300, sum = 0.0;
  index_.radiusSearch(s, cutoff_, [&](std::uint32_t j, double d2) {
    const double t = log_weights_[j] - d2;
    if (t > mx) {
      sum = sum * std::exp(mx - t) + 1.0;
      mx = t;
    } else {
      sum += std::exp(t - mx);
    }
  });
  if (sum == 0.0) return floor_log_;
  return std::max(floor_log_, log_norm_ + mx + std::log(sum));
}

double QueryDensity::logDensityReference(const Pose& s) const {
  const double a = 1.0 / (2.0 * sigma_p_ * sigma_p_);
  double mx = -1e300, sum = 0.0;
  for (std::size_t j = 0; j < poses_.size(); ++j) {
    const double d2 = a * (poses_[j].p - s.p).squaredNorm() + kappa_ * (1.0 - quatAbsDot(poses_[j].q, s.q));
    if (d2 > cutoff_) continue;
    const double t = log_weights_[j] - d2;
    if (t > mx) {
      sum = sum * std::exp(mx - t) + 1.0;
      mx = t;
    } else {
      sum += std::exp(t - mx);
    }
  }
  if (sum == 0.0) return floor_log_;
  return std::max(floor_log_, log_norm_ + mx + std::log(sum));
}

Pose QueryDensity::sample(Rng& rng) const {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), rng.uniform());
  const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(it - cumulative_.begin()), poses_.size() - 1);
  return Pose(sampleGaussian3(rng, poses_[j].p, sigma_p_), sampleVmf(rng, poses_[j].q, kappa_));
}

QueryDensity buildQueryDensity(const ContactModel& model, const FeatureCloud& object, const QueryDensityOptions& o,
                               std::uint64_t seed) {
  o.validate();
  if (object.empty()) throw InputError("query density: the object cloud has no features");
  if (model.kernels().empty()) throw InternalError("query density: contact model has no kernels");
  std::vector<Pose> poses(static_cast<std::size_t>(o.num_kernels));
  std::vector<double> weights(poses.size(), 0.0);
  const std::size_t n = object.size();
  for (std::size_t j = 0; j < poses.size(); ++j) {
    Rng rng(seed, j);
    bool done = false;
    double scale = 1.0;
    for (int widen = 0; widen <= o.max_widenings && !done; ++widen, scale *= 2.0) {
      for (int attempt = 0; attempt < o.max_retries && !done; ++attempt) {
        // (v, r) ~ O(v, r), Eq. 9: a feature uniformly, perturbed by the object kernel.
        const SurfaceFeature& f = object.features[rng.index(n)];
        const Pose v(sampleGaussian3(rng, f.p, o.object_sigma_p), sampleVmf(rng, f.q, o.object_kappa_q));
        const Eigen::Vector2d r(f.r[0] + o.object_sigma_r * rng.normal(), f.r[1] + o.object_sigma_r * rng.normal());
        Pose u;
        if (!model.sampleConditional(r, rng, u, scale)) continue;  // u ~ M_i(u | r)
        poses[j] = v * u;                                           // s = v o u
        weights[j] = std::exp(model.logMarginal(r));                // w = M_i(r)
        done = weights[j] > 0;
      }
    }
    if (!done) {
      // No curvature of this object resembles the contact model's, even widened: the sample
      // stays with a tiny weight so the density remains defined; the type ranks low.
      const SurfaceFeature& f = object.features[rng.index(n)];
      Pose u;
      model.sampleConditional(model.kernels()[0].r, rng, u);
      poses[j] = f.pose() * u;
      weights[j] = 1e-300;
    }
  }
  double sigma_p = model.bandwidth().sigma_p;
  if (o.silverman) {
    // Silverman's rule of thumb in 3-D: sigma = (4 / (d + 2))^(1/(d+4)) n^(-1/(d+4)) * std,
    // with std the mean per-axis weighted standard deviation of the sampled positions.
    double wsum = 0.0;
    Vec3 mean = Vec3::Zero();
    for (std::size_t j = 0; j < poses.size(); ++j) {
      wsum += weights[j];
      mean += weights[j] * poses[j].p;
    }
    mean /= wsum;
    Vec3 var = Vec3::Zero();
    for (std::size_t j = 0; j < poses.size(); ++j) var += weights[j] * (poses[j].p - mean).cwiseAbs2();
    var /= wsum;
    const double sd = (var.cwiseSqrt().sum()) / 3.0;
    const double nn = static_cast<double>(poses.size());
    sigma_p = std::clamp(std::pow(4.0 / 5.0, 1.0 / 7.0) * std::pow(nn, -1.0 / 7.0) * sd, o.sigma_p_min, o.sigma_p_max);
  }
  return QueryDensity(model.link(), std::move(poses), std::move(weights), sigma_p, model.bandwidth().kappa_q, o.cutoff);
}

}  // namespace poegrasp
