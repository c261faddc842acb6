// Derivative-free local refinement of each candidate with NLopt (BOBYQA by default) on Eq. 23.
#pragma once
#include <string>

#include "../local/local_refinement.hpp"
#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp::optimisers {

struct NloptRefinementOptions {
  std::string algorithm = "bobyqa";  ///< bobyqa | cobyla | neldermead | sbplx
  int max_evaluations = 200;         ///< per candidate, [1, 1e6]
  int max_candidates = 0;            ///< refine only the best N by Eq. 23 (0: all)
  double xtol = 1e-5;                ///< relative x tolerance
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
