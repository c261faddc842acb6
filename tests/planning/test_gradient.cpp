// The analytic gradient of Eq. 23 (Objective::likelihoodGradient, through the parameterisation
// the local refinements use) against central finite differences of the value itself, on a real
// scene: a 7-view scan of the power box's training object and its learned model. And the
// gradient-based refinement built on it: never loses likelihood, the same for any thread count,
// and refused where an expert of Eq. 23 gives no gradient.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "experts/collision/collision_expert.hpp"
#include "experts/configuration/configuration_expert.hpp"
#include "experts/contact/contact_expert.hpp"
#include "experts/enclosure/enclosure_expert.hpp"
#include "optimisers/ceres_refinement/ceres_refinement.hpp"
#include "optimisers/local/local_refinement.hpp"
#include "optimisers/nlopt_refinement/nlopt_refinement.hpp"
#include "optimisers/simulated_annealing/simulated_annealing.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"

using namespace poegrasp;

namespace {

struct GradientScene {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  std::shared_ptr<const ModelFile> model;
  FeatureCloud features;
  GradientScene() {
    const Demonstration demo =
        loadDemonstration(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/demonstrations/power_box.yaml", 20);
    model = std::make_shared<const ModelFile>(learnModel(*hand, {demo}, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 7;
    const ObjectModel object = demonstrationObject(demo);
    features = computeFeatures(scanMesh(object.mesh, demo.object_yaw, so, 7).cloud, FeatureOptions{}, 7);
  }
  Planner planner(int threads = 1, std::vector<std::shared_ptr<const Expert>> experts = {}) const {
    PlannerOptions o;
    o.initial_candidates = 2000;
    o.query.num_kernels = 2000;
    o.objective.threads = threads;
    if (experts.empty())
      experts = {std::make_shared<experts::ContactExpert>(), std::make_shared<experts::ConfigurationExpert>(),
                 std::make_shared<experts::CollisionExpert>()};
    return Planner(hand, experts, {}, o);
  }
};

const GradientScene& scene() {
  static const GradientScene s;
  return s;
}

// A planner of the scene, its planning scene (query densities of seed 4) and the objective
// over it. Not copyable: the objective refers to the scene.
struct Problem {
  Planner planner;
  PlanningScene ps;
  Objective objective;
  explicit Problem(int threads = 1, std::vector<std::shared_ptr<const Expert>> experts = {})
      : planner(scene().planner(threads, std::move(experts))),
        ps(planner.buildScene(scene().model, scene().features, 4)),
        objective(ps, planner.experts(), planner.options().objective) {}
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;
  // Candidates with their links near the object: seeds annealed for a few steps, the best n
  // kept, their Eq. 23 terms current.
  std::vector<Grasp> annealed(std::size_t n) const {
    std::vector<Grasp> g = planner.seedGrasps(ps, 2000, 5);
    optimisers::SimulatedAnnealingOptions sa;
    sa.steps = 30;
    sa.selection_steps = {1};
    sa.keep_fraction = 0.05;
    optimisers::SimulatedAnnealing(sa).optimise(objective, g, 9);
    if (g.size() > n) g.resize(n);
    objective.evaluateLikelihood(g);
    return g;
  }
};

// Checks that a refinement kept every candidate's likelihood (each keeps the best point it saw)
// and returns how many it raised by more than 0.1 nat.
int improvedWithoutLoss(const std::vector<Grasp>& before, const std::vector<Grasp>& after, const std::string& label) {
  std::map<std::uint64_t, double> start;
  for (const Grasp& c : before) start[c.id] = c.log_likelihood;
  int improved = 0;
  for (const Grasp& a : after) {
    EXPECT_GE(a.log_likelihood, start.at(a.id) - 1e-9) << label << " candidate " << a.id;
    if (a.log_likelihood > start.at(a.id) + 0.1) ++improved;
  }
  return improved;
}

}  // namespace

// Each coordinate of the gradient the refinements use (wrist position, rotation vector through
// the left Jacobian of exp, every independent joint through its mimics) against differences of
// log L (Eq. 23) with a step of 1e-7 (m or rad). The kernels are 5 mm and 0.07 rad wide: a
// one-sided difference's truncation error is ~h f'' ~ 1e-7 x 1e5; the rounding of the values
// (~1e-14 of ~100) over h is ~1e-5. The configuration model's pruning (terms more than 25 nats
// down skipped, at most K_C e^-25 ~ 1e-8 when a run enters or leaves) is below the tolerance,
// 1e-3 of the largest entry plus 0.05, which is far below the entries themselves (hundreds to
// thousands): a wrong sign, axis or Jacobian misses it by tens (checked by mutation).
TEST(Gradient, MatchesFiniteDifferencesOfEq23) {
  const Problem pb;
  const Objective& objective = pb.objective;
  ASSERT_TRUE(objective.differentiable());
  const std::vector<Grasp> grasps = pb.annealed(12);
  ASSERT_EQ(grasps.size(), 12u);
  const Hand& hand = pb.planner.hand();
  const optimisers::LocalBounds bounds;
  Rng rng(17, 0);
  int informative = 0;
  for (const Grasp& g0 : grasps) {
    const optimisers::LocalParameterisation param(hand, g0, bounds);
    std::vector<double> x = param.start();
    // Away from x = 0 (so the rotation goes through the left Jacobian) and from the joint
    // limits (where the clamp makes the value one-sided).
    for (int i = 0; i < 3; ++i) x[static_cast<std::size_t>(i)] = 0.0005 * rng.normal();
    for (int i = 3; i < 6; ++i) x[static_cast<std::size_t>(i)] = 0.08 * rng.normal();
    for (int i = 6; i < param.size(); ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      x[k] = std::clamp(x[k], param.lower()[k] + 1e-3, param.upper()[k] - 1e-3);
    }
    for (const bool cached : {false, true}) {
      const auto cache = cached ? objective.makeCache(1) : nullptr;
      Grasp g = param.apply(x.data());
      std::vector<double> world;
      const double v = objective.likelihoodGradient(g, cache.get(), world);
      Grasp plain = param.apply(x.data());
      EXPECT_EQ(v, optimisers::logLikelihoodOf(objective, plain)) << "the value is Eq. 23's, bit for bit";
      std::vector<double> dx(x.size());
      param.gradient(x.data(), world, dx.data());
      double largest = 0.0;
      for (double d : dx) largest = std::max(largest, std::abs(d));
      if (!cached && largest > 10.0) ++informative;
      const double h = 1e-7;
      for (std::size_t i = 0; i < x.size(); ++i) {
        std::vector<double> xp = x, xm = x;
        xp[i] += h;
        xm[i] -= h;
        Grasp gp = param.apply(xp.data()), gm = param.apply(xm.data());
        const double fp = optimisers::logLikelihoodOf(objective, gp), fm = optimisers::logLikelihoodOf(objective, gm);
        // A kernel crossing the cut-off within h makes the value jump (by its share of the sum,
        // up to ~1e-4 here) on one side: then the other side's difference is the derivative.
        const double tol = 1e-3 * largest + 0.05;
        const double central = (fp - fm) / (2 * h), forward = (fp - v) / h, backward = (v - fm) / h;
        const double miss = std::min({std::abs(dx[i] - central), std::abs(dx[i] - forward), std::abs(dx[i] - backward)});
        EXPECT_LE(miss, tol) << "grasp " << g0.id << " coordinate " << i << (cached ? " (with a cache)" : "") << ": analytic "
                             << dx[i] << ", differences " << backward << " / " << central << " / " << forward;
      }
    }
  }
  // Most of these candidates have links within reach of kernels: a gradient of zeros everywhere
  // (every link at the floor) would pass the comparison without testing it.
  EXPECT_GE(informative, 10);
}

// L-BFGS with the analytic gradient keeps each candidate's best point (it never loses
// likelihood), improves most annealed candidates, and gives the same grasps on 1 and 2 threads.
TEST(Gradient, LbfgsRefinementNeverLosesAndIsThreadIndependent) {
  std::vector<Grasp> results[2], start;
  for (int threads = 1; threads <= 2; ++threads) {
    const Problem pb(threads);
    const Objective& objective = pb.objective;
    std::vector<Grasp> g = pb.annealed(40);
    if (threads == 1) start = g;
    optimisers::NloptRefinementOptions o;
    o.algorithm = "lbfgs";
    o.max_evaluations = 40;
    const OptimiserReport r = optimisers::NloptRefinement(o).optimise(objective, g, 1);
    EXPECT_EQ(r.candidates_out, 40u);
    results[threads - 1] = g;
  }
  EXPECT_GE(improvedWithoutLoss(start, results[0], "lbfgs"), 20) << "L-BFGS improved too few of 40 annealed candidates by 0.1 nat";
  ASSERT_EQ(results[0].size(), results[1].size());
  for (std::size_t k = 0; k < results[0].size(); ++k) {
    EXPECT_EQ(results[0][k].id, results[1][k].id);
    EXPECT_EQ(results[0][k].log_likelihood, results[1][k].log_likelihood);
    EXPECT_EQ(results[0][k].joints, results[1][k].joints);
  }
}

// A gradient algorithm refuses a graph with an expert of Eq. 23 that gives no gradient (the
// enclosure expert in its annealing stage; the contact expert's approximate bounded search),
// naming it; the derivative-free algorithms still run it.
TEST(Gradient, RefusedWhereAnExpertOfEq23GivesNone) {
  experts::EnclosureExpertOptions eo;
  eo.stage = experts::EnclosureExpertOptions::Stage::Annealing;
  experts::ContactExpertOptions bounded;
  bounded.max_leaves = 8;
  for (const auto& extra : std::vector<std::vector<std::shared_ptr<const Expert>>>{
           {std::make_shared<experts::ContactExpert>(), std::make_shared<experts::ConfigurationExpert>(),
            std::make_shared<experts::EnclosureExpert>(eo)},
           {std::make_shared<experts::ContactExpert>(bounded), std::make_shared<experts::ConfigurationExpert>()}}) {
    const Problem pb(1, extra);
    const Objective& objective = pb.objective;
    std::vector<std::string> missing;
    EXPECT_FALSE(objective.differentiable(&missing));
    ASSERT_EQ(missing.size(), 1u);
    std::vector<Grasp> g = pb.planner.seedGrasps(pb.ps, 20, 5);
    optimisers::NloptRefinementOptions o;
    o.algorithm = "lbfgs";
    try {
      optimisers::NloptRefinement(o).optimise(objective, g, 1);
      ADD_FAILURE() << "lbfgs ran without a gradient of " << missing[0];
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(missing[0]), std::string::npos) << e.what();
    }
    o.algorithm = "bobyqa";
    o.max_evaluations = 30;
    EXPECT_NO_THROW(optimisers::NloptRefinement(o).optimise(objective, g, 1));
  }
}

// Ceres with the analytic Jacobian: never loses likelihood, improves most candidates, and needs
// far fewer evaluations of Eq. 23 than with central differences (2n + 1 per iteration) for the
// same iterations.
TEST(Gradient, CeresAnalyticJacobianRefines) {
  const Problem pb;
  const Objective& objective = pb.objective;
  const std::vector<Grasp> start = pb.annealed(30);
  std::size_t evaluations[2] = {0, 0};
  for (const bool analytic : {false, true}) {
    optimisers::CeresRefinementOptions o;
    o.max_iterations = 10;
    o.analytic = analytic;
    std::vector<Grasp> g = start;
    evaluations[analytic] = optimisers::CeresRefinement(o).optimise(objective, g, 1).evaluations;
    const std::string label = analytic ? "analytic" : "numeric";
    EXPECT_GE(improvedWithoutLoss(start, g, label), 15) << label;
  }
  EXPECT_LT(3 * evaluations[1], evaluations[0]) << "analytic " << evaluations[1] << ", numeric " << evaluations[0];
}

// NLopt's other gradient algorithms run on the same gradient: each keeps its candidates' best
// points and improves some of them.
TEST(Gradient, EveryNloptGradientAlgorithmRefines) {
  const Problem pb;
  const Objective& objective = pb.objective;
  const std::vector<Grasp> start = pb.annealed(12);
  for (const std::string algorithm : {"slsqp", "mma", "ccsaq"}) {
    optimisers::NloptRefinementOptions o;
    o.algorithm = algorithm;
    o.max_evaluations = 30;
    ASSERT_TRUE(o.usesGradient());
    std::vector<Grasp> g = start;
    optimisers::NloptRefinement(o).optimise(objective, g, 1);
    EXPECT_GE(improvedWithoutLoss(start, g, algorithm), 3) << algorithm;
  }
}
