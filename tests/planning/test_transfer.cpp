// On a fresh cloud of a training object itself, the best grasp of that object's type puts its
// contact links close to where the demonstration put them (Sec. 4 recovers the taught grasp),
// within the resolution the contact models' 1 cm cut-off allows.
#include <gtest/gtest.h>

#include "experts/collision/collision_expert.hpp"
#include "experts/configuration/configuration_expert.hpp"
#include "experts/contact/contact_expert.hpp"
#include "optimisers/ceres_refinement/ceres_refinement.hpp"
#include "optimisers/nlopt_refinement/nlopt_refinement.hpp"
#include "optimisers/simulated_annealing/simulated_annealing.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"

#include <cstdio>
#include <map>

#include "poegrasp/core/error.hpp"

using namespace poegrasp;

namespace {

struct Transfer {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  Demonstration demo;
  std::shared_ptr<const ModelFile> model;
  FeatureCloud test_features;
  explicit Transfer(const std::string& type, LearningOptions learning = {}) {
    demo = loadDemonstration(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/demonstrations/" + type + ".yaml", 20);
    model = std::make_shared<const ModelFile>(learnModel(*hand, {demo}, learning, FeatureOptions{}));
    // A new scan of the same object, with other camera noise (seed 7, the training used 1).
    ScanOptions so;
    so.views = 7;
    const ObjectModel object = demonstrationObject(demo);
    test_features = computeFeatures(scanMesh(object.mesh, demo.object_yaw, so, 7).cloud, FeatureOptions{}, 7);
  }
  /// A reduced Table 1 annealing (the presets take minutes); `refine` appends the NLopt local
  /// refinement (BOBYQA) of the best 200, the chain "SA followed by local refinement" of Sec. 4.2.
  Planner planner(int threads = 1, bool refine = false) const {
    optimisers::SimulatedAnnealingOptions sa;
    sa.steps = 150;
    sa.selection_steps = {1, 20};
    sa.keep_fraction = 0.25;
    PlannerOptions o;
    o.initial_candidates = 4000;
    o.query.num_kernels = 2000;
    o.objective.threads = threads;
    std::vector<std::shared_ptr<const Optimiser>> chain{std::make_shared<optimisers::SimulatedAnnealing>(sa)};
    if (refine) {
      optimisers::NloptRefinementOptions no;
      no.max_evaluations = 300;
      no.max_candidates = 200;
      chain.push_back(std::make_shared<optimisers::NloptRefinement>(no));
    }
    return Planner(hand,
                   {std::make_shared<experts::ContactExpert>(), std::make_shared<experts::ConfigurationExpert>(),
                    std::make_shared<experts::CollisionExpert>()},
                   chain, o);
  }
};

struct TransferFigures {
  double best_mean = 0, best_surface_gap = 0, best_joint_rms = 0, nearest_mean = 1e9;
  double best_surface_distance = 0, taught_surface_distance = 0;  ///< mean |distance| of the contact links to the mesh
  double best_log = 0, taught_log = 0;  ///< log ||L|| of the best grasp and of the demonstrated grasp, same objective
};

TransferFigures measureTransfer(const Transfer& t, bool refine = false, std::uint64_t seed = 3) {
  TransferFigures f;
  const Planner planner = t.planner(1, refine);
  const PlanResult r = planner.plan(t.model, t.test_features, seed);
  EXPECT_FALSE(r.grasps.empty());
  if (r.grasps.empty()) return f;
  const ObjectModel object = demonstrationObject(t.demo);
  const TriangleMesh world = object.mesh.transformed(placeOnTable(object.mesh, t.demo.object_yaw).pose());
  const LinkSurfaceDistance surface(world, 0.001);
  std::vector<Pose> taught;
  t.hand->forwardKinematics(t.demo.grasp().wrist, t.demo.grasp().joints, taught);
  const auto& links = t.hand->description().links;
  const auto& contacts = t.model->types[0].contacts;
  const double n = static_cast<double>(contacts.size());
  for (const auto& cm : contacts) f.taught_surface_distance += std::abs(surface.distance(links[cm.link()], taught[cm.link()])) / n;
  for (std::size_t rank = 0; rank < r.grasps.size() && rank < 10; ++rank) {
    const Grasp& g = r.grasps[rank].grasp;
    std::vector<Pose> planned;
    t.hand->forwardKinematics(g.wrist, g.joints, planned);
    double sum = 0.0, surface_gap = 0.0, surface_distance = 0.0;
    for (const auto& cm : contacts) {
      const std::size_t l = static_cast<std::size_t>(cm.link());
      sum += (planned[l].p - taught[l].p).norm();
      const double d = surface.distance(links[l], planned[l]);
      surface_gap = std::max(surface_gap, std::abs(d - surface.distance(links[l], taught[l])));
      surface_distance += std::abs(d) / n;
    }
    const double mean = sum / n;
    f.nearest_mean = std::min(f.nearest_mean, mean);
    if (rank == 0) {
      f.best_mean = mean;
      f.best_surface_gap = surface_gap;
      f.best_surface_distance = surface_distance;
      f.best_joint_rms = std::sqrt((g.joints - t.demo.grasp().joints).squaredNorm() / 20.0);
      f.best_log = g.log_normalised;
    }
  }
  // The demonstrated grasp itself, scored by the same experts on the same query densities.
  const PlanningScene scene = planner.buildScene(t.model, t.test_features, seed);
  const Objective objective(scene, planner.experts(), planner.options().objective);
  std::vector<Grasp> demo(1);
  demo[0].type = 0;
  demo[0].wrist = t.demo.grasp().wrist;
  demo[0].joints = t.hand->clampAndCouple(t.demo.grasp().joints);
  objective.evaluateSelection(demo);
  f.taught_log = demo[0].log_normalised;
  std::printf("best grasp: mean contact-link displacement %.1f mm, largest change of a contact link's distance to the surface %.1f mm, "
              "contact links %.1f mm from the surface on average (demonstration %.1f mm), joint RMS %.3f rad; nearest of the top 10: %.1f mm; "
              "log ||L|| %.2f, the demonstrated grasp's %.2f\n",
              f.best_mean * 1000, f.best_surface_gap * 1000, f.best_surface_distance * 1000, f.taught_surface_distance * 1000,
              f.best_joint_rms, f.nearest_mean * 1000, f.best_log, f.taught_log);
  return f;
}

}  // namespace

// The handle is locally a curved bar and the mug is round: a grasp may slide along the handle
// and still match every contact model equally. So the test compares what is invariant to that:
// the hand shape (joints), each contact link's distance to the object's surface, and, for the
// placement itself, the nearest of the top grasps of that type.
TEST(Transfer, TrainingObjectRecoversTheDemonstratedContacts) {
  const TransferFigures f = measureTransfer(Transfer("handle"));
  // Resolution of the method at the reference parameters: a contact model keeps every feature
  // within delta = 1 cm of its link with weight exp(-50 d^2) >= 0.995 (Eq. 11), so each query
  // density is the demonstrated link pose smeared over about delta. The worst link's change of
  // distance to the surface is invariant to sliding along the handle: measured 13-15 mm with the
  // grasp-only collision expert, 9.9 mm with the approach checks; bound 2 delta. The best
  // grasp's mean displacement includes the slide along the handle (15-16 mm, then 20.3 mm with
  // the approach checks) and is not asserted; the nearest of the top 10 bounds the placement.
  EXPECT_LT(f.best_surface_gap, 0.02);
  EXPECT_LT(f.best_joint_rms, 0.1);  // the configuration kernels are pi/200 wide
  EXPECT_LT(f.nearest_mean, 0.015);  // measured 9.5-13 mm; 13.3 mm with the approach checks
}

// lambda of Eq. 11 is the resolution knob (reference-parameters.md: "treat lambda as a parameter
// to sweep"). At 20000 / m^2 a feature 1 cm from the link weighs e^-2 and one at 3 mm 0.84, so
// the contact models describe the touching surface. Measured sweep (this test's setup): lambda
// 50: 20.3 mm mean / 9.9 mm surface / 0.061 rad; 5000: 16.2 / 10.3 / 0.018; 20000: 8.4 / 6.2 /
// 0.010; 100000: 8.9 / 8.6 / 0.025.
TEST(Transfer, SharperContactModelsTransferMorePrecisely) {
  LearningOptions sharp;
  sharp.contact.lambda = 20000.0;
  const TransferFigures f = measureTransfer(Transfer("handle", sharp));
  EXPECT_LT(f.best_mean, 0.012);
  EXPECT_LT(f.best_surface_gap, 0.01);
  EXPECT_LT(f.best_joint_rms, 0.03);
}

TEST(Transfer, SameSeedSameGraspsWithOneAndTwoThreads) {
  Transfer t("pinch");
  const PlanResult a = t.planner(1).plan(t.model, t.test_features, 11);
  const PlanResult b = t.planner(2).plan(t.model, t.test_features, 11);
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  ASSERT_FALSE(a.grasps.empty());
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].grasp.id, b.grasps[i].grasp.id);
    EXPECT_EQ(a.grasps[i].grasp.wrist.p, b.grasps[i].grasp.wrist.p);
    EXPECT_EQ(a.grasps[i].grasp.wrist.q.coeffs(), b.grasps[i].grasp.wrist.q.coeffs());
    EXPECT_EQ(a.grasps[i].grasp.joints, b.grasps[i].grasp.joints);
    EXPECT_EQ(a.grasps[i].grasp.log_normalised, b.grasps[i].grasp.log_normalised);
  }
}


