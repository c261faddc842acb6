// The MuJoCo hand driver: the generated model agrees with the hand's kinematics, concave objects
// stay concave, and the execution protocol judges hand-placed grasps of the DLR-HIT II correctly
// (issue 6: a power grasp of a cylinder lifts it; the same grasp 10 cm away never lifts it; a
// pre-grasp inside the object is infeasible). Plus the plugin through the host.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mujoco_driver.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/plugin/host.hpp"

using namespace poegrasp;

namespace {

std::shared_ptr<const UrdfHand> dlrHand() {
  static auto h = loadUrdfHand(defaultHandUrdfPath());
  return h;
}
const mujoco_driver::Driver& driver() {
  static mujoco_driver::Driver d(dlrHand(), {});
  return d;
}

// A power grasp of the procedural "tube" (r 0.035, h 0.20, standing at the origin), placed by hand.
// Hand frame (dlr-hit2.md): fingers along +y, palm towards +x, flexion curls towards +x. The hand
// is turned 180 deg about world x (hand x = world x, hand y = -world y, hand z = -world z) so the
// fingers wrap horizontally around the vertical tube with the thumb opposite them; the tube's axis
// is at hand (0.05, 0.155): 7 mm in front of the straight fingers, past the medial joints, clear of
// the thumb. The hand slides in along its +y (world -y) with the fingers open, then closes.
ExecutionRequest tubeGrasp(const Vec3& shift = Vec3::Zero()) {
  const HandDescription& h = dlrHand()->description();
  const Eigen::VectorXd open = Eigen::VectorXd::Zero(h.numJoints());
  Eigen::VectorXd closed = open;
  for (int j = 0; j < h.numJoints(); ++j) {
    const std::string& n = h.joints[j].name;
    if (n.find("proximal") != std::string::npos || n.find("medial") != std::string::npos ||
        n.find("distal") != std::string::npos)
      closed[j] = 0.5;
  }
  const Pose grasp(Vec3(-0.05, 0.155, 0.10) + shift, Quat(Eigen::AngleAxisd(M_PI, Vec3::UnitX())));
  Pose pre = grasp;
  pre.p.y() += 0.08;
  ExecutionRequest r;
  r.approach = {{pre, open}, {grasp, open}, {grasp, closed}};
  r.object = std::make_shared<const ObjectModel>(makeProceduralObject("tube"));
  r.object_pose = placeOnTable(r.object->mesh, 0).pose();
  return r;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

// The MJCF bodies are generated from the hand description: MuJoCo's forward kinematics gives the
// same link poses as the hand's own (to rounding: positions in the XML have 10 digits).
TEST(MujocoDriver, ModelKinematicsMatchTheHand) {
  const auto& hand = *dlrHand();
  const HandDescription& h = hand.description();
  Rng rng(7, 0);
  const ObjectModel obj = makeProceduralObject("cylinder");
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd q(h.numJoints());
    for (int j = 0; j < h.numJoints(); ++j) q[j] = h.joints[j].lower + rng.uniform() * (h.joints[j].upper - h.joints[j].lower);
    q = hand.clampAndCouple(q);
    const Pose wrist(Vec3(0.1 * trial, -0.2, 0.3),
                     Quat(Eigen::AngleAxisd(0.7 * trial + 0.3, Vec3(1, 2, 3).normalized())));
    std::vector<Pose> expected;
    hand.forwardKinematics(wrist, q, expected);
    const std::vector<Pose> got = driver().mujocoLinkPoses(obj, wrist, q);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t l = 0; l < got.size(); ++l) {
      EXPECT_LT((got[l].p - expected[l].p).norm(), 1e-8) << h.links[l].name;
      EXPECT_LT(quatAngle(got[l].q, expected[l].q), 1e-7) << h.links[l].name;
    }
  }
}

// A concave object without supplied pieces keeps its cavity in physics: a sphere dropped into the
// slab-decomposed bowl comes to rest inside it (on the convex hull it would rest above the rim).
TEST(MujocoDriver, SlabBowlHoldsADroppedSphere) {
  ObjectModel bowl = makeProceduralObject("bowl");
  bowl.pieces.clear();
  const std::vector<ConvexPiece> pieces = surfaceSlabDecomposition(bowl.mesh);
  std::string xml = "<mujoco><option timestep=\"0.002\" cone=\"elliptic\"/><size njmax=\"4000\" nconmax=\"1000\"/><asset>";
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    xml += "<mesh name=\"p" + std::to_string(k) + "\" vertex=\"";
    for (const Vec3& v : pieces[k]) xml += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + " ";
    xml += "\"/>";
  }
  xml += "</asset><worldbody><geom type=\"plane\" size=\"1 1 0.01\"/>";
  for (std::size_t k = 0; k < pieces.size(); ++k) xml += "<geom type=\"mesh\" mesh=\"p" + std::to_string(k) + "\"/>";
  xml += "<body name=\"ball\" pos=\"0.01 0.005 0.12\"><freejoint/><geom type=\"sphere\" size=\"0.015\" mass=\"0.02\"/></body>";
  xml += "</worldbody></mujoco>";
  const std::string path = (std::filesystem::temp_directory_path() / ("poegrasp_slab_bowl_" + std::to_string(::getpid()) + ".xml")).string();
  { std::ofstream(path) << xml; }
  char err[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
  std::filesystem::remove(path);
  ASSERT_NE(m, nullptr) << err;
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 1000; ++i) mj_step(m, d);
  const int ball = mj_name2id(m, mjOBJ_BODY, "ball");
  const Vec3 p(d->xpos[3 * ball], d->xpos[3 * ball + 1], d->xpos[3 * ball + 2]);
  mj_deleteData(d);
  mj_deleteModel(m);
  // The bowl's rim is about 0.055 high and 0.08 in radius; its inside bottom about 4 mm up.
  const double rim = bowl.mesh.bounds().max().z();
  EXPECT_LT(p.z(), rim - 0.015) << p.transpose();
  EXPECT_GT(p.z(), 0.015) << p.transpose();  // and not through the bottom
  EXPECT_LT(p.head<2>().norm(), 0.07) << p.transpose();
}

