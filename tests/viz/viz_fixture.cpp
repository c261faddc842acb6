#include "viz_fixture.hpp"

#include <filesystem>

#include "poegrasp/cloud/cloud_io.hpp"

namespace poegrasp::viztest {

namespace {

// A joint vector: every finger's abduction 0, proximal and medial flexed by `flex` (rad),
// couplings re-imposed by the hand.
Eigen::VectorXd flexed(const Hand& hand, double flex) {
  const auto& d = hand.description();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(d.numJoints());
  for (int j = 0; j < d.numJoints(); ++j) {
    const std::string& n = d.joints[static_cast<std::size_t>(j)].name;
    if (n.find("abduction") == std::string::npos) q[j] = flex;
  }
  return hand.clampAndCouple(q);
}

PlannedGrasp makeGrasp(const Hand& hand, const std::string& type, int type_index, const Pose& wrist, double log_l) {
  PlannedGrasp p;
  p.type_name = type;
  p.grasp.type = type_index;
  p.grasp.wrist = wrist;
  p.grasp.joints = flexed(hand, 0.6);
  p.grasp.log_contact = log_l - 3.0;
  p.grasp.log_configuration = 3.0;
  p.grasp.log_collision = -0.5;
  p.grasp.log_likelihood = log_l;
  p.grasp.log_normalised = log_l - 0.5;
  // The approach: 8 cm back along the palm normal (hand +x) with the fingers open, then halfway.
  const Vec3 back = wrist.q * Vec3(-0.08, 0, 0);
  for (int k = 0; k < 3; ++k) {
    const double s = 1.0 - k / 2.0;
    Waypoint w;
    w.wrist = Pose(wrist.p + s * back, wrist.q);
    w.joints = flexed(hand, 0.6 * (1.0 - s));
    p.approach.push_back(w);
  }
  return p;
}

}  // namespace

VizFixture makeVizFixture() {
  VizFixture f;
  f.hand = loadUrdfHand(defaultHandUrdfPath());
  const ObjectModel mug = makeProceduralObject("mug");
  ScanOptions so;
  so.noise.enabled = false;  // a clean cloud: the pictures are about the hand
  f.scan = scanMesh(mug.mesh, 0.0, so, 1);
  GraspsFile& g = f.grasps;
  const auto& d = f.hand->description();
  g.hand = d.name;
  for (const auto& j : d.joints) g.joint_names.push_back(j.name);
  g.seed = 1;
  g.preset = "one-view";
  g.object_pose = f.scan.placement.pose();
  g.object_path = "procedural:mug";
  g.type_names = {"wrap", "side"};
  g.grasps.push_back(makeGrasp(*f.hand, "wrap", 0, Pose(Vec3(-0.075, -0.12, 0.05), Quat::Identity()), -40.0));
  g.grasps.push_back(makeGrasp(*f.hand, "side", 1,
                               Pose(Vec3(0.12, -0.075, 0.05), Quat(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()))),
                               -55.0));
  return f;
}

void writeVizFixture(const VizFixture& f, const std::string& dir) {
  std::filesystem::create_directories(dir);
  GraspsFile g = f.grasps;
  g.cloud_path = dir + "/cloud.pcd";
  savePointCloud(g.cloud_path, f.scan.cloud);
  saveGrasps(dir + "/grasps.json", g);
}

}  // namespace poegrasp::viztest
