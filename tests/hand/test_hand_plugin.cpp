// hands/*/hand.yaml load through the plugin host as `urdf_hand` components and give the same hand
// as UrdfHand::fromFile.
#include <gtest/gtest.h>

#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/plugin/host.hpp"

using namespace poegrasp;

namespace {
PluginHost& host() {
  static PluginHost h([] {
    PluginSearchPath s;
    s.dirs = {POEGRASP_PLUGIN_DIR};
    return s;
  }());
  return h;
}
}  // namespace

TEST(UrdfHandPlugin, HandYamlFilesLoad) {
  for (const char* name : {"dlr_hit2", "gripper"}) {
    const std::string dir = std::string(POEGRASP_SOURCE_DIR) + "/hands/" + name;
    auto g = ComponentGraph::loadFile(dir + "/hand.yaml", host());
    auto hand = g.instantiateAs<Hand>("hand");
    auto ref = loadUrdfHand(dir + "/hand.yaml");
    ASSERT_EQ(hand->description().numJoints(), ref->description().numJoints()) << name;
    const Eigen::VectorXd q = hand->clampAndCouple(Eigen::VectorXd::Constant(ref->description().numJoints(), 0.3));
    std::vector<Pose> a, b;
    hand->forwardKinematics(Pose(), q, a);
    ref->forwardKinematics(Pose(), q, b);
    ASSERT_EQ(a.size(), b.size());
    for (size_t l = 0; l < a.size(); ++l) EXPECT_EQ(a[l].p, b[l].p) << name;
  }
}

TEST(UrdfHandPlugin, BadUrdfNamesTheConfigKey) {
  const std::string yaml = "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params:\n      urdf: nope.urdf\n";
  try {
    auto g = ComponentGraph::loadString(yaml, "inline.yaml", host(), {}, "/tmp");
    g.instantiate("hand");
    FAIL();
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("components.hand.params.urdf"), std::string::npos) << m;
  }
}