TEST(MujocoDriver, PowerGraspOfATubeLifts) {
  const ExecutionResult r = driver().execute(tubeGrasp());
  EXPECT_TRUE(r.success) << executionResultSummary(r);
  EXPECT_EQ(r.outcome, ExecutionOutcome::Ok);
  EXPECT_GT(r.final_height, 0.10);
  EXPECT_LT(r.start_penetration, 1e-3);
  // Stiff contacts: the 10 N squeeze sinks no finger more than 1.5 mm into the tube.
  EXPECT_LT(r.squeeze_penetration, 1.5e-3) << executionResultSummary(r);
  // An enveloping grasp: palm, thumb and fingers all touch it.
  EXPECT_TRUE(contains(r.contacts, "palm")) << executionResultSummary(r);
  EXPECT_GE(r.contacts.size(), 5u) << executionResultSummary(r);
  // The hand-placed grasp pose already touches it; the squeeze adds links.
  EXPECT_FALSE(r.approach_contacts.empty()) << executionResultSummary(r);
  EXPECT_GE(r.grasp_contacts.size(), r.approach_contacts.size()) << executionResultSummary(r);
  // The closing fingers pull the tube into the palm (about 1 cm as they close at the grasp pose,
  // 2 cm in the squeeze: the palm touches it only after the squeeze), so a displacement alone is
  // no failure; the evaluation counts it only when nothing touches the object afterwards.
  EXPECT_FALSE(contains(r.approach_contacts, "palm")) << executionResultSummary(r);
  EXPECT_GT(r.squeeze_displacement, 5e-3) << executionResultSummary(r);
  EXPECT_LT(r.approach_displacement + r.squeeze_displacement, 0.05) << executionResultSummary(r);
  // It is held, not balanced: little slip over the 10 s hold, and the disturbance test passes.
  EXPECT_LT(r.hold_displacement, 0.02) << executionResultSummary(r);
  EXPECT_TRUE(r.disturbance.run);
  EXPECT_TRUE(r.disturbance.success) << executionResultSummary(r);
}

// MuJoCo's default contact softness (solref 0.02 s, solimp 0.9 0.95) lets the same squeeze sink
// the fingers several millimetres into a 0.1 kg object; the driver's defaults are what keep it
// rigid (docs/simulation.md).
TEST(MujocoDriver, DefaultMujocoContactsAreSofterThanTheDrivers) {
  mujoco_driver::Options soft;
  soft.contact_timeconst = 0.02;
  soft.contact_solimp = {0.9, 0.95, 0.001};
  ExecutionRequest req = tubeGrasp();
  req.options.disturbance = false;
  const ExecutionResult a = mujoco_driver::Driver(dlrHand(), soft).execute(req);
  const ExecutionResult b = driver().execute(req);
  EXPECT_GT(a.squeeze_penetration, 2.0 * b.squeeze_penetration) << executionResultSummary(a) << executionResultSummary(b);
  EXPECT_GT(a.squeeze_penetration, 2e-3) << executionResultSummary(a);
}

TEST(MujocoDriver, SameGraspTenCentimetresAwayNeverLifts) {
  // 10 cm further along the approach: the fingers close in front of the tube.
  ExecutionRequest req = tubeGrasp(Vec3(0, 0.10, 0));
  req.options.disturbance = false;
  const ExecutionResult r = driver().execute(req);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.outcome, ExecutionOutcome::NeverLifted) << executionResultSummary(r);
  EXPECT_TRUE(r.approach_contacts.empty()) << executionResultSummary(r);  // missed: nothing touched at any point
  EXPECT_TRUE(r.grasp_contacts.empty()) << executionResultSummary(r);
  EXPECT_LT(r.approach_displacement, 1e-3) << executionResultSummary(r);  // and the tube never moved
  EXPECT_LT(r.squeeze_displacement, 1e-3) << executionResultSummary(r);
  EXPECT_LT(r.final_height, 0.01);
  EXPECT_FALSE(r.disturbance.run);
  EXPECT_NE(r.reason.find("never rose"), std::string::npos) << r.reason;
}

