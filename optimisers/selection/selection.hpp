// A selection step of Alg. 2 on its own (Sec. 4.2, Eq. 24-26): every candidate's Eq. 23 terms
// evaluated, then the best keep_fraction by Eq. 26 with the collision expert kept, ranked. The
// first stage of a chain that climbs between selections (docs/optimisers.md): simulated
// annealing with `steps: 1, selection_steps: [1]` selects the same candidates but then takes an
// annealing step on them, whose neighbour lists the next stage cannot use.
#pragma once
#include <vector>

#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp::optimisers {

struct SelectionOptions {
  double keep_fraction = 0.1;  ///< p of Alg. 2, (0, 1]
  void validate() const;
};

class Selection : public Optimiser {
 public:
  explicit Selection(SelectionOptions options);
  OptimiserReport optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const override;
  const SelectionOptions& options() const { return options_; }

 private:
  SelectionOptions options_;
};

}  // namespace poegrasp::optimisers
