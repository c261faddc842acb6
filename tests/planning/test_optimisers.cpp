// The three optimisers run from config graphs (docs/configs) through the plugin host, and the
// local refinements never lose likelihood: each candidate keeps the best point it saw.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/learning/learner.hpp"

using namespace poegrasp;

namespace {

struct Scene {
  PluginHost host{PluginSearchPath{{}, false, true}};
  std::shared_ptr<const ModelFile> model;
  FeatureCloud features;
  Scene() {
    const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
    const Demonstration demo =
        loadDemonstration(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/demonstrations/pinch.yaml", 20);
    model = std::make_shared<const ModelFile>(learnModel(*hand, {demo}, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 1;
    features = computeFeatures(scanMesh(makeProceduralObject("vitamin_tube").mesh, 0.0, so, 2).cloud, FeatureOptions{}, 2);
  }
  ComponentGraph graph(const std::string& name) const {
    return ComponentGraph::loadFile(std::string(POEGRASP_SOURCE_DIR) + "/docs/configs/" + name + ".yaml", host,
                                    {"planner.params.initial_candidates=200", "planner.params.query_kernels=500"});
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

}  // namespace

TEST(Optimisers, LocalRefinementsNeverLoseLikelihood) {
  for (const std::string name : {"nlopt", "ceres", "lbfgs"}) {
    const ComponentGraph g = scene().graph(name);
    const auto planner = g.instantiateAs<Planner>("planner");
    const auto refine = g.instantiateAs<Optimiser>("refine");
    const PlanningScene ps = planner->buildScene(scene().model, scene().features, 4);
    const Objective objective(ps, planner->experts(), planner->options().objective);
    std::vector<Grasp> before = planner->seedGrasps(ps, 60, 5);
    objective.evaluateLikelihood(before);
    std::vector<Grasp> after = before;
    const OptimiserReport r = refine->optimise(objective, after, 6);
    EXPECT_EQ(r.candidates_out, before.size()) << name;
    EXPECT_GT(r.evaluations, before.size()) << name;
    std::map<std::uint64_t, double> start;
    for (const auto& b : before) start[b.id] = b.log_likelihood;
    int improved = 0;
    for (const auto& a : after) {
      EXPECT_GE(a.log_likelihood, start[a.id] - 1e-9) << name << " candidate " << a.id;
      if (a.log_likelihood > start[a.id] + 1e-6) ++improved;
      EXPECT_LT((planner->hand().clampAndCouple(a.joints) - a.joints).norm(), 1e-12) << name;
      EXPECT_NEAR(a.wrist.q.norm(), 1.0, 1e-9) << name;
    }
    EXPECT_GT(improved, 0) << name << " improved no candidate";
  }
}

TEST(Optimisers, EveryChainRunsFromItsConfig) {
  for (const std::string name : {"nlopt", "ceres", "lbfgs", "sa_nlopt", "sa_ceres", "sa_nlopt_fast", "sa_lbfgs_fast", "sa_lbfgs_pilot"}) {
    const ComponentGraph g = scene().graph(name);
    const auto planner = g.instantiateAs<Planner>("planner");
    const PlanResult r = planner->plan(scene().model, scene().features, 7);
    EXPECT_FALSE(r.grasps.empty()) << name;
    EXPECT_FALSE(r.stages.empty()) << name;
    for (const auto& p : r.grasps) EXPECT_TRUE(std::isfinite(p.grasp.log_normalised)) << name;
  }
}

// Alg. 2's selection step alone (the `selection` plugin, the first stage of sa_lbfgs_pilot.yaml)
// keeps what evaluating every seed with the collision expert, ranking by Eq. 26 and truncating
// keeps: the same grasps in the same order with the same values.
TEST(Optimisers, SelectionKeepsTheBestByEq26) {
  const ComponentGraph g = scene().graph("sa_lbfgs_pilot");
  const auto planner = g.instantiateAs<Planner>("planner");
  const auto select = g.instantiateAs<Optimiser>("select");
  const PlanningScene ps = planner->buildScene(scene().model, scene().features, 4);
  const Objective objective(ps, planner->experts(), planner->options().objective);
  const std::vector<Grasp> seeds = planner->seedGrasps(ps, 205, 5);
  std::vector<Grasp> ref = seeds;
  objective.evaluateSelection(ref);
  std::stable_sort(ref.begin(), ref.end(), [](const Grasp& a, const Grasp& b) {
    return a.log_normalised != b.log_normalised ? a.log_normalised > b.log_normalised : a.id < b.id;
  });
  ref.resize(21);  // ceil(0.1 * 205)
  std::vector<Grasp> out = seeds;
  const OptimiserReport r = select->optimise(objective, out, 1);
  EXPECT_EQ(r.name, "selection");
  EXPECT_EQ(r.candidates_in, seeds.size());
  EXPECT_EQ(r.evaluations, seeds.size());
  ASSERT_EQ(out.size(), ref.size());
  for (std::size_t k = 0; k < out.size(); ++k) {
    EXPECT_EQ(out[k].id, ref[k].id) << k;
    EXPECT_EQ(out[k].log_normalised, ref[k].log_normalised) << k;
    EXPECT_EQ(out[k].log_likelihood, ref[k].log_likelihood) << k;
  }
  EXPECT_GT(out.front().log_normalised, out.back().log_normalised);
}

// Every config graph shipped in docs/configs (the ones docs/results.md and docs/performance.md
// name) loads under the strict config rules and builds its planner: a key renamed in a plugin
// or a file edited by hand fails here, not in a user's run.
TEST(Optimisers, EveryShippedConfigBuildsItsPlanner) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(POEGRASP_SOURCE_DIR) + "/docs/configs")) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const std::string name = e.path().stem().string();
    EXPECT_NO_THROW({
      const auto planner = scene().graph(name).instantiateAs<Planner>("planner");
      EXPECT_FALSE(planner->experts().empty()) << name;
    }) << name;
  }
  EXPECT_GE(n, 16);
}