// The same path ending 3 cm further on: the palm drives into the tube on the way, and the driver
// reports how far the approach moved it (the evaluation's "knocked away during the approach").
TEST(MujocoDriver, AnApproachThroughTheObjectReportsItsDisplacement) {
  ExecutionRequest req = tubeGrasp(Vec3(0, -0.03, 0));
  req.options.disturbance = false;
  const ExecutionResult r = driver().execute(req);
  EXPECT_NE(r.outcome, ExecutionOutcome::Infeasible) << executionResultSummary(r);
  EXPECT_GT(r.approach_displacement, 0.01) << executionResultSummary(r);
  EXPECT_NE(executionResultToJson(r).find("\"approach_displacement\""), std::string::npos);
}

TEST(MujocoDriver, PregraspInsideTheObjectIsInfeasible) {
  // The whole path shifted 0.2 m along world y: the pre-grasp's palm is inside the tube.
  ExecutionRequest req = tubeGrasp(Vec3(0, -0.20, 0));
  const ExecutionResult r = driver().execute(req);
  EXPECT_EQ(r.outcome, ExecutionOutcome::Infeasible) << executionResultSummary(r);
  EXPECT_GT(r.start_penetration, 0.005);
  EXPECT_NE(r.reason.find("penetrates"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.disturbance.run);
}

TEST(MujocoDriver, MalformedRequestsNameTheProblem) {
  ExecutionRequest req = tubeGrasp();
  req.approach[1].joints.resize(3);
  try {
    driver().execute(req);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 1 has 3 joints"), std::string::npos) << e.what();
  }
  req.approach.clear();
  try {
    driver().execute(req);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no waypoint"), std::string::npos) << e.what();
  }
  req = tubeGrasp();
  req.object.reset();
  EXPECT_THROW(driver().execute(req), InputError);
}

TEST(MujocoDriver, ConcaveObjectsWithoutPiecesCompile) {
  // The shared procedural funnel and frying pan have no collision.obj: they become slabs.
  for (const char* name : {"funnel", "frying_pan"}) {
    ObjectModel o;
    o.mesh = readMesh(std::string(POEGRASP_SHARED_DIR) + "/data/objects/procedural/" + name + ".stl");
    PieceSource src;
    simulationPieces(o, {}, &src);
    EXPECT_EQ(src, PieceSource::SurfaceSlabs) << name;
    const HandDescription& h = dlrHand()->description();
    EXPECT_EQ(driver().mujocoLinkPoses(o, Pose(), Eigen::VectorXd::Zero(h.numJoints())).size(), h.links.size()) << name;
  }
}

// The plugin: a hand_driver component built from a config graph, refusing a bad parameter with
// its key path.
TEST(MujocoDriverPlugin, BuildsFromAConfigGraph) {
  PluginSearchPath sp;
  sp.dirs = {POEGRASP_PLUGIN_DIR};
  const PluginHost host(sp);
  const std::string yaml = "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params:\n      urdf: " +
                           defaultHandUrdfPath() + "\n  driver:\n    class: mujoco_driver\n    params:\n      hand: \"@hand\"\n";
  auto g = ComponentGraph::loadString(yaml, "inline.yaml", host);
  auto drv = g.instantiateAs<HandDriver>("driver");
  EXPECT_EQ(drv->kind(), ComponentKind::HandDriver);
  ExecutionRequest req = tubeGrasp(Vec3(0, -0.20, 0));
  EXPECT_EQ(drv->execute(req).outcome, ExecutionOutcome::Infeasible);
  try {
    ComponentGraph::loadString(yaml + "      cone: conical\n", "inline.yaml", host);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("components.driver.params.cone"), std::string::npos) << e.what();
  }
  // A wrist weld softer than two time steps allow is refused by name.
  try {
    ComponentGraph::loadString(yaml + "      wrist_timeconst: 0.001\n", "inline.yaml", host).instantiateAs<HandDriver>("driver");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("wrist_timeconst"), std::string::npos) << e.what();
  }
}

// Issue 6: each of the five shipped demonstrations (hands/dlr_hit2/demonstrations) lifts its own
// training object in physics when its recorded path is executed.
TEST(MujocoDriver, ShippedDemonstrationsLiftTheirObjects) {
  const std::filesystem::path dir = std::filesystem::path(POEGRASP_SOURCE_DIR) / "hands/dlr_hit2/demonstrations";
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    const Demonstration demo = loadDemonstration(e.path().string(), dlrHand()->description().numJoints());
    ExecutionRequest req;
    req.approach = demo.path;
    req.object = std::make_shared<const ObjectModel>(demonstrationObject(demo));
    req.object_pose = placeOnTable(req.object->mesh, demo.object_yaw).pose();
    req.options.disturbance = false;
    const ExecutionResult r = driver().execute(req);
    EXPECT_TRUE(r.success) << e.path().filename() << ": " << executionResultSummary(r);
    ++n;
  }
  EXPECT_EQ(n, 5);
}
