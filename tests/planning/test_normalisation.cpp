// Eq. 26: a grasp type with fewer links is ranked fairly against one with more.
#include <gtest/gtest.h>

#include "experts/configuration/configuration_expert.hpp"
#include "experts/contact/contact_expert.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/objective.hpp"

using namespace poegrasp;

namespace {

// A query density whose single kernel sits 3 mm from `s`: log Q(s) = -(3 mm)^2 / (2 sigma^2) =
// -0.18 with peak-1 kernels, the same for every link, so a type's log L_Q is that value times
// its number of densities.
QueryDensity densityAt(int link, const Pose& s) {
  return QueryDensity(link, {Pose(s.p + Vec3(0.003, 0, 0), s.q)}, {1.0}, 0.005, 200.0, 25.0);
}

}  // namespace

TEST(Normalisation, Eq26RanksATypeWithFewerLinksFairly) {
  auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  const auto& d = hand->description();
  const Eigen::VectorXd q = hand->clampAndCouple(Eigen::VectorXd::Constant(20, 0.3));
  std::vector<Pose> poses;
  hand->forwardKinematics(Pose::identity(), q, poses);
  auto model = std::make_shared<ModelFile>();
  ConfigurationModel config({q, q}, {1.0, 1.0}, 0.0157, q);
  for (const char* name : {"two_links", "four_links"}) {
    GraspTypeModel t;
    t.name = name;
    t.configuration = config;
    model->types.push_back(t);
  }
  PlanningScene scene;
  scene.hand = hand;
  scene.model = model;
  SurfaceFeature f;
  scene.features.features.push_back(f);
  const std::vector<std::string> two = {"thumb_distal", "index_distal"};
  const std::vector<std::string> four = {"thumb_distal", "index_distal", "middle_distal", "ring_distal"};
  scene.densities.resize(2);
  for (const auto& n : two) scene.densities[0].push_back(densityAt(d.linkIndex(n), poses[static_cast<std::size_t>(d.linkIndex(n))]));
  for (const auto& n : four) scene.densities[1].push_back(densityAt(d.linkIndex(n), poses[static_cast<std::size_t>(d.linkIndex(n))]));
  ASSERT_EQ(scene.maxDensities(), 4);
  std::vector<std::shared_ptr<const Expert>> experts = {std::make_shared<experts::ContactExpert>(),
                                                        std::make_shared<experts::ConfigurationExpert>()};
  ObjectiveOptions o;
  o.table_margin = 0.0;
  scene.table_height = -10.0;  // nothing touches this table
  const Objective objective(scene, experts, o);
  std::vector<Grasp> g(2);
  for (int t = 0; t < 2; ++t) {
    g[static_cast<std::size_t>(t)].type = t;
    g[static_cast<std::size_t>(t)].id = static_cast<std::uint64_t>(t);
    g[static_cast<std::size_t>(t)].joints = q;
  }
  objective.evaluateSelection(g);
  const double per_link = g[0].log_contact / 2.0;
  EXPECT_NEAR(per_link, -0.18, 1e-9);
  EXPECT_NEAR(g[1].log_contact, 4.0 * per_link, 1e-9);
  // Unnormalised (Eq. 23) the four-link type is worse by two links' worth of log density ...
  EXPECT_NEAR(g[1].log_likelihood - g[0].log_likelihood, 2.0 * per_link, 1e-9);
  // ... Eq. 26 raises L_Q to N_max / N_g and the two equally good grasps rank equally.
  EXPECT_NEAR(g[0].log_normalised, g[1].log_normalised, 1e-9);
  // Moving one link of the four-link type off its density must now rank it below.
  std::vector<Grasp> worse = g;
  worse[1].joints[13] += 0.2;  // ring proximal
  worse[1].joints = hand->clampAndCouple(worse[1].joints);
  objective.evaluateSelection(worse);
  EXPECT_LT(worse[1].log_normalised, worse[0].log_normalised);
  // The original's additive option is also available and finite.
  ObjectiveOptions additive = o;
  additive.normalisation = ObjectiveOptions::Normalisation::Additive;
  const Objective add(scene, experts, additive);
  std::vector<Grasp> h = g;
  add.evaluateSelection(h);
  EXPECT_TRUE(std::isfinite(h[0].log_normalised));
  EXPECT_NEAR(h[1].log_normalised, h[1].log_likelihood, 1e-9);  // N_max = N_g: no penalty
}
