#include "simulated_annealing.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/math/kernels.hpp"

namespace poegrasp::optimisers {

void SimulatedAnnealingOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("simulated annealing '") + f + "': " + why); };
  if (steps < 1 || steps > 100000) bad("steps", "must be in [1, 100000]");
  if (!(t_first > 0 && t_first <= 100)) bad("t_first", "must be in (0, 100]");
  if (!(t_last > 0 && t_last <= 100)) bad("t_last", "must be in (0, 100]");
  for (int s : selection_steps)
    if (s < 1 || s > steps) bad("selection_steps", "each step must be in [1, steps]");
  if (!(keep_fraction > 0 && keep_fraction <= 1)) bad("keep_fraction", "must be in (0, 1]");
  if (!(energy > 0)) bad("energy", "must be > 0");
  if (!(position_step >= 0) || !(orientation_kappa > 0) || !(joint_step >= 0)) bad("position_step", "proposal scales must be >= 0 (kappa > 0)");
}

SimulatedAnnealing::SimulatedAnnealing(SimulatedAnnealingOptions options) : options_(std::move(options)) { options_.validate(); }

void rankByNormalised(std::vector<Grasp>& grasps) {
  std::stable_sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.log_normalised != b.log_normalised) return a.log_normalised > b.log_normalised;
    return a.id < b.id;
  });
}

OptimiserReport SimulatedAnnealing::optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t seed) const {
  const auto t0 = std::chrono::steady_clock::now();
  const SimulatedAnnealingOptions& o = options_;
  const Hand& hand = *objective.scene().hand;
  OptimiserReport report;
  report.name = "simulated_annealing";
  report.candidates_in = grasps.size();
  objective.evaluateLikelihood(grasps);
  report.evaluations += grasps.size();
  std::vector<Grasp> proposals;
  std::vector<double> floors, draws;  // per candidate: its acceptance floor and uniform draw u
  std::vector<char> table_rejects;
  // The experts' memory of each candidate slot (the contact expert's neighbour lists), made when
  // first needed and anew after each selection step, which reorders the slots. Values never
  // depend on it.
  std::unique_ptr<Objective::Cache> cache;
  for (int k = 1; k <= o.steps; ++k) {
    interrupt::throwIfRequested();  // Ctrl-C: stop between steps (nothing is written half-way)
    if (std::find(o.selection_steps.begin(), o.selection_steps.end(), k) != o.selection_steps.end()) {
      // The terms of Eq. 23 are current (every grasp was evaluated when it was accepted), so
      // only the collision expert runs, and only where it can change what is kept.
      const std::size_t keep = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(o.keep_fraction * grasps.size())));
      report.collision_evaluations += objective.selectTop(grasps, keep);
      // Keep candidates of one type contiguous (experts evaluate per-type batches), in a
      // deterministic order.
      std::stable_sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
        return a.type != b.type ? a.type < b.type : a.id < b.id;
      });
      cache.reset();
    }
    const double t = o.steps == 1 ? o.t_first : o.t_first + (o.t_last - o.t_first) * (k - 1) / (o.steps - 1);
    // Proposals (reference-parameters.md, the original's): each candidate draws from its own
    // stream for this step, so the result does not depend on the thread count.
    proposals.resize(grasps.size());
    floors.resize(grasps.size());
    draws.resize(grasps.size());
    table_rejects.resize(grasps.size());
    const std::uint64_t step_seed = seed ^ (0xA24BAED4963EE407ULL * static_cast<std::uint64_t>(k));
    const std::uint64_t accept_seed = step_seed ^ 0x5851F42D4C957F2DULL;
    const double scale = o.energy * t;
    const double ninf = -std::numeric_limits<double>::infinity();
    objective.parallelFor(proposals.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t m = b; m < e; ++m) {
        // Element-wise copy into the same-sized buffers: no allocation after the first step.
        Grasp& g = proposals[m];
        g = grasps[m];
        Rng rng(step_seed, g.id);
        const double step = std::abs(rng.normal(0.0, o.position_step * t));
        g.wrist.p += rng.unitVector() * step;
        g.wrist.q = sampleVmf(rng, g.wrist.q, o.orientation_kappa / (t * t));
        for (Eigen::Index j = 0; j < g.joints.size(); ++j) g.joints[j] += rng.normal(0.0, o.joint_step * t);
        // Hand::clampAndCouple returns a new vector (one allocation per proposal, the only one
        // left in the loop; an in-place overload on Hand would remove it).
        g.joints = hand.clampAndCouple(g.joints);
        // The acceptance test below needs a proposal's exact value only if it might be
        // accepted. With u the step's uniform draw, a proposal is accepted iff delta >= 0 or
        // u < e^{delta / scale}, i.e. only if L_new > L_old + scale log u: that is its floor,
        // lowered by a margin that covers the rounding of exp, log and the subtraction, so a
        // proposal below it is rejected by the exact test too. Where u = 0 (floor -inf), the
        // grasp is not finite or bounded_acceptance is off, the exact value is computed.
        // A step through the table is never taken: the table is known, unlike the object's
        // hidden side, and grasps through it are pruned at the end anyway (Sec. 5.2).
        table_rejects[m] = o.bounded_acceptance && !grasps[m].table_collision;
        Rng accept(accept_seed, grasps[m].id);
        const double u = draws[m] = accept.uniform();
        const double l = grasps[m].log_likelihood;
        floors[m] = o.bounded_acceptance && u > 0 && std::isfinite(l)
                        ? l + scale * std::log(u) - (1e-8 * scale + 1e-11 * (1.0 + std::abs(l)))
                        : ninf;
      }
    });
    // Outcomes are those of evaluating every proposal in full (test_fast_paths,
    // BoundedAcceptanceAnnealsIdentically), at a fraction of the cost: most proposals are rejected.
    if (!cache) cache = objective.makeCache(proposals.size());
    objective.evaluateLikelihoodAbove(proposals, floors, table_rejects, *cache);
    report.evaluations += proposals.size();
    objective.parallelFor(grasps.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t m = b; m < e; ++m) {
        if (proposals[m].log_likelihood == ninf) continue;  // below its floor
        if (proposals[m].table_collision && !grasps[m].table_collision) continue;
        const double delta = proposals[m].log_likelihood - grasps[m].log_likelihood;
        if (delta >= 0 || draws[m] < std::exp(delta / scale)) std::swap(grasps[m], proposals[m]);
      }
    });
    if (k % 50 == 0 || k == o.steps) log::progress("simulated annealing", static_cast<std::size_t>(k), static_cast<std::size_t>(o.steps));
  }
  report.collision_evaluations += objective.selectTop(grasps, grasps.size());
  report.candidates_out = grasps.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace poegrasp::optimisers
