// The object model density O(v, r) of Eq. 9: a kernel density over the surface features of an
// object, K_O equally weighted kernels (w_j = 1 / K_O) of Eq. 4, and its marginal O(r) (Eq. 6) and
// conditional O(v | r) (Eq. 7). All values are logs. Immutable; const methods are thread-safe.
#pragma once
#include <cstdint>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/math/kernels.hpp"
#include "poegrasp/math/random.hpp"

namespace poegrasp {

class ObjectDensity {
 public:
  /// InputError for an empty feature cloud or a non-positive bandwidth.
  ObjectDensity(const FeatureCloud& features, const KernelBandwidth& bandwidth);

  std::size_t size() const { return kernels_.size(); }
  const std::vector<SurfaceFeature>& kernels() const { return kernels_; }
  const KernelBandwidth& bandwidth() const { return bw_; }

  /// log O(v, r), Eq. 9: log (1/K_O) sum_j K(v, r | x_j, sigma).
  double logDensity(const Pose& v, const Eigen::Vector2d& r) const;
  /// log O(r), Eq. 6: log (1/K_O) sum_j N_2(r | r_j, sigma_r).
  double logMarginal(const Eigen::Vector2d& r) const;
  /// log O(v | r), Eq. 7: log O(v, r) - log O(r).
  double logConditional(const Pose& v, const Eigen::Vector2d& r) const;

  struct Sample {
    Pose v;
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    std::size_t kernel = 0;  ///< the kernel it was drawn from
  };
  /// (v, r) ~ O: a kernel uniformly, then position N_3(p_j, sigma_p), orientation vMF(q_j, kappa_q),
  /// curvature N_2(r_j, sigma_r).
  Sample sample(Rng& rng) const;
  /// v ~ O(v | r): a kernel with probability proportional to N_2(r | r_j, sigma_r) (Eq. 7), then its
  /// pose part. The returned r is the given one.
  Sample sampleConditional(const Eigen::Vector2d& r, Rng& rng) const;
  /// The normalised kernel weights of O(v | r) (sum 1).
  std::vector<double> conditionalWeights(const Eigen::Vector2d& r) const;

 private:
  std::vector<SurfaceFeature> kernels_;
  KernelBandwidth bw_;
};

}  // namespace poegrasp
