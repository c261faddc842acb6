#include "ceres_refinement.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/error.hpp"

namespace poegrasp::optimisers {

void CeresRefinementOptions::validate() const {
  if (max_iterations < 1 || max_iterations > 10000) throw InputError("ceres refinement 'max_iterations': must be in [1, 10000]");
  if (max_candidates < 0) throw InputError("ceres refinement 'max_candidates': must be >= 0");
  if (!(margin > 0 && margin <= 1e6)) throw InputError("ceres refinement 'margin': must be in (0, 1e6]");
  if (!(relative_step > 0 && relative_step <= 0.1)) throw InputError("ceres refinement 'relative_step': must be in (0, 0.1]");
}

CeresRefinement::CeresRefinement(CeresRefinementOptions options) : options_(options) { options_.validate(); }

namespace {

// Ceres calls this from its own loop: no exception may escape; a failure is recorded and the
// evaluation reported as failed, which makes Ceres stop or shrink the step.
struct Residual {
  const Objective* objective = nullptr;
  const LocalParameterisation* param = nullptr;
  Objective::Cache* cache = nullptr;  // one slot: this candidate's evaluations
  double m = 0.0;
  mutable std::size_t evaluations = 0;
  mutable double best = -1e300;
  mutable Grasp best_grasp;
  mutable std::exception_ptr error;

  bool operator()(double const* const* x, double* residual) const { return evaluate(x[0], residual, nullptr, nullptr); }

  // r = sqrt(2 (m - v)) at x, keeping the best point seen; with `dx`, also dv/dx there (`world`
  // its scratch). False where v is not finite or the objective threw (kept in `error`).
  bool evaluate(const double* x, double* residual, std::vector<double>* dx, std::vector<double>* world) const {
    try {
      Grasp g = param->apply(x);
      const double v = dx ? logLikelihoodGradientOf(*objective, *param, x, g, cache, *world, *dx) : logLikelihoodOf(*objective, g, cache);
      ++evaluations;
      if (!std::isfinite(v)) return false;
      if (v > best) {
        best = v;
        best_grasp = g;
      }
      residual[0] = std::sqrt(2.0 * std::max(0.0, m - v));
      return true;
    } catch (...) {
      if (!error) error = std::current_exception();
      return false;
    }
  }
};

// The same residual with the Jacobian from the experts' analytic gradient: r = sqrt(2 (m - v)),
// dr/dx = -(dv/dx) / r (0 where r = 0: the start's margin keeps r > 0 near the start).
class AnalyticResidual : public ceres::CostFunction {
 public:
  AnalyticResidual(Residual* r, int n) : r_(r) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(n);
  }
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    const bool want = jacobians && jacobians[0];
    if (!r_->evaluate(x[0], residual, want ? &dx_ : nullptr, &world_)) return false;
    if (want)
      for (std::size_t i = 0; i < dx_.size(); ++i) jacobians[0][i] = residual[0] > 0 ? -dx_[i] / residual[0] : 0.0;
    return true;
  }

 private:
  std::unique_ptr<Residual> r_;  // owns it: the numeric path's cost function owns its functor too
  mutable std::vector<double> world_, dx_;
};

}  // namespace

OptimiserReport CeresRefinement::optimise(const Objective& objective, std::vector<Grasp>& grasps, std::uint64_t) const {
  const auto t0 = std::chrono::steady_clock::now();
  OptimiserReport report;
  report.name = "ceres_refinement";
  report.candidates_in = grasps.size();
  if (options_.analytic) objective.requireGradient("ceres refinement 'derivatives': analytic", "use derivatives: numeric");
  const std::vector<std::size_t> order = refinementOrder(objective, grasps, options_.max_candidates);
  std::atomic<std::size_t> evaluations{0};
  const Hand& hand = *objective.scene().hand;
  objective.parallelFor(order.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      Grasp& g = grasps[order[k]];
      LocalParameterisation param(hand, g, options_.bounds);
      std::vector<double> x = param.start();
      auto* residual = new Residual;
      const std::unique_ptr<Objective::Cache> cache = objective.makeCache(1);  // outlives the problem below
      residual->cache = cache.get();
      residual->objective = &objective;
      residual->param = &param;
      residual->m = g.log_likelihood + options_.margin;
      residual->best = g.log_likelihood;
      residual->best_grasp = g;
      ceres::CostFunction* cost = nullptr;
      if (options_.analytic) {
        cost = new AnalyticResidual(residual, param.size());
      } else {
        ceres::NumericDiffOptions nd;
        nd.relative_step_size = options_.relative_step;
        auto* numeric = new ceres::DynamicNumericDiffCostFunction<Residual, ceres::CENTRAL>(residual, ceres::TAKE_OWNERSHIP, nd);
        numeric->AddParameterBlock(param.size());
        numeric->SetNumResiduals(1);
        cost = numeric;
      }
      ceres::Problem problem;
      problem.AddResidualBlock(cost, nullptr, x.data());
      for (int i = 0; i < param.size(); ++i) {
        problem.SetParameterLowerBound(x.data(), i, param.lower()[static_cast<std::size_t>(i)]);
        problem.SetParameterUpperBound(x.data(), i, param.upper()[static_cast<std::size_t>(i)]);
      }
      ceres::Solver::Options so;
      so.max_num_iterations = options_.max_iterations;
      so.linear_solver_type = ceres::DENSE_QR;
      so.minimizer_progress_to_stdout = false;
      so.logging_type = ceres::SILENT;
      so.num_threads = 1;  // candidates are already spread over the threads
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      if (residual->error) std::rethrow_exception(residual->error);
      evaluations += residual->evaluations;
      if (residual->best > g.log_likelihood) g = residual->best_grasp;
    }
  });
  report.evaluations = evaluations + grasps.size();
  report.candidates_out = grasps.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace poegrasp::optimisers
