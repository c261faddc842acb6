// Both presets of Table 1 on a 1-view and a 7-view cloud of the YCB mug: at least 500 and 2500
// final candidates, every one within the joint limits, with a unit quaternion, off the table.
#include <gtest/gtest.h>

#include <filesystem>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/plan_session.hpp"
#include "poegrasp/learning/learner.hpp"

using namespace poegrasp;

namespace {

std::shared_ptr<const ModelFile> shippedModel() {
  static std::shared_ptr<const ModelFile> model = [] {
    const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
    std::vector<Demonstration> demos;
    for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, 20));
    return std::make_shared<const ModelFile>(learnModel(*hand, demos, LearningOptions{}, FeatureOptions{}));
  }();
  return model;
}

void checkPreset(const std::string& preset, int views, std::size_t at_least) {
  const std::string mug = std::string(POEGRASP_SHARED_DIR) + "/data/objects/ycb/025_mug";
  if (!std::filesystem::exists(mug + "/mesh.stl")) GTEST_SKIP() << "no " << mug;
  const ObjectModel object = loadObjectDir(mug);
  ScanOptions so;
  so.views = views;
  const PointCloud cloud = scanMesh(object.mesh, 0.4, so, 5).cloud;
  PluginSearchPath search;
  search.use_environment = false;
  const PluginHost host(search);
  PlanRequest r;
  r.preset = preset;
  r.seed = 5;
  r.threads = 2;
  // Keep every final candidate in the output (no merging of near-duplicates) to check them all.
  r.overrides = {"planner.params.cluster_position=0", "planner.params.max_output=10000000"};
  const PlanSetup setup = setupPlanner(r, host);
  const GraspsFile f = runPlan(setup, shippedModel(), "<shipped>", cloud, "<scan>", r);
  EXPECT_GE(f.candidates_collision_free, at_least) << preset;
  EXPECT_EQ(f.grasps.size(), f.candidates_collision_free);
  const Hand& hand = setup.planner->hand();
  std::vector<Pose> poses;
  for (const auto& p : f.grasps) {
    const Grasp& g = p.grasp;
    EXPECT_NEAR(g.wrist.q.norm(), 1.0, 1e-9);
    EXPECT_LT((hand.clampAndCouple(g.joints) - g.joints).norm(), 1e-12) << "outside the joint limits or uncoupled";
    hand.forwardKinematics(g.wrist, g.joints, poses);
    for (std::size_t l = 0; l < poses.size(); ++l)
      for (const auto& piece : hand.description().links[l].collision)
        for (const Vec3& v : piece.vertices) ASSERT_GE(poses[l].transform(v).z(), -0.002) << "a link goes through the table";
    EXPECT_TRUE(std::isfinite(g.log_normalised));
  }
  // Ranked best first by Eq. 26.
  for (std::size_t i = 1; i < f.grasps.size(); ++i)
    EXPECT_GE(f.grasps[i - 1].grasp.log_normalised, f.grasps[i].grasp.log_normalised);
}

}  // namespace

TEST(Presets, OneViewReturnsAtLeast500CandidatesOffTheTable) { checkPreset("one-view", 1, 500); }
TEST(Presets, SevenViewsReturnsAtLeast2500CandidatesOffTheTable) { checkPreset("seven-views", 7, 2500); }
