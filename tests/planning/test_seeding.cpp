// Seeds shared out by a pilot (PlannerOptions::seed_pilot_fraction): the five shipped types on a 1-view
// scan of the YCB mug. Without a pilot the seeds are Table 1's equal shares, unchanged; with one,
// the pilot's seeds come first and unchanged, every type keeps its floor, the rest follows the
// types' counts among the pilot's selection, and the list is the same for any thread count.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "experts/collision/collision_expert.hpp"
#include "experts/configuration/configuration_expert.hpp"
#include "experts/contact/contact_expert.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/learning/learner.hpp"

using namespace poegrasp;

namespace {

struct MugScene {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  std::shared_ptr<const ModelFile> model;
  FeatureCloud features;
  bool available = false;
  MugScene() {
    const std::string mug = std::string(POEGRASP_SHARED_DIR) + "/data/objects/ycb/025_mug";
    if (!std::filesystem::exists(mug + "/mesh.stl")) return;
    std::vector<Demonstration> demos;
    for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, 20));
    model = std::make_shared<const ModelFile>(learnModel(*hand, demos, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 1;
    features = computeFeatures(scanMesh(loadObjectDir(mug).mesh, 0.0, so, 1).cloud, FeatureOptions{}, 1);
    available = true;
  }
  Planner planner(int pilot, int threads = 1) const {
    PlannerOptions o;
    o.initial_candidates = 2500;
    o.seed_pilot_fraction = pilot / 2500.0;
    o.query.num_kernels = 1000;
    o.objective.threads = threads;
    return Planner(hand, experts(), {}, o);
  }
  static std::vector<std::shared_ptr<const Expert>> experts() {
    return {std::make_shared<experts::ContactExpert>(), std::make_shared<experts::ConfigurationExpert>(),
            std::make_shared<experts::CollisionExpert>()};
  }
};

const MugScene& mug() {
  static const MugScene s;
  return s;
}

bool samePoses(const Grasp& a, const Grasp& b) {
  return a.id == b.id && a.type == b.type && a.seed_link == b.seed_link && a.wrist.p == b.wrist.p &&
         a.wrist.q.coeffs() == b.wrist.q.coeffs() && a.joints == b.joints;
}

}  // namespace

TEST(Seeding, WithoutAPilotTheSharesAreEqual) {
  const MugScene& m = mug();
  if (!m.available) GTEST_SKIP() << "no YCB mug in ../shared";
  const Planner p = m.planner(0);
  const PlanningScene scene = p.buildScene(m.model, m.features, 3);
  const Objective objective(scene, p.experts(), p.options().objective);
  const std::vector<Grasp> a = p.initialCandidates(scene, objective, 11);
  const std::vector<Grasp> b = p.seedGrasps(scene, 2500, 11);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_TRUE(samePoses(a[k], b[k])) << k;
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].type, static_cast<int>(k / 500)) << k;
}

TEST(Seeding, APilotSharesTheRestByWhatItsSelectionKeeps) {
  const MugScene& m = mug();
  if (!m.available) GTEST_SKIP() << "no YCB mug in ../shared";
  const int pilot = 500;
  const Planner p = m.planner(pilot);
  const PlanningScene scene = p.buildScene(m.model, m.features, 3);
  const Objective objective(scene, p.experts(), p.options().objective);
  const std::vector<Grasp> seeds = p.initialCandidates(scene, objective, 11);
  ASSERT_EQ(seeds.size(), 2500u);
  // The pilot's seeds first, exactly the equal-share seeds of that count.
  const std::vector<Grasp> first = p.seedGrasps(scene, pilot, 11);
  for (std::size_t k = 0; k < first.size(); ++k) ASSERT_TRUE(samePoses(seeds[k], first[k])) << k;
  // Every id once: the annealing's random streams are per id.
  std::set<std::uint64_t> ids;
  for (const Grasp& g : seeds) ids.insert(g.id);
  EXPECT_EQ(ids.size(), seeds.size());
  EXPECT_EQ(*ids.rbegin(), seeds.size() - 1);
  // What the pilot's selection keeps (Eq. 24-26), counted by type, independently of the planner.
  std::vector<Grasp> kept = first;
  objective.evaluateLikelihood(kept);
  objective.selectTop(kept, 50);  // seed_pilot_keep 0.1 of 500
  std::vector<double> share(5, 0.0);
  for (const Grasp& g : kept) share[static_cast<std::size_t>(g.type)] += 1.0;
  std::vector<std::size_t> after(5, 0);
  for (std::size_t k = first.size(); k < seeds.size(); ++k) ++after[static_cast<std::size_t>(seeds[k].type)];
  const double rest = 2000.0, floor_each = 0.25 * rest / 5.0;  // seed_floor 0.25 of an equal share
  int most = 0;
  for (int t = 0; t < 5; ++t) {
    const double want = floor_each + (rest - 5.0 * floor_each) * share[static_cast<std::size_t>(t)] / 50.0;
    EXPECT_NEAR(static_cast<double>(after[static_cast<std::size_t>(t)]), want, 1.0) << m.model->types[static_cast<std::size_t>(t)].name;
    EXPECT_GE(after[static_cast<std::size_t>(t)], 100u) << "below its floor";
    if (share[static_cast<std::size_t>(t)] > share[static_cast<std::size_t>(most)]) most = t;
  }
  // The shares are not equal on this scene (the selection favours a type), so the test bites.
  EXPECT_GT(after[static_cast<std::size_t>(most)], 600u) << m.model->types[static_cast<std::size_t>(most)].name;
  // The same list on two threads.
  const Planner p2 = m.planner(pilot, 2);
  const Objective objective2(scene, p2.experts(), p2.options().objective);
  const std::vector<Grasp> two = p2.initialCandidates(scene, objective2, 11);
  ASSERT_EQ(two.size(), seeds.size());
  for (std::size_t k = 0; k < two.size(); ++k) ASSERT_TRUE(samePoses(two[k], seeds[k])) << k;
}

TEST(Seeding, APilotOfTheWholeBudgetIsRefused) {
  const MugScene& m = mug();
  PlannerOptions o;
  o.initial_candidates = 1000;
  o.seed_pilot_fraction = 1.0;
  EXPECT_THROW(Planner(m.hand, MugScene::experts(), {}, o), InputError);
  o.seed_pilot_fraction = -0.1;
  EXPECT_THROW(Planner(m.hand, MugScene::experts(), {}, o), InputError);
  o.seed_pilot_fraction = 0.1;
  o.seed_floor = 1.5;
  EXPECT_THROW(Planner(m.hand, MugScene::experts(), {}, o), InputError);
  o.seed_floor = 0.25;
  o.seed_pilot_keep = 0;
  EXPECT_THROW(Planner(m.hand, MugScene::experts(), {}, o), InputError);
}