// What "the best grasp puts its contact links where the demonstration put them" can mean on a
// fresh scan. The demonstrated grasp is not the mode of its own query densities: scored by the
// same experts on the new cloud it is 3.9-5.1 below the best grasp found (seeds 3-5:
// -30.1, -26.6, -26.8 against -25.8, -22.5, -21.0; annealing alone, seed 3: -31.8, below the
// demonstration's -30.1), because the new scan's noise moves each density's mode
// and the handle and the mug are round, so a grasp slid along them matches every contact model as
// well. An optimiser that reaches the mode therefore stops 6-13 mm (mean over the contact links; nearest of the top 10 6-10.5 mm)
// from the demonstrated link poses, with the same hand shape (joint RMS 0.001-0.054 rad) and its
// links as close to the surface as the demonstration's (2.7-3.3 mm against 3.8 mm). This test
// asserts exactly that, for the chain "SA followed by local refinement" at lambda = 20000 (the
// sharp contact models of the test above), over three seeds.
TEST(Transfer, RefinedBestGraspIsAtLeastAsLikelyAsTheDemonstrationAndTouchesLikeIt) {
  LearningOptions sharp;
  sharp.contact.lambda = 20000.0;
  const Transfer t("handle", sharp);
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const TransferFigures f = measureTransfer(t, /*refine=*/true, seed);
    // The search reaches the method's optimum: no worse than the demonstration, scored alike.
    EXPECT_GE(f.best_log, f.taught_log);
    // The same hand shape, up to a step along the demonstrated closing path (the configuration
    // model's kernels lie along it, Eq. 14): measured 0.001-0.054 rad.
    EXPECT_LT(f.best_joint_rms, 0.08);
    // Contact links as close to the surface as the demonstration put them, within 2 mm.
    EXPECT_LT(std::abs(f.best_surface_distance - f.taught_surface_distance), 0.002);
    // The pose itself: the slide along the handle is bounded by about the contact models' 1 cm
    // reach. Along the handle the likelihood is nearly flat, so where the optimum stops there
    // moves with the last bits of the densities: 6.0-10.5 mm at seeds 3-5 with Alg. 1's single-
    // precision weights (6-9 mm before); 12 mm still rules out a grasp elsewhere on the mug.
    EXPECT_LT(f.nearest_mean, 0.012);
    EXPECT_LT(f.best_mean, 0.015);
  }
}

