#include "selection.hpp"

#include <chrono>
#include <cmath>

#include "poegrasp/core/error.hpp"

namespace poegrasp::optimisers {

void SelectionOptions::validate() const {
  if (!(keep_fraction > 0 && keep_fraction <= 1)) throw InputError("selection 'keep_fraction': must be in (0, 1]");
}

Selection::Selection(SelectionOptions options) : options_(options) { options_.validate(); }

OptimiserReport Selection::optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t) const {
  const auto t0 = std::chrono::steady_clock::now();
  OptimiserReport report;
  report.name = "selection";
  report.candidates_in = grasps.size();
  objective.evaluateLikelihood(grasps);
  report.evaluations = grasps.size();
  // The same count as simulated annealing's selection steps keep.
  const std::size_t keep =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options_.keep_fraction * static_cast<double>(grasps.size()))));
  if (!grasps.empty()) report.collision_evaluations = objective.selectTop(grasps, keep);
  report.candidates_out = grasps.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace poegrasp::optimisers
