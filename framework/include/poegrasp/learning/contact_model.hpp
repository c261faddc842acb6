// The contact model of Sec. 3.3: a kernel density M_i(u, r) over the pose u of hand link L_i
// relative to the frame of a nearby surface feature with curvature r (Eq. 10-13).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <limits>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/hand/hand.hpp"
#include "poegrasp/math/kernels.hpp"

namespace poegrasp {

/// Options of contact-model learning (numbers from reference-parameters.md).
struct ContactModelOptions {
  double cutoff = 0.01;       ///< delta of Eq. 11, m, (0, 0.1]
  double lambda = 50.0;       ///< lambda of Eq. 11, 1/m^2, [0, inf)
  int min_features = 50;      ///< a link with fewer features within delta gets no model, [1, inf)
  bool require_normal_facing = true;  ///< count a feature only if its normal faces the link
  double sigma_p = 0.005;     ///< kernel position bandwidth, m, (0, inf)
  double kappa_q = 200.0;     ///< kernel vMF concentration, (0, inf)
  /// Curvature bandwidth per component: scale * Scott's rule (n^(-1/6) * std of the model's
  /// features, the 2-D Gaussian case), floored at sigma_r_min. The original scaled PCL's
  /// curvature measure instead (reference-parameters.md); this is its analogue in 1/m.
  double sigma_r_scale = 1.0;  ///< dimensionless, (0, inf)
  double sigma_r_min = 5.0;    ///< 1/m, (0, inf): curvature noise of a 15 mm neighbourhood
  void validate() const;       ///< InputError naming the bad field
};

/// One kernel of Eq. 13: link pose u relative to a feature frame, the feature's curvature, and
/// its weight w_ij (Eq. 11).
struct ContactKernel {
  Pose u;
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  double weight = 0.0;
};

/// M_i(u, r), Eq. 13, with its marginal M_i(r) (Eq. 6) and conditional M_i(u | r) (Eq. 7).
class ContactModel {
 public:
  ContactModel() = default;
  /// Kernels with raw weights w_ij (Eq. 11); they are normalised here and their sum kept.
  ContactModel(int link, std::string link_name, std::vector<ContactKernel> kernels, KernelBandwidth bw);
  /// Kernels whose weights are already normalised (a loaded model file): bit-exact round trips.
  static ContactModel fromNormalised(int link, std::string link_name, std::vector<ContactKernel> kernels,
                                     KernelBandwidth bw, double weight_sum);

  int link() const { return link_; }
  const std::string& linkName() const { return link_name_; }
  const std::vector<ContactKernel>& kernels() const { return kernels_; }
  const KernelBandwidth& bandwidth() const { return bw_; }
  /// Sum of the raw weights w_ij before normalisation (Eq. 13's Z).
  double weightSum() const { return weight_sum_; }

  /// log M_i(u, r), normalised (weights sum to 1).
  double logDensity(const Pose& u, const Eigen::Vector2d& r) const;
  /// log M_i(r) = log sum_j w_j N_2(r | r_j, sigma_r) (Eq. 6). Fast path: precomputed log
  /// weights in a flat layout, no allocation; equals logMarginalReference() within 1e-12 relative.
  double logMarginal(const Eigen::Vector2d& r) const;
  /// The brute-force reference of logMarginal (per-kernel logs, a temporary vector).
  double logMarginalReference(const Eigen::Vector2d& r) const;
  /// log M_i(u | r) = log M_i(u, r) - log M_i(r) (Eq. 7).
  double logConditional(const Pose& u, const Eigen::Vector2d& r) const;
  /// A sample u ~ M_i(u | r): a kernel drawn with probability proportional to w_j N_2(r | r_j),
  /// then its pose perturbed by the kernel. Returns false if r matches no kernel (all weights 0).
  /// Same draws as sampleConditionalReference() (one uniform, then the kernel perturbation); the
  /// pick can differ only where the uniform falls within rounding (~1e-15) of a cumulative weight.
  /// With `log_marginal`, also returns log sum_j w_j N_2(r | r_j, scale sigma_r), computed in the
  /// same pass: at scale 1 this is logMarginal(r) (within 1e-15 relative), which Alg. 1 needs as
  /// the sample's weight, so the kernels are not scanned a second time.
  /// With `scratch` (buffers the caller keeps between calls, resized here), Alg. 1's fast pass:
  /// each term is computed once, in single precision (16 lanes instead of 8; Alg. 1's ~2e8 terms
  /// a one-view plan are most of its query densities' time), relative to the largest, summed in
  /// blocks of 64 (sixteen lanes each, added in double in a written-out order: the same value on
  /// every instruction set), and the pick finds its block from the blocks' running totals, its
  /// run of 16 within the block from the runs' sums, then its kernel within the run. Single precision moves each term by ~1e-7 relative, so *log_marginal is
  /// within 1e-6 + 3e-7 (c - log M) of logMarginal(r), c being the log of the Gaussian's peak
  /// (~2e-6 where M(r) matters; test_fast_paths), and the pick can differ from the reference's
  /// where the uniform falls within ~1e-6 of a cumulative weight.
  struct Scratch {
    std::vector<float> terms;
    std::vector<double> blocks;
  };
  bool sampleConditional(const Eigen::Vector2d& r, Rng& rng, Pose& u, double bandwidth_scale = 1.0,
                         double* log_marginal = nullptr, Scratch* scratch = nullptr) const;
  bool sampleConditionalReference(const Eigen::Vector2d& r, Rng& rng, Pose& u, double bandwidth_scale = 1.0) const;

 private:
  void prepare();  // builds the flat arrays of the fast paths
  // Fast-path layout: curvatures and log weights as separate arrays (vectorisable loops).
  std::vector<double> r0_, r1_, log_w_;
  // The same in single precision for the scratch pass: curvatures relative to their mean (so
  // the differences keep their digits), in units of sqrt(2) sigma_r, and log weights relative to
  // their maximum.
  std::vector<float> r0f_, r1f_, log_wf_;
  double r_mean_[2] = {0.0, 0.0}, r_scale_[2] = {1.0, 1.0};
  double log_peak_ = 0.0;  // log of N_2's peak at sigma_r: -log sigma_0 - log sigma_1 - log 2 pi
  double max_log_w_ = -std::numeric_limits<double>::infinity();  // bounds every term with c (Terms)
  int link_ = -1;
  std::string link_name_;
  std::vector<ContactKernel> kernels_;  // weights normalised to sum 1
  KernelBandwidth bw_;
  double weight_sum_ = 0.0;
};

/// Learns M_i for link `link` (Eq. 11-13) from the link poses of the demonstrated grasp and the
/// training object's features. Returns nothing if fewer than min_features fall within the cut-off.
std::optional<ContactModel> learnContactModel(const Hand& hand, const std::vector<Pose>& link_poses, int link,
                                              const FeatureCloud& features, const ContactModelOptions& options);

/// Unsigned distance from a world point to a link's surface (min over its convex pieces), with the
/// nearest surface point. Points inside the link have the distance to the nearest face.
double distanceToLink(const HandLink& link, const Pose& link_pose, const Vec3& point, Vec3* nearest);

}  // namespace poegrasp
