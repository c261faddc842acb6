// The hand configuration model of Sec. 3.4: a kernel density C(h_c) over joint vectors built
// from configurations interpolated between the pre-grasp and the grasp and extrapolated past the
// grasp (Eq. 14-16).
#pragma once
#include <algorithm>
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "poegrasp/hand/hand.hpp"
#include "poegrasp/math/random.hpp"

namespace poegrasp {

struct ConfigurationModelOptions {
  int num_kernels = 1000;       ///< K_C, [2, 100000]
  double beta = 1.0;            ///< gamma range [-beta, beta] of Eq. 15, in units of the pre-grasp distance, (0, 10]
  double sigma = 0.015708;      ///< joint bandwidth, rad (pi/200), (0, 1]
  /// Eq. 16's weight exp(-alpha ||h(gamma) - h_g||^2) ("paper"), or the original's exp(-|gamma|).
  enum class Weight { Paper, Original } weight = Weight::Paper;
  double alpha = 1.0;           ///< 1/rad^2, [0, inf)
  void validate() const;
};

class ConfigurationModel {
 public:
  ConfigurationModel() = default;
  /// Weights are normalised to sum 1 unless `normalised` says they already are (a loaded file).
  ConfigurationModel(std::vector<Eigen::VectorXd> kernels, std::vector<double> weights, double sigma,
                     Eigen::VectorXd grasp, bool normalised = false);

  /// log C(h_c), Eq. 16, normalised (weights sum to 1, Gaussian normalised in D dimensions).
  /// Fast path: a ball tree over runs of consecutive kernels (they lie on the curve of Eq. 14,
  /// so a run is a short segment) skips every run whose best possible term is more than
  /// kPruneLog below the best term found; the skipped mass is below K_C e^-kPruneLog of the
  /// value, so it equals logDensityReference() within K_C e^-25 (< 1e-7 for K_C <= 1e4) absolute.
  /// A run of evenly spaced collinear kernels costs O(D) plus O(1) a kernel instead of O(D) a
  /// kernel. Where the whole model is at most kMaxRuns such runs (a learned model: Eq. 14's
  /// line, broken only where a joint meets a limit), no tree: each run's squared distances are
  /// a quadratic in the kernel's index, so only the window of kernels within kPruneLog of the
  /// best term is visited, O(D) a run plus O(1) a kernel of the window. No allocation.
  double logDensity(const Eigen::VectorXd& q) const;
  /// Same on a raw joint array of dimension() entries.
  double logDensity(const double* q) const;
  /// The brute-force reference: every kernel, exact log-sum-exp (the original loop).
  double logDensityReference(const Eigen::VectorXd& q) const;
  static constexpr double kPruneLog = 25.0;
  /// logDensityReference(q) and its gradient d log C / dq into grad[0 .. dimension()) (for
  /// gradient-based refinement): with s_j the kernels' softmax, -sum_j s_j (q - k_j) / sigma^2.
  /// Every kernel's distance; the exps of those within 40 nats of the largest term (the others
  /// change the value and the gradient by less than K_C e^-40 relative). On runs (runCount() >
  /// 0) only logDensity's windows, within kPruneLog of the best (K_C e^-25 relative).
  double logDensityGradient(const double* q, double* grad) const;
  /// h_c ~ C: a kernel by weight plus N(0, sigma^2) per joint; the caller clamps and couples.
  Eigen::VectorXd sample(Rng& rng) const;

  const std::vector<Eigen::VectorXd>& kernels() const { return kernels_; }
  const std::vector<double>& weights() const { return weights_; }
  double sigma() const { return sigma_; }
  const Eigen::VectorXd& grasp() const { return grasp_; }
  int dimension() const { return static_cast<int>(grasp_.size()); }
  /// How many runs of evenly spaced collinear kernels logDensity() visits (0: more than
  /// kMaxRuns, and the ball tree serves).
  std::size_t runCount() const { return runs_.size(); }

 private:
  std::vector<Eigen::VectorXd> kernels_;
  std::vector<double> weights_;
  std::vector<double> cumulative_;
  double sigma_ = 0.015708;
  Eigen::VectorXd grasp_;
  // Fast path: kernels flattened row-major (K_C x D), log weights, and a ball tree.
  struct Ball {
    std::uint32_t begin, end;
    std::int32_t left = -1, right = -1;
    double radius = 0.0, max_log_w = 0.0;
    std::uint32_t centre = 0;  // offset into centres_
    // A leaf whose kernels are evenly spaced on a line (k_{begin+i} = k_begin + i delta, as
    // Eq. 14 makes them wherever no joint meets a limit): delta's offset into deltas_ (kNone
    // otherwise) and |delta|^2. Its squared distances then follow a recurrence, O(1) a kernel.
    std::uint32_t delta = kNone;
    double delta2 = 0.0;
  };
  static constexpr std::uint32_t kNone = 0xffffffffu;
  // The kernels as runs of evenly spaced collinear kernels, k_{begin+j} = k_begin + j delta
  // (empty where there would be more than kMaxRuns: the tree serves).
  struct Run {
    std::uint32_t begin = 0, size = 0, delta = 0;  // delta: offset into deltas_
    double delta2 = 0.0, max_log_w = 0.0;
  };
  static constexpr std::size_t kMaxRuns = 32;
  std::vector<Run> runs_;
  // Where q stands against a run, s0 = |q - k_begin|^2 and e0 = (q - k_begin).delta, so that
  // kernel j of the run is at the squared distance s0 - 2 j e0 + j^2 |delta|^2 (runDistance2).
  struct RunSpot {
    double s0 = 0.0, e0 = 0.0;
  };
  static double runDistance2(const Run& run, const RunSpot& at, double j) {
    return std::max(0.0, at.s0 - j * (2.0 * at.e0 - j * run.delta2));
  }
  // The term of the run's kernel nearest the line's closest point to q.
  double nearestRunTerm(const Run& run, const RunSpot& at) const;
  // The kernels [lo, hi] of `run` whose terms can be within kPruneLog of `best` (finite), one
  // index of margin each side; false if there are none.
  bool runWindow(const Run& run, const RunSpot& at, double best, std::uint32_t& lo, std::uint32_t& hi) const;
  double logDensityRuns(const double* q) const;
  double gradientRuns(const double* q, double* grad) const;
  void buildIndex();
  int buildBall(std::uint32_t begin, std::uint32_t end);
  std::vector<double> flat_, log_w_, centres_, deltas_;
  std::vector<Ball> balls_;
  double inv2s2_ = 0.0, log_norm_ = 0.0;
};

/// Eq. 14-16: h(gamma) = (1 - gamma) h_g + gamma h_t for gamma in [-beta, beta], each clamped
/// and coupled by the hand, weighted as Eq. 16.
ConfigurationModel learnConfigurationModel(const Hand& hand, const Eigen::VectorXd& pregrasp,
                                           const Eigen::VectorXd& grasp, const ConfigurationModelOptions& options);

}  // namespace poegrasp
