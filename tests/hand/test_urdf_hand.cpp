// UrdfHand on the DLR-HIT II and on the gripper: FK against numbers derived by hand from
// docs/dlr-hit2.md (never from our FK), coupling, batch, wrist composition.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"

using namespace poegrasp;

namespace {

std::shared_ptr<UrdfHand> dlr() {
  static auto h = UrdfHand::fromFile(defaultHandUrdfPath());
  return h;
}

// Tolerance for positions derived from the doc: the doc's matrices are rounded to 6 digits and
// the URDF holds the nearest rotation (max entry error 3.2e-7), times a lever of at most 0.105 m,
// gives < 4e-8 m; 1e-6 m leaves room for the 8-10 digit rounding of the URDF numbers.
constexpr double kDocTol = 1e-6;

Vec3 tip(const UrdfHand& h, const Eigen::VectorXd& q, const std::string& name, const Pose& wrist = Pose()) {
  std::vector<Pose> poses;
  h.forwardKinematics(wrist, q, poses);
  const int f = h.description().frameIndex(name);
  EXPECT_GE(f, 0) << name;
  return h.framePose(poses, f).p;
}

void expectNear(const Vec3& a, const Vec3& b, double tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": got " << a.transpose() << ", expected " << b.transpose();
}

}  // namespace

TEST(DlrHit2, Structure) {
  const auto& d = dlr()->description();
  EXPECT_EQ(d.name, "dlr_hit2");
  ASSERT_EQ(d.numJoints(), 20);
  const char* fingers[] = {"thumb", "index", "middle", "ring", "little"};
  const char* roles[] = {"abduction", "proximal", "medial", "distal"};
  for (int f = 0; f < 5; ++f)
    for (int r = 0; r < 4; ++r) EXPECT_EQ(d.joints[4 * f + r].name, std::string(fingers[f]) + "_" + roles[r]);
  // palm + 5 x (base, abd_link, proximal, medial, distal); the tips are frames.
  EXPECT_EQ(d.numLinks(), 26);
  ASSERT_EQ(d.frames.size(), 5u);
  for (int f = 0; f < 5; ++f) EXPECT_EQ(d.frames[f].name, std::string(fingers[f]) + "_tip");
  EXPECT_EQ(d.links[0].name, "palm");
  EXPECT_EQ(d.links[0].collision.size(), 2u);  // frustum + thumb wedge
  for (int i = 0; i < d.numLinks(); ++i) {
    if (d.links[i].parent_link >= 0) EXPECT_LT(d.links[i].parent_link, i) << "topological order";
  }
  int contact = 0;
  for (const auto& l : d.links) contact += l.contact;
  EXPECT_EQ(contact, 16);  // palm + 3 phalanges x 5
  // Limits and couplings from the doc.
  for (int f = 0; f < 5; ++f) {
    const auto& abd = d.joints[4 * f];
    EXPECT_DOUBLE_EQ(abd.lower, -0.2617993878);
    EXPECT_DOUBLE_EQ(abd.upper, 0.2617993878);
    EXPECT_DOUBLE_EQ(d.joints[4 * f + 1].upper, 1.4835298642);
    EXPECT_DOUBLE_EQ(d.joints[4 * f + 2].upper, 1.1344640138);
    EXPECT_EQ(d.joints[4 * f + 3].mimic_of, 4 * f + 2);
    EXPECT_DOUBLE_EQ(d.joints[4 * f + 3].multiplier, 1.0);
    EXPECT_NEAR(d.joints[4 * f + 1].velocity_limit, 2 * M_PI, 1e-9);
  }
}

