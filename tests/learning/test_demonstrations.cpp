// The five shipped demonstrations (hands/dlr_hit2/demonstrations): grasps a person would accept
// (fingers on the surface, no link more than 2 mm inside the object), and each learns at least
// two contact models.
#include <gtest/gtest.h>

#include <set>

#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"

using namespace poegrasp;

TEST(ShippedDemonstrations, AreAcceptableGraspsAndLearnContactModels) {
  const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  const auto paths = shippedDemonstrationPaths();
  ASSERT_EQ(paths.size(), 5u);
  std::set<std::string> types;
  std::vector<Demonstration> demos;
  for (const auto& p : paths) {
    const Demonstration d = loadDemonstration(p, hand->description().numJoints());
    types.insert(d.grasp_type);
    EXPECT_GE(d.path.size(), 2u) << p;
    const ObjectModel object = demonstrationObject(d);
    const TriangleMesh world = object.mesh.transformed(placeOnTable(object.mesh, d.object_yaw).pose());
    const LinkSurfaceDistance dist(world, 0.001);
    std::vector<Pose> poses;
    hand->forwardKinematics(d.grasp().wrist, d.grasp().joints, poses);
    int touching = 0;
    std::set<std::string> fingers;
    for (int l = 0; l < hand->description().numLinks(); ++l) {
      const auto& link = hand->description().links[static_cast<std::size_t>(l)];
      const double s = dist.distance(link, poses[static_cast<std::size_t>(l)]);
      EXPECT_GT(s, -0.002) << p << ": " << link.name << " is " << -s * 1000 << " mm inside the object";
      if (s < 0.003) {
        ++touching;
        fingers.insert(link.name.substr(0, link.name.find('_')));
      }
    }
    EXPECT_GE(touching, 3) << p;
    EXPECT_TRUE(fingers.count("thumb")) << p << ": the thumb opposes in every shipped grasp";
    EXPECT_GE(fingers.size(), 3u) << p;
    // Joint vectors respect the coupling.
    EXPECT_LT((hand->clampAndCouple(d.grasp().joints) - d.grasp().joints).norm(), 1e-9) << p;
    demos.push_back(d);
  }
  EXPECT_EQ(types, (std::set<std::string>{"handle", "pinch", "pinch_with_support", "power_box", "power_tube"}));
  const ModelFile m = learnModel(*hand, demos, LearningOptions{}, FeatureOptions{});
  for (const auto& t : m.types) EXPECT_GE(t.contacts.size(), 2u) << t.name;
}
