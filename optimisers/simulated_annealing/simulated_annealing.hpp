// Simulated annealing with selection steps, exactly as Alg. 2 (Sec. 4.2): K steps with the
// temperature declining linearly from T1 to TK; at each selection step every candidate is ranked
// by Eq. 26 (with the collision expert) and only the top p % are kept; in every step each
// candidate takes one annealing step on Eq. 23 (the collision expert never enters the
// acceptance test, footnote 2).
#pragma once
#include <vector>

#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp::optimisers {

struct SimulatedAnnealingOptions {
  int steps = 500;                        ///< K, [1, 100000]
  double t_first = 1.0;                   ///< T_1, (0, 100]
  double t_last = 0.1;                    ///< T_K, (0, 100]
  std::vector<int> selection_steps{1, 50};  ///< 1-based steps k at which selection runs
  double keep_fraction = 0.1;             ///< p, (0, 1]
  double energy = 0.05;                   ///< acceptance scale: accept with exp(dL / (energy T)), (0, inf)
  double position_step = 0.002;           ///< m at T = 1: |N(0, position_step T)| along a random direction
  double orientation_kappa = 1000.0;      ///< vMF concentration at T = 1, divided by T^2
  double joint_step = 0.015708;           ///< rad at T = 1: N(0, joint_step T) per joint
  /// Evaluate a proposal only as far as its acceptance test needs (Objective::evaluateLikelihoodAbove):
  /// the same grasps, faster. Off: every proposal in full (the reference of the fast path).
  bool bounded_acceptance = true;
  void validate() const;
};

class SimulatedAnnealing : public Optimiser {
 public:
  explicit SimulatedAnnealing(SimulatedAnnealingOptions options);
  OptimiserReport optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const override;
  const SimulatedAnnealingOptions& options() const { return options_; }

 private:
  SimulatedAnnealingOptions options_;
};

/// Ranks by log_normalised (Eq. 26), best first; ties broken by id so the order is total.
void rankByNormalised(std::vector<Grasp>& grasps);

}  // namespace poegrasp::optimisers
