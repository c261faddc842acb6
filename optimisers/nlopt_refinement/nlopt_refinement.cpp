#include "nlopt_refinement.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "poegrasp/core/error.hpp"

namespace poegrasp::optimisers {

void NloptRefinementOptions::validate() const {
  if (algorithm != "bobyqa" && algorithm != "cobyla" && algorithm != "neldermead" && algorithm != "sbplx" && !usesGradient())
    throw InputError("nlopt refinement 'algorithm': '" + algorithm +
                     "' is not one of bobyqa, cobyla, neldermead, sbplx, lbfgs, slsqp, mma, ccsaq");
  if (max_evaluations < 1 || max_evaluations > 1000000) throw InputError("nlopt refinement 'max_evaluations': must be in [1, 1e6]");
  if (max_candidates < 0) throw InputError("nlopt refinement 'max_candidates': must be >= 0");
  if (!(xtol > 0)) throw InputError("nlopt refinement 'xtol': must be > 0");
  if (!(initial_step_position >= 0) || !(initial_step_rotation >= 0) || !(initial_step_joint >= 0))
    throw InputError("nlopt refinement 'initial_step_*': must be >= 0 (0: NLopt's default)");
  if (variables != "all" && variables != "wrist" && variables != "joints")
    throw InputError("nlopt refinement 'variables': '" + variables + "' is not one of all, wrist, joints");
}

bool NloptRefinementOptions::usesGradient() const {
  return algorithm == "lbfgs" || algorithm == "slsqp" || algorithm == "mma" || algorithm == "ccsaq";
}

NloptRefinement::NloptRefinement(NloptRefinementOptions options) : options_(std::move(options)) { options_.validate(); }

namespace {

nlopt::algorithm algorithmOf(const std::string& name) {
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "lbfgs") return nlopt::LD_LBFGS;
  if (name == "slsqp") return nlopt::LD_SLSQP;
  if (name == "mma") return nlopt::LD_MMA;
  if (name == "ccsaq") return nlopt::LD_CCSAQ;
  return nlopt::LN_BOBYQA;
}

struct CallbackData {
  const Objective* objective = nullptr;
  const LocalParameterisation* param = nullptr;
  nlopt::opt* opt = nullptr;
  Objective::Cache* cache = nullptr;  // one slot: this candidate's probes
  std::vector<double> full;           // the parameterisation's x; NLopt moves full[moved[i]]
  std::vector<double> world, dx;      // gradients: Objective::likelihoodGradient's, then in x
  const std::vector<std::size_t>* moved = nullptr;
  std::size_t evaluations = 0;
  double best = -1e300;
  Grasp best_grasp;
  std::exception_ptr error;
};

// NLopt's C callback: no exception may cross it; a failure stops the run and is rethrown after.
double callback(unsigned n, const double* x, double* grad, void* data) {
  (void)n;
  auto* d = static_cast<CallbackData*>(data);
  try {
    for (std::size_t i = 0; i < d->moved->size(); ++i) d->full[(*d->moved)[i]] = x[i];
    Grasp g = d->param->apply(d->full.data());
    double v;
    if (grad) {  // a gradient algorithm: the value and its gradient in one pass
      v = logLikelihoodGradientOf(*d->objective, *d->param, d->full.data(), g, d->cache, d->world, d->dx);
      for (std::size_t i = 0; i < d->moved->size(); ++i) grad[i] = std::isfinite(v) ? d->dx[(*d->moved)[i]] : 0.0;
    } else {
      v = logLikelihoodOf(*d->objective, g, d->cache);
    }
    ++d->evaluations;
    if (v > d->best) {
      d->best = v;
      d->best_grasp = g;
    }
    return std::isfinite(v) ? v : -1e300;
  } catch (...) {
    d->error = std::current_exception();
    d->opt->force_stop();
    return -1e300;
  }
}

}  // namespace