TEST(DlrHit2, FingerBaseRotationsEqualTheDoc) {
  // docs/dlr-hit2.md, "Finger base poses in the hand (wrist) frame".
  const std::vector<std::pair<std::string, Mat3>> doc = [] {
    Mat3 t, i, m, r, l;
    t << -0.429051, 0.571047, 0.699872, 0.187173, 0.8142, -0.549586, -0.883675, -0.104803, -0.456218;
    i << 0, 0.087156, -0.996195, 0, 0.996195, 0.087156, 1, 0, 0;
    m << 0, 0, -1, 0, 1, 0, 1, 0, 0;
    r << 0, -0.087156, -0.996195, 0, 0.996195, -0.087156, 1, 0, 0;
    l << 0, -0.173648, -0.984808, 0, 0.984808, -0.173648, 1, 0, 0;
    return std::vector<std::pair<std::string, Mat3>>{{"thumb", t}, {"index", i}, {"middle", m}, {"ring", r}, {"little", l}};
  }();
  const Vec3 pos[] = {{0.06256906, 0.08004465, -0.04454455}, {-0.00252988, 0.10874355, -0.03680013},
                      {-0.0037, 0.11904355, -0.01}, {-0.00252988, 0.11404355, 0.01680014},
                      {0.00097157, 0.09504354, 0.04339631}};
  std::vector<Pose> poses;
  dlr()->forwardKinematics(Pose(), Eigen::VectorXd::Zero(20), poses);
  for (size_t f = 0; f < doc.size(); ++f) {
    const int li = dlr()->description().linkIndex(doc[f].first + "_base");
    ASSERT_GE(li, 0);
    EXPECT_LT((poses[li].rotation() - doc[f].second).cwiseAbs().maxCoeff(), 1e-6) << doc[f].first;
    EXPECT_LT((poses[li].p - pos[f]).norm(), 1e-12) << doc[f].first;
  }
}

TEST(DlrHit2, FingertipsAtZeroPose) {
  // At q = 0 every finger is straight: the tip is (0, 0.055 + 0.025 + 0.025, -0.007) = (0, 0.105,
  // -0.007) in the finger base frame, so in the hand frame tip = p + 0.105 R(:,2) - 0.007 R(:,3)
  // with the doc's p and R (columns 2 and 3 of R are the finger's y and z axes). E.g. middle:
  // (-0.0037, 0.11904355, -0.01) + 0.105 (0, 1, 0) - 0.007 (-1, 0, 0) = (0.0033, 0.22404355, -0.01),
  // the doc's own check value. Thumb: x = 0.06256906 + 0.105 * 0.571047 - 0.007 * 0.699872, etc.
  const std::pair<const char*, Vec3> expected[] = {
      {"thumb_tip", {0.117629891, 0.169382752, -0.052355339}},
      {"index_tip", {0.013594865, 0.212733933, -0.03680013}},
      {"middle_tip", {0.0033, 0.22404355, -0.01}},
      {"ring_tip", {-0.004707895, 0.219254117, 0.01680014}},
      {"little_tip", {-0.010367814, 0.199663916, 0.04339631}},
  };
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
  for (const auto& [name, x] : expected) expectNear(tip(*dlr(), q, name), x, kDocTol, name);
}

TEST(DlrHit2, FingertipsAtBentPoses) {
  const auto& d = dlr()->description();
  {
    // Index proximal at 90 deg (beyond its 85 deg limit: FK uses q as given). A rotation of
    // 90 deg about -x maps the finger's y to -z and z to +y, so the tip (0, 0.105, -0.007) of the
    // proximal frame is (0, -0.007, -0.105) in the base frame: tip = p - 0.007 R(:,2) - 0.105 R(:,3)
    // = (-0.00252988 - 0.007 * 0.087156 + 0.105 * 0.996195, 0.10874355 - 0.007 * 0.996195
    //    - 0.105 * 0.087156, -0.03680013) = (0.101460503, 0.092618805, -0.03680013):
    // the finger curls towards +x, the side the palm faces.
    Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
    q[d.jointIndex("index_proximal")] = M_PI / 2;
    expectNear(tip(*dlr(), q, "index_tip"), Vec3(0.101460503, 0.092618805, -0.03680013), kDocTol, "index proximal 90");
    // The other tips do not move.
    expectNear(tip(*dlr(), q, "middle_tip"), Vec3(0.0033, 0.22404355, -0.01), kDocTol, "middle unchanged");
  }
  {
    // Middle medial = distal = 90 deg. Base frame: the distal joint sits at (0, 0.055, 0) +
    // Rx(-90)(0, 0.025, 0) = (0, 0.055, -0.025); the distal frame is turned by 180 deg about x, so
    // the tip offset (0, 0.025, -0.007) becomes (0, -0.025, 0.007): tip_f = (0, 0.030, -0.018).
    // Middle R maps (x, y, z)_f to (-z, y, x): tip = (-0.0037 + 0.018, 0.11904355 + 0.030, -0.01).
    Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
    q[d.jointIndex("middle_medial")] = M_PI / 2;
    q[d.jointIndex("middle_distal")] = M_PI / 2;
    expectNear(tip(*dlr(), q, "middle_tip"), Vec3(0.0143, 0.14904355, -0.01), kDocTol, "middle medial 90");
  }
  {
    // Middle abduction at +15 deg about the base z: tip_f = (-0.105 sin15, 0.105 cos15, -0.007),
    // in the hand (-z, y, x)_f + p = (0.0033, 0.11904355 + 0.105 cos15, -0.01 - 0.105 sin15).
    Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
    q[d.jointIndex("middle_abduction")] = 0.2617993878;
    expectNear(tip(*dlr(), q, "middle_tip"), Vec3(0.0033, 0.22046576173, -0.037175999725), kDocTol, "middle abd 15");
  }
}

