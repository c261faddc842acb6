// Model and demonstration files: exact round trips and clear errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include <functional>
#include <unistd.h>
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/grasp_model.hpp"

using namespace poegrasp;
namespace fs = std::filesystem;

namespace {

// This process's scratch directory, removed when the test binary exits.
struct ScratchDir {
  fs::path dir = fs::temp_directory_path() / ("poegrasp_test_files_" + std::to_string(::getpid()));
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

std::string tempPath(const std::string& name) {
  static ScratchDir scratch;
  fs::create_directories(scratch.dir);
  return (scratch.dir / name).string();
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// A small model: a fingertip on a plane (see test_contact_model.cpp) and a configuration model.
ModelFile smallModel(const Hand& hand) {
  FeatureCloud f;
  for (double x = -0.05; x <= 0.05; x += 0.002)
    for (double y = -0.05; y <= 0.05; y += 0.002) {
      SurfaceFeature s;
      s.p = Vec3(x, y, 0);
      s.r = Eigen::Vector2d(0.1 * x, -0.2 * y);
      f.features.push_back(s);
    }
  Demonstration d;
  d.grasp_type = "tip";
  d.source = "<test>";
  Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
  std::vector<Pose> at_identity;
  hand.forwardKinematics(Pose::identity(), q, at_identity);
  const int link = hand.description().linkIndex("index_distal");
  const Pose wrist = Pose(Vec3(0, 0, 0.0105), Quat::Identity()) * at_identity[static_cast<std::size_t>(link)].inverse();
  Eigen::VectorXd pre = Eigen::VectorXd::Zero(20);
  q[5] = 0.1;
  d.path = {Waypoint{wrist, pre}, Waypoint{wrist, hand.clampAndCouple(q)}};
  ModelFile m;
  m.hand_name = hand.description().name;
  for (const auto& j : hand.description().joints) m.hand_joints.push_back(j.name);
  for (const auto& l : hand.description().links) m.hand_links.push_back(l.name);
  m.types.push_back(learnGraspType(hand, d, f, m.options));
  return m;
}

}  // namespace

TEST(ModelFile, SaveLoadRoundTripsExactly) {
  const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  const ModelFile m = smallModel(*hand);
  ASSERT_FALSE(m.types[0].contacts.empty());
  const std::string path = tempPath("model.json");
  saveModel(path, m);
  const ModelFile l = loadModel(path);
  ASSERT_EQ(l.types.size(), 1u);
  const auto& a = m.types[0];
  const auto& b = l.types[0];
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    const auto& ka = a.contacts[i].kernels();
    const auto& kb = b.contacts[i].kernels();
    ASSERT_EQ(ka.size(), kb.size());
    EXPECT_EQ(a.contacts[i].weightSum(), b.contacts[i].weightSum());
    EXPECT_EQ(a.contacts[i].bandwidth().sigma_r, b.contacts[i].bandwidth().sigma_r);
    for (std::size_t k = 0; k < ka.size(); ++k) {
      EXPECT_EQ(ka[k].u.p, kb[k].u.p);
      EXPECT_EQ(ka[k].u.q.coeffs(), kb[k].u.q.coeffs());
      EXPECT_EQ(ka[k].r, kb[k].r);
      EXPECT_EQ(ka[k].weight, kb[k].weight);
    }
    // Same values, bit for bit, from the loaded model.
    const Pose u(Vec3(0.001, 0.002, 0.01), Quat::Identity());
    EXPECT_EQ(a.contacts[i].logDensity(u, Eigen::Vector2d(0, 0)), b.contacts[i].logDensity(u, Eigen::Vector2d(0, 0)));
  }
  EXPECT_EQ(a.configuration.weights(), b.configuration.weights());
  for (std::size_t k = 0; k < a.configuration.kernels().size(); ++k)
    EXPECT_EQ(a.configuration.kernels()[k], b.configuration.kernels()[k]);
  EXPECT_EQ(a.configuration.logDensity(a.configuration.grasp()), b.configuration.logDensity(b.configuration.grasp()));
  ASSERT_EQ(a.path.size(), b.path.size());
  EXPECT_EQ(a.path[1].joints, b.path[1].joints);
  // Saving the loaded model again gives the same bytes.
  const std::string again = tempPath("model2.json");
  saveModel(again, l);
  EXPECT_EQ(readFile(path), readFile(again));
}

TEST(ModelFile, TruncatedForeignAndOtherVersionsAreClearErrors) {
  const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  const std::string path = tempPath("model.json");
  saveModel(path, smallModel(*hand));
  const std::string text = readFile(path);
  const std::string cut = tempPath("cut.json");
  writeFileAtomic(cut, text.substr(0, text.size() / 2));
  EXPECT_NE(errorOf([&] { loadModel(cut); }).find("truncated"), std::string::npos);
  const std::string foreign = tempPath("foreign.json");
  writeFileAtomic(foreign, "{\"hello\": 1}");
  EXPECT_NE(errorOf([&] { loadModel(foreign); }).find("not a poegrasp model file"), std::string::npos);
  std::string v2 = text;
  v2.replace(v2.find("\"version\":1"), 11, "\"version\":2");
  const std::string other = tempPath("v2.json");
  writeFileAtomic(other, v2);
  EXPECT_NE(errorOf([&] { loadModel(other); }).find("version 2"), std::string::npos);
  EXPECT_NE(errorOf([&] { loadModel(tempPath("missing.json")); }).find("no such file"), std::string::npos);
}

TEST(ModelFile, AModelForAnotherHandIsRefused) {
  const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  const ModelFile m = smallModel(*hand);
  const auto gripper = loadUrdfHand(std::string(POEGRASP_SOURCE_DIR) + "/hands/gripper/hand.yaml");
  const std::string msg = errorOf([&] { checkModelHand(m, *gripper, "m.json"); });
  EXPECT_NE(msg.find("learned for hand 'dlr_hit2'"), std::string::npos) << msg;
  EXPECT_NO_THROW(checkModelHand(m, *hand, "m.json"));
}

TEST(Demonstration, RoundTripAndErrorsNameFileLineAndKey) {
  Demonstration d;
  d.grasp_type = "pinch";
  d.object_procedural = "vitamin_tube";
  d.object_yaw = 0.25;
  Waypoint w{Pose(Vec3(0.1, 0.2, 0.3), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY()))), Eigen::VectorXd::LinSpaced(20, 0, 0.5)};
  d.path = {w, w};
  const std::string path = tempPath("demo.yaml");
  saveDemonstration(path, d);
  const Demonstration l = loadDemonstration(path, 20);
  EXPECT_EQ(l.grasp_type, "pinch");
  EXPECT_EQ(l.object_yaw, 0.25);
  EXPECT_EQ(l.path[1].joints, w.joints);
  EXPECT_EQ(l.path[0].wrist.p, w.wrist.p);
  EXPECT_NEAR(quatAngle(l.path[0].wrist.q, w.wrist.q), 0.0, 1e-12);

  std::string text = readFile(path);
  auto withText = [&](const std::string& t) {
    const std::string p = tempPath("bad.yaml");
    writeFileAtomic(p, t);
    return errorOf([&] { loadDemonstration(p, 20); });
  };
  std::string typo = text;
  typo.replace(typo.find("grasp_type"), 10, "grasp_typ");
  EXPECT_NE(withText(typo).find("grasp_typ: unknown key"), std::string::npos) << withText(typo);
  EXPECT_NE(withText(text.substr(0, text.find("path:"))).find("missing required key 'path'"), std::string::npos);
  const std::string msg = errorOf([&] { loadDemonstration(path, 16); });
  EXPECT_NE(msg.find("path[0].joints: expected 16 numbers, got 20"), std::string::npos) << msg;
  EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
  std::string nonunit = text;
  const auto q = nonunit.find("quaternion_wxyz: [") + 18;
  nonunit.replace(q, nonunit.find(',', q) - q, "3");
  EXPECT_NE(withText(nonunit).find("not unit"), std::string::npos) << withText(nonunit);
  EXPECT_NE(withText("[1, 2").find("not valid YAML"), std::string::npos);
}