OptimiserReport NloptRefinement::optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t) const {
  const auto t0 = std::chrono::steady_clock::now();
  OptimiserReport report;
  report.name = "nlopt_refinement";
  report.candidates_in = grasps.size();
  if (options_.usesGradient())
    objective.requireGradient("nlopt refinement 'algorithm': " + options_.algorithm,
                    "use a derivative-free algorithm: bobyqa, cobyla, neldermead, sbplx");
  const std::vector<std::size_t> order = refinementOrder(objective, grasps, options_.max_candidates);
  std::atomic<std::size_t> evaluations{0};
  const Hand& hand = *objective.scene().hand;
  objective.parallelFor(order.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      Grasp& g = grasps[order[k]];
      LocalParameterisation param(hand, g, options_.bounds);
      // The coordinates NLopt moves (the wrist's are the first 6); the others stay at the start.
      std::vector<std::size_t> moved;
      for (int i = 0; i < param.size(); ++i)
        if (options_.variables == "all" || (options_.variables == "wrist") == (i < 6)) moved.push_back(static_cast<std::size_t>(i));
      auto pick = [&](const std::vector<double>& v) {
        std::vector<double> out;
        for (std::size_t i : moved) out.push_back(v[i]);
        return out;
      };
      nlopt::opt opt(algorithmOf(options_.algorithm), static_cast<unsigned>(moved.size()));
      CallbackData data;
      data.full = param.start();
      data.moved = &moved;
      const std::unique_ptr<Objective::Cache> cache = objective.makeCache(1);
      data.cache = cache.get();
      data.objective = &objective;
      data.param = &param;
      data.opt = &opt;
      data.best = g.log_likelihood;
      data.best_grasp = g;
      opt.set_lower_bounds(pick(param.lower()));
      opt.set_upper_bounds(pick(param.upper()));
      opt.set_max_objective(&callback, &data);
      opt.set_maxeval(options_.max_evaluations);
      opt.set_xtol_rel(options_.xtol);
      std::vector<double> x = pick(data.full);
      if (options_.initial_step_position > 0 || options_.initial_step_rotation > 0 || options_.initial_step_joint > 0) {
        // NLopt's default per coordinate where a step is 0, as NLopt itself would choose it. A
        // step is at most half its box (BOBYQA needs room for x0 +- step) and a coordinate
        // whose box is empty (a locked joint) keeps NLopt's choice.
        std::vector<double> dx(x.size());
        opt.get_initial_step(x, dx);
        for (std::size_t k = 0; k < dx.size(); ++k) {
          const std::size_t i = moved[k];
          const double want = i < 3 ? options_.initial_step_position : i < 6 ? options_.initial_step_rotation : options_.initial_step_joint;
          const double range = param.upper()[i] - param.lower()[i];
          if (want > 0 && range > 0) dx[k] = std::min(want, 0.5 * range);
        }
        opt.set_initial_step(dx);
      }
      double value = 0.0;
      try {
        opt.optimize(x, value);
      } catch (const nlopt::roundoff_limited&) {
        // Converged as far as floating point allows: keep the best point seen.
      } catch (const std::invalid_argument& err) {
        throw InternalError(std::string("nlopt refinement: ") + err.what());
      } catch (const nlopt::forced_stop&) {
        // Only our callback forces a stop: its error is rethrown below.
      } catch (const std::runtime_error&) {
        // NLOPT_FAILURE (a gradient method's line search that finds no ascent where the value
        // is not smooth: a kernel at the cut-off, a joint at a limit): keep the best point seen,
        // as for a roundoff stop. Our own errors are not lost: the callback keeps them in
        // data.error and forces a stop.
      }
      if (data.error) std::rethrow_exception(data.error);
      evaluations += data.evaluations;
      if (data.best > g.log_likelihood) g = data.best_grasp;
    }
  });
  report.evaluations = evaluations + grasps.size();
  report.candidates_out = grasps.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace poegrasp::optimisers
