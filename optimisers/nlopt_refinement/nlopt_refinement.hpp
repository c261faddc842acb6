// Local refinement of each candidate with NLopt on Eq. 23: derivative-free (BOBYQA by default,
// COBYLA, Nelder-Mead, Subplex) or gradient-based with the experts' analytic gradients
// (L-BFGS, SLSQP, MMA, CCSAQ; Objective::likelihoodGradient).
#pragma once
#include <string>

#include "../local/local_refinement.hpp"
#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp::optimisers {

struct NloptRefinementOptions {
  std::string algorithm = "bobyqa";  ///< bobyqa | cobyla | neldermead | sbplx | lbfgs | slsqp | mma | ccsaq
  /// True for the gradient-based algorithms (lbfgs, slsqp, mma, ccsaq).
  bool usesGradient() const;
  int max_evaluations = 200;         ///< per candidate, [1, 1e6]
  int max_candidates = 0;            ///< refine only the best N by Eq. 23 (0: all)
  double xtol = 1e-5;                ///< relative x tolerance
  /// First trust-region / simplex steps: wrist position (m), wrist rotation (rad), joints (rad).
  /// 0 keeps NLopt's default: a quarter of the box, or 3/4 of the way to the nearer bound, which
  /// for a joint is 0.39 rad mid-range and a few hundredths near a limit. A uniform joint step
  /// on the scale of the contact kernels (0.02 rad moves a fingertip ~2 mm) spends BOBYQA's first
  /// 2n+1 probes better (docs/performance.md, Update 6: time to quality).
  double initial_step_position = 0.0;
  double initial_step_rotation = 0.0;
  double initial_step_joint = 0.0;
  /// What moves: "all" (the wrist's 6 and the independent joints), "wrist" (the hand shape kept)
  /// or "joints" (the wrist kept). Fewer variables need fewer evaluations (BOBYQA models the
  /// objective from 2n + 1 probes) at the cost of what the others could add.
  std::string variables = "all";
  LocalBounds bounds;
  void validate() const;
};

class NloptRefinement : public Optimiser {
 public:
  explicit NloptRefinement(NloptRefinementOptions options);
  OptimiserReport optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const override;

 private:
  NloptRefinementOptions options_;
};

}  // namespace poegrasp::optimisers
