// Local refinement of each candidate with Ceres: the negative log product of experts (Eq. 23) as
// a residual, r(x) = sqrt(2 (M - log L(x))), minimised with a trust-region method, with numeric
// (central) derivatives or the experts' analytic gradient (dr/dx = -(d log L/dx) / r;
// Objective::likelihoodGradient). M is the start's log L plus a margin, so r stays real where it
// matters.
#pragma once
#include "../local/local_refinement.hpp"
#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp::optimisers {

struct CeresRefinementOptions {
  int max_iterations = 20;   ///< trust-region iterations per candidate, [1, 10000]
  int max_candidates = 0;    ///< refine only the best N by Eq. 23 (0: all)
  double margin = 100.0;     ///< M - log L(start), (0, 1e6]
  double relative_step = 1e-4;  ///< numeric differentiation step, (0, 0.1]
  /// The Jacobian: central differences (2n + 1 evaluations of Eq. 23 per iteration) or the
  /// analytic gradient (one evaluation and its gradient, about three evaluations' cost).
  bool analytic = false;
  LocalBounds bounds;
  void validate() const;
};

class CeresRefinement : public Optimiser {
 public:
  explicit CeresRefinement(CeresRefinementOptions options);
  OptimiserReport optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const override;

 private:
  CeresRefinementOptions options_;
};

}  // namespace poegrasp::optimisers