// BOBYQA's first 2n+1 evaluations probe x0 +- step along each coordinate (moved inwards by at most
// one more step where x0 lies within a step of a bound), so with exactly that many evaluations a
// refined grasp can differ from its start by at most two steps per coordinate.
TEST(Refinement, NloptInitialStepBoundsTheFirstProbes) {
  const Transfer t("pinch");
  const Planner planner = t.planner();
  const PlanningScene ps = planner.buildScene(t.model, t.test_features, 4);
  const Objective objective(ps, planner.experts(), planner.options().objective);
  const std::vector<Grasp> seeds = planner.seedGrasps(ps, 40, 5);
  int n_independent = 0;
  for (const auto& j : planner.hand().description().joints) n_independent += j.independent() ? 1 : 0;
  const int probes = 2 * (6 + n_independent) + 1;
  auto largestJointMove = [&](double step) {
    optimisers::NloptRefinementOptions o;
    o.max_evaluations = probes;
    o.initial_step_joint = step;
    std::vector<Grasp> after = seeds;
    optimisers::NloptRefinement(o).optimise(objective, after, 1);
    double largest = 0.0;
    std::map<std::uint64_t, const Grasp*> start;
    for (const auto& b : seeds) start[b.id] = &b;
    for (const auto& a : after) largest = std::max(largest, (a.joints - start[a.id]->joints).cwiseAbs().maxCoeff());
    return largest;
  };
  const double small = largestJointMove(0.002);
  EXPECT_LE(small, 2 * 0.002 + 1e-9);
  EXPECT_GT(small, 0.0) << "no probe improved any candidate";
  // The contrast: with NLopt's default steps (0.0375 rad for a joint at 0.05 rad above its lower
  // limit, 0.39 rad mid-range), the probes that improve a candidate move a joint further.
  EXPECT_GT(largestJointMove(0.0), 2 * 0.002 + 1e-3) << "NLopt's default step should move further";
  optimisers::NloptRefinementOptions bad;
  bad.initial_step_joint = -0.1;
  EXPECT_THROW(optimisers::NloptRefinement{bad}, InputError);
}

