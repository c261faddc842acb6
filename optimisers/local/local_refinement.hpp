// Shared parameterisation of the local refinement optimisers (NLopt, Ceres): a grasp is moved by
// x = (dp [3, m], rotation vector [3, rad], independent joints [rad]) around its start, with box
// bounds; f(x) = log L^g (Eq. 23) of the moved grasp. Each candidate is refined independently
// (in parallel), so results do not depend on the thread count.
#pragma once
#include <vector>

#include "poegrasp/inference/objective.hpp"

namespace poegrasp::optimisers {

struct LocalBounds {
  double position = 0.01;  ///< m, |dp| per axis
  double rotation = 0.2;   ///< rad, per rotation-vector component
};

class LocalParameterisation {
 public:
  LocalParameterisation(const Hand& hand, const Grasp& start, const LocalBounds& bounds);
  int size() const { return static_cast<int>(lower_.size()); }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  std::vector<double> start() const;  ///< x of the starting grasp
  Grasp apply(const double* x) const; ///< the grasp at x (joints clamped and coupled)
  /// d f / dx at x from Objective::likelihoodGradient's gradient at apply(x): the wrist's
  /// position entries as they are, its rotation through the left Jacobian of exp at x's
  /// rotation vector, and each independent joint's entry plus its mimics' (times their
  /// multipliers, where the mimic is not held at a limit). dx has size() entries.
  void gradient(const double* x, const std::vector<double>& full, double* dx) const;

 private:
  const Hand& hand_;
  Grasp start_;
  std::vector<int> independent_;
  std::vector<double> lower_, upper_;
};

/// Evaluates Eq. 23 for every grasp and returns the indices of those to refine: all, or the
/// best `max_candidates` (> 0), best first (ties keep their order).
std::vector<std::size_t> refinementOrder(const Objective& objective, std::vector<Grasp>& grasps, int max_candidates);

/// log L (Eq. 23) of one grasp, through the objective's experts; with a cache (one slot, kept
/// for all the evaluations of one refinement: the contact expert's neighbour lists), the same
/// value, faster.
double logLikelihoodOf(const Objective& objective, Grasp& g, Objective::Cache* cache = nullptr);

/// logLikelihoodOf(g) for g = param.apply(x), and its gradient in x's coordinates into dx
/// (resized to param.size()): Objective::likelihoodGradient's, through
/// LocalParameterisation::gradient. `world` is scratch for the former.
double logLikelihoodGradientOf(const Objective& objective, const LocalParameterisation& param, const double* x, Grasp& g,
                               Objective::Cache* cache, std::vector<double>& world, std::vector<double>& dx);

}  // namespace poegrasp::optimisers