TEST(DlrHit2, CouplingHoldsAfterAnyClamp) {
  const auto& d = dlr()->description();
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::VectorXd q(20);
    for (int i = 0; i < 20; ++i) q[i] = u(gen);
    const Eigen::VectorXd c = dlr()->clampAndCouple(q);
    for (int i = 0; i < 20; ++i) {
      EXPECT_GE(c[i], d.joints[i].lower);
      EXPECT_LE(c[i], d.joints[i].upper);
    }
    for (int f = 0; f < 5; ++f) EXPECT_EQ(c[4 * f + 3], c[4 * f + 2]) << "distal = medial";
    EXPECT_EQ(dlr()->clampAndCouple(c), c) << "idempotent";
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
  q[1] = std::nan("");
  try {
    dlr()->clampAndCouple(q);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'thumb_proximal' value is not finite"), std::string::npos) << e.what();
  }
}

TEST(DlrHit2, BatchEqualsOneByOneExactly) {
  const int n = 17;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Pose> wrists;
  Eigen::MatrixXd joints(20, n);
  for (int c = 0; c < n; ++c) {
    wrists.emplace_back(Vec3(u(gen), u(gen), u(gen)), Quat(u(gen), u(gen), u(gen), u(gen)).normalized());
    for (int i = 0; i < 20; ++i) joints(i, c) = u(gen);
  }
  std::vector<Pose> batch, one;
  dlr()->forwardKinematicsBatch(wrists, joints, batch);
  ASSERT_EQ(batch.size(), static_cast<size_t>(n * 26));
  for (int c = 0; c < n; ++c) {
    dlr()->forwardKinematics(wrists[c], joints.col(c), one);
    for (int l = 0; l < 26; ++l) {
      EXPECT_EQ(batch[c * 26 + l].p, one[l].p);
      EXPECT_EQ(batch[c * 26 + l].q.coeffs(), one[l].q.coeffs());
    }
  }
  // The interface's default batch (a loop over forwardKinematics) agrees too.
  std::vector<Pose> generic;
  dlr()->Hand::forwardKinematicsBatch(wrists, joints, generic);
  for (size_t k = 0; k < batch.size(); ++k) EXPECT_EQ(generic[k].p, batch[k].p);
}