// `variables`: "wrist" keeps every joint where it was, "joints" keeps the wrist, and both still
// never lose likelihood; "all" moves both. An unknown name is refused.
TEST(Refinement, NloptMovesOnlyTheChosenVariables) {
  const Transfer t("pinch");
  const Planner planner = t.planner();
  const PlanningScene ps = planner.buildScene(t.model, t.test_features, 4);
  const Objective objective(ps, planner.experts(), planner.options().objective);
  std::vector<Grasp> seeds = planner.seedGrasps(ps, 24, 5);
  objective.evaluateLikelihood(seeds);
  std::map<std::uint64_t, const Grasp*> start;
  for (const auto& b : seeds) start[b.id] = &b;
  auto moves = [&](const std::string& variables) {
    optimisers::NloptRefinementOptions o;
    o.max_evaluations = 80;
    o.initial_step_joint = 0.02;
    o.variables = variables;
    std::vector<Grasp> after = seeds;
    optimisers::NloptRefinement(o).optimise(objective, after, 1);
    double wrist = 0.0, joints = 0.0;
    for (const auto& a : after) {
      const Grasp& b = *start[a.id];
      EXPECT_GE(a.log_likelihood, b.log_likelihood) << variables;
      wrist = std::max({wrist, (a.wrist.p - b.wrist.p).norm(), quatAngle(a.wrist.q, b.wrist.q)});
      joints = std::max(joints, (a.joints - b.joints).cwiseAbs().maxCoeff());
    }
    return std::make_pair(wrist, joints);
  };
  const auto [wrist_w, wrist_j] = moves("wrist");
  EXPECT_GT(wrist_w, 0.0);
  EXPECT_EQ(wrist_j, 0.0);
  const auto [joints_w, joints_j] = moves("joints");
  EXPECT_EQ(joints_w, 0.0);
  EXPECT_GT(joints_j, 0.0);
  const auto [all_w, all_j] = moves("all");
  EXPECT_GT(all_w, 0.0);
  EXPECT_GT(all_j, 0.0);
  optimisers::NloptRefinementOptions bad;
  bad.variables = "fingers";
  EXPECT_THROW(optimisers::NloptRefinement{bad}, InputError);
}

// The contact expert's neighbour lists (one cache slot per refined candidate) change the cost of
// local refinement, not its steps: NLopt's and Ceres's refinements give the same grasps, bit for
// bit, as without lists (neighbourhood_reach = 0).
TEST(Refinement, NeighbourListsRefineIdentically) {
  const Transfer t("pinch");
  const Planner planner = t.planner();
  const PlanningScene ps = planner.buildScene(t.model, t.test_features, 4);
  const std::vector<Grasp> seeds = planner.seedGrasps(ps, 24, 5);
  experts::ContactExpertOptions off;
  off.neighbourhood_reach = 0.0;
  std::vector<std::shared_ptr<const Expert>> without = planner.experts();
  for (auto& e : without)
    if (std::dynamic_pointer_cast<const experts::ContactExpert>(e)) e = std::make_shared<experts::ContactExpert>(off);
  const Objective with_lists(ps, planner.experts(), planner.options().objective);
  const Objective no_lists(ps, without, planner.options().objective);
  ASSERT_TRUE(with_lists.makeCache(1));
  optimisers::NloptRefinementOptions no;
  no.max_evaluations = 120;
  optimisers::CeresRefinementOptions co;
  co.max_iterations = 3;
  for (int which = 0; which < 2; ++which) {
    SCOPED_TRACE(which == 0 ? "nlopt" : "ceres");
    std::vector<Grasp> a = seeds, b = seeds;
    if (which == 0) {
      optimisers::NloptRefinement(no).optimise(with_lists, a, 1);
      optimisers::NloptRefinement(no).optimise(no_lists, b, 1);
    } else {
      optimisers::CeresRefinement(co).optimise(with_lists, a, 1);
      optimisers::CeresRefinement(co).optimise(no_lists, b, 1);
    }
    ASSERT_EQ(a.size(), b.size());
    std::size_t moved = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].id, b[i].id);
      EXPECT_EQ(a[i].log_likelihood, b[i].log_likelihood) << i;
      EXPECT_EQ(a[i].joints, b[i].joints) << i;
      EXPECT_EQ(a[i].wrist.p, b[i].wrist.p) << i;
      moved += a[i].joints != seeds[i].joints;
    }
    EXPECT_GT(moved, a.size() / 2) << "the refinement should move most candidates";
  }
}
