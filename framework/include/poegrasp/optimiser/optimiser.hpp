// The Optimiser interface: improves a set of grasp candidates in place. Optimisers chain: a
// config can run simulated annealing alone, a local optimiser alone, or SA then refinement.
// Determinism: candidate g draws only from Rng(seed, g.id) (and streams split from it).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/inference/grasp.hpp"
#include "poegrasp/inference/objective.hpp"

namespace poegrasp {

struct OptimiserReport {
  std::string name;
  double seconds = 0.0;
  std::size_t evaluations = 0;  ///< evaluations of Eq. 23 (one per candidate per call)
  std::size_t collision_evaluations = 0;  ///< collision expert evaluations (selection steps)
  std::size_t candidates_in = 0, candidates_out = 0;
};

class Optimiser : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::Optimiser; }
  /// Improves `grasps` in place (it may also drop candidates at selection steps). On return every
  /// grasp has its likelihood terms filled (evaluateLikelihood or evaluateSelection).
  virtual OptimiserReport optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const = 0;
};

}  // namespace poegrasp