TEST(DlrHit2, WristPoseComposes) {
  const Pose wrist(Vec3(0.3, -0.2, 0.5), Quat(Eigen::AngleAxisd(1.1, Vec3(1, 2, 3).normalized())));
  Eigen::VectorXd q = dlr()->clampAndCouple(Eigen::VectorXd::Constant(20, 0.4));
  std::vector<Pose> at_id, at_w;
  dlr()->forwardKinematics(Pose(), q, at_id);
  dlr()->forwardKinematics(wrist, q, at_w);
  for (size_t l = 0; l < at_id.size(); ++l) {
    const Pose e = wrist * at_id[l];
    EXPECT_LT((at_w[l].p - e.p).norm(), 1e-12);
    EXPECT_LT((at_w[l].rotation() - e.rotation()).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_EQ(at_w[0].p, wrist.p);  // the root link is the wrist frame
}

TEST(DlrHit2, WrongJointCountIsAnInputError) {
  std::vector<Pose> poses;
  try {
    dlr()->forwardKinematics(Pose(), Eigen::VectorXd::Zero(15), poses);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has 20 joints, got a vector of 15"), std::string::npos) << e.what();
  }
}

TEST(DlrHit2, LoadsThroughHandYaml) {
  auto h = loadUrdfHand(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/hand.yaml");
  EXPECT_EQ(h->description().numJoints(), 20);
  EXPECT_EQ(h->description().frames.size(), 5u);
}

TEST(Gripper, LoadsAndFkMatchesHandComputedValues) {
  auto h = loadUrdfHand(std::string(POEGRASP_SOURCE_DIR) + "/hands/gripper/hand.yaml");
  const auto& d = h->description();
  EXPECT_EQ(d.name, "gripper");
  ASSERT_EQ(d.numJoints(), 2);
  EXPECT_EQ(d.joints[0].name, "left_slide");
  EXPECT_EQ(d.joints[1].name, "right_slide");
  EXPECT_EQ(d.joints[1].mimic_of, 0);
  ASSERT_EQ(d.numLinks(), 3);
  EXPECT_EQ(d.links[0].collision.size(), 2u);  // <box> + <cylinder>
  ASSERT_EQ(d.frames.size(), 2u);

  // Opening 0.03 (clamped input: 0.03 and a right_slide value that the mimic overrides).
  const Eigen::VectorXd q = h->clampAndCouple(Eigen::Vector2d(0.03, -1.0));
  EXPECT_EQ(q[1], 0.03);
  std::vector<Pose> poses;
  h->forwardKinematics(Pose(), q, poses);
  // Left: origin (0.01, 0.04, 0) plus 0.03 along +x. Right: origin (-0.01, 0.04, 0) turned by pi
  // about y, so its +x axis is the palm's -x: (-0.01 - 0.03, 0.04, 0), rotation diag(-1, 1, -1).
  expectNear(poses[d.linkIndex("left_finger")].p, Vec3(0.04, 0.04, 0), 1e-12, "left finger");
  expectNear(poses[d.linkIndex("right_finger")].p, Vec3(-0.04, 0.04, 0), 1e-10, "right finger");
  EXPECT_LT((poses[d.linkIndex("right_finger")].rotation() - Vec3(-1, 1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-10);
  // Tips 0.05 further along each finger's y (= the palm's y for both).
  expectNear(h->framePose(poses, d.frameIndex("left_tip")).p, Vec3(0.04, 0.09, 0), 1e-12, "left tip");
  expectNear(h->framePose(poses, d.frameIndex("right_tip")).p, Vec3(-0.04, 0.09, 0), 1e-10, "right tip");

  EXPECT_EQ(h->clampAndCouple(Eigen::Vector2d(5, 5)), Eigen::Vector2d(0.04, 0.04));

  // The palm box is 0.1 x 0.04 x 0.03 centred at (0, 0.02, 0): (0, 0.01, 0) is 0.01 deep (y = 0
  // face); the flange cylinder (y in [-0.02, 0]) is 0.01 away, so the union's min is -0.01.
  std::vector<double> sd;
  signedDistances(d.links[0].collision, poses[0], {Vec3(0, 0.01, 0)}, sd);
  EXPECT_NEAR(sd[0], -0.01, 1e-12);
  // A point 0.005 below the flange's bottom cap: inscribed 24-gon, but on the axis it is exact.
  signedDistances(d.links[0].collision, poses[0], {Vec3(0, -0.025, 0)}, sd);
  EXPECT_NEAR(sd[0], 0.005, 1e-12);
}

TEST(Gripper, CustomJointOrder) {
  UrdfHandOptions o;
  o.joint_order = {"right_slide", "left_slide"};
  auto h = UrdfHand::fromFile(std::string(POEGRASP_SOURCE_DIR) + "/hands/gripper/gripper.urdf", o);
  EXPECT_EQ(h->description().joints[0].name, "right_slide");
  EXPECT_EQ(h->description().joints[0].mimic_of, 1);
  EXPECT_EQ(h->clampAndCouple(Eigen::Vector2d(0.0, 0.02)), Eigen::Vector2d(0.02, 0.02));
}
