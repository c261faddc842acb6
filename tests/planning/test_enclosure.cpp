// The enclosure expert (experts/enclosure, not one of the paper's): its kinematic squeeze on the
// cloud, on the shipped demonstrations' own grasps (each lifts its object in physics,
// tests/driver) and on the same grasps moved off the object.
#include <gtest/gtest.h>

#include <map>
#include <memory>

#include "experts/enclosure/enclosure_expert.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"
#include "poegrasp/math/kernels.hpp"

using namespace poegrasp;

namespace {

// One demonstration's type learned alone, and a fresh 7-view scan of its object (seed 7; the
// training scan used seed 1).
struct Scene {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  Demonstration demo;
  PlanningScene scene;
  explicit Scene(const std::string& type) {
    demo = loadDemonstration(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/demonstrations/" + type + ".yaml", 20);
    auto model = std::make_shared<const ModelFile>(learnModel(*hand, {demo}, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 7;
    const ObjectModel object = demonstrationObject(demo);
    const FeatureCloud features = computeFeatures(scanMesh(object.mesh, demo.object_yaw, so, 7).cloud, FeatureOptions{}, 7);
    PlannerOptions po;
    po.query.num_kernels = 200;  // the query densities are not used here
    scene = Planner(hand, {}, {}, po).buildScene(model, features, 7);
  }
  Grasp taught(const Vec3& shift = Vec3::Zero()) const {
    Grasp g;
    g.type = 0;
    g.wrist = demo.grasp().wrist;
    g.wrist.p += shift;
    g.joints = hand->clampAndCouple(demo.grasp().joints);
    return g;
  }
  double cost(const experts::EnclosureExpertOptions& o, const Grasp& g, experts::EnclosureDetail* d = nullptr,
              const PlanningScene* other = nullptr) const {
    const experts::EnclosureExpert e(o);
    const auto prepared = e.prepare(other ? *other : scene);
    std::vector<Pose> poses;
    hand->forwardKinematics(g.wrist, g.joints, poses);
    double v = 1.0;
    prepared->evaluate(ExpertBatch{g.type, &g, 1, poses.data(), nullptr, 0}, &v);
    if (d) *d = experts::enclosureDetail(*prepared, g, poses.data());
    return -v / o.weight;
  }
};

// Learning and scanning take seconds: each type's scene is made once for all the tests.
const Scene& sceneOf(const std::string& type) {
  static std::map<std::string, std::unique_ptr<Scene>> cache;
  auto& s = cache[type];
  if (!s) s = std::make_unique<Scene>(type);
  return *s;
}

const std::vector<Vec3> kSideways{Vec3(0.03, 0, 0), Vec3(-0.03, 0, 0), Vec3(0, 0.03, 0), Vec3(0, -0.03, 0)};

}  // namespace

// Each demonstration's squeeze closes its contact links onto its own object: measured c = 0.125
// (power_tube: 14 of 16), 0.067 (power_box), 0.091 (handle), 0.2 (pinch: 4 of 5) and 0
// (pinch_with_support). The bound, a quarter of T left open, is what a grasp that lifts gets.
// Lifted 10 cm, nothing touches: c = 1, the worst.
TEST(Enclosure, DemonstrationsCloseOnTheirObjectsAndAGraspInTheAirDoesNot) {
  const experts::EnclosureExpertOptions o;
  for (const char* type : {"power_tube", "power_box", "handle", "pinch", "pinch_with_support"}) {
    const Scene& s = sceneOf(type);
    experts::EnclosureDetail d;
    const double c = s.cost(o, s.taught(), &d);
    std::printf("%s: c = %.3f (%d of %d contact links touch; %zu links in all)\n", type, c, d.wanted_touching, d.wanted,
                d.touching.size());
    EXPECT_LE(c, 0.25) << type;
    EXPECT_DOUBLE_EQ(c, 1.0 - static_cast<double>(d.wanted_touching) / d.wanted) << type;
    EXPECT_EQ(d.wanted, static_cast<int>(s.scene.model->types[0].contacts.size())) << type;
    EXPECT_DOUBLE_EQ(s.cost(o, s.taught(Vec3(0, 0, 0.10))), 1.0) << type;
  }
}

// Moved 3 cm sideways, the fingers close on one side of the tube or past it: the worst of the
// four shifts leaves at least a quarter more of T open (measured: 0.125 against 0.5).
TEST(Enclosure, AGraspBesideTheTubeClosesLess) {
  const experts::EnclosureExpertOptions o;
  const Scene& s = sceneOf("power_tube");
  const double taught = s.cost(o, s.taught());
  double worst = 0.0;
  for (const Vec3& d : kSideways) worst = std::max(worst, s.cost(o, s.taught(d)));
  std::printf("taught c = %.3f, worst of four 3 cm shifts %.3f\n", taught, worst);
  EXPECT_GE(worst, taught + 0.25);
}

// The sweep is what finds the links that close onto the surface: without it (squeeze_factor 0:
// the grasp pose only) fewer of the tube grasp's links touch.
TEST(Enclosure, TheSqueezeSweepFindsTheClosingLinks) {
  const Scene& s = sceneOf("power_tube");
  experts::EnclosureExpertOptions o;
  const double swept = s.cost(o, s.taught());
  o.squeeze_factor = 0.0;
  const double still = s.cost(o, s.taught());
  std::printf("c with the sweep %.3f, at the grasp pose only %.3f\n", swept, still);
  EXPECT_LT(swept, still);
}

// The nearest-point grid is built in slabs on the scene's threads: the same grid, so the same
// values, on 1 and 3 threads (the details compared link by link).
TEST(Enclosure, SameValuesWhateverTheThreadCount) {
  const Scene& s = sceneOf("power_tube");
  PlanningScene three = s.scene;
  three.threads = 3;
  const experts::EnclosureExpertOptions o;
  for (const Vec3& d : std::vector<Vec3>{Vec3::Zero(), kSideways[0], kSideways[1], kSideways[2], kSideways[3], Vec3(0, 0, 0.01)}) {
    experts::EnclosureDetail a, b;
    EXPECT_EQ(s.cost(o, s.taught(d), &a), s.cost(o, s.taught(d), &b, &three));
    EXPECT_EQ(a.touching, b.touching);
  }
}

// Selection stage: the collision term (W, at selection steps); annealing stage: Eq. 23 through
// the configuration term, which Eq. 26 leaves unscaled. Bad options are refused by name.
TEST(Enclosure, StageChoosesTheTermAndBadOptionsAreRefused) {
  experts::EnclosureExpertOptions o;
  EXPECT_EQ(experts::EnclosureExpert(o).term(), ExpertTerm::Collision);
  o.stage = experts::EnclosureExpertOptions::Stage::Annealing;
  EXPECT_EQ(experts::EnclosureExpert(o).term(), ExpertTerm::Configuration);
  auto bad = [](auto change, const char* name) {
    experts::EnclosureExpertOptions b;
    change(b);
    try {
      experts::EnclosureExpert e(b);
      ADD_FAILURE() << name << " accepted";
    } catch (const InputError& err) {
      EXPECT_NE(std::string(err.what()).find(name), std::string::npos) << err.what();
    }
  };
  bad([](auto& b) { b.weight = -1; }, "weight");
  bad([](auto& b) { b.sweep_steps = 0; }, "sweep_steps");
  bad([](auto& b) { b.contact_distance = 0.1; }, "contact_distance");
  bad([](auto& b) { b.search_radius = 0; }, "search_radius");
  bad([](auto& b) { b.cell = 0; }, "cell");
  bad([](auto& b) { b.squeeze_factor = 11; }, "squeeze_factor");
}

// required_links: where one of them touches, the value is the plain one; where none does, it
// loses required_weight more. The power tube's taught grasp touches with the thumb (Session 19's
// table in docs/results.md); lifted 10 cm it touches nothing. Unknown names are refused.
TEST(Enclosure, RequiredLinksCostTheirWeightOnlyWhereNoneTouches) {
  const Scene& s = sceneOf("power_tube");
  auto value = [&](const experts::EnclosureExpertOptions& o, const Grasp& g, experts::EnclosureDetail* d) {
    const auto prepared = experts::EnclosureExpert(o).prepare(s.scene);
    std::vector<Pose> poses;
    s.hand->forwardKinematics(g.wrist, g.joints, poses);
    double v = 1.0;
    prepared->evaluate(ExpertBatch{g.type, &g, 1, poses.data(), nullptr, 0}, &v);
    *d = experts::enclosureDetail(*prepared, g, poses.data());
    return v;
  };
  experts::EnclosureExpertOptions plain, thumb;
  thumb.required_links = {"thumb_proximal", "thumb_medial", "thumb_distal"};
  thumb.required_weight = 30.0;
  experts::EnclosureDetail d0, d1;
  for (const Vec3& shift : {Vec3(0, 0, 0), Vec3(0, 0, 0.10)}) {
    const double v0 = value(plain, s.taught(shift), &d0);
    const double v1 = value(thumb, s.taught(shift), &d1);
    EXPECT_TRUE(d0.required_touching);  // nothing is required
    const bool on = shift.z() == 0.0;
    EXPECT_EQ(d1.required_touching, on) << "shift " << shift.transpose();
    EXPECT_DOUBLE_EQ(v1, on ? v0 : v0 - 30.0) << "shift " << shift.transpose();
  }
  EXPECT_DOUBLE_EQ(value(thumb, s.taught(Vec3(0, 0, 0.10)), &d1), -plain.weight - 30.0);
  experts::EnclosureExpertOptions bad = thumb;
  bad.required_links = {"thumb_distal", "sixth_finger"};
  try {
    experts::EnclosureExpert(bad).prepare(s.scene);
    ADD_FAILURE() << "an unknown link was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'sixth_finger'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("required_links"), std::string::npos) << e.what();
  }
  bad = thumb;
  bad.required_weight = -1;
  EXPECT_THROW(experts::EnclosureExpert{bad}, InputError);
}

// The nearest-feature grid gives the answers of a scan of the whole cloud (evaluateReference),
// on every type's taught grasp moved about its object by up to 2 cm and 0.3 rad: the same
// values, with and without required links.
TEST(Enclosure, GridEqualsTheReferenceScan) {
  experts::EnclosureExpertOptions o;
  o.required_links = {"thumb_distal"};
  o.required_weight = 5.0;
  Rng rng(31);
  int open = 0, n = 0;
  for (const char* type : {"power_tube", "pinch", "handle"}) {
    const Scene& s = sceneOf(type);
    const auto prepared = experts::EnclosureExpert(o).prepare(s.scene);
    std::vector<Grasp> g(40);
    std::vector<Pose> poses, one;
    for (auto& x : g) {
      x = s.taught(Vec3(rng.normal(0, 0.01), rng.normal(0, 0.01), rng.normal(0, 0.01)));
      x.wrist.q = sampleVmf(rng, x.wrist.q, 1.0 / (0.3 * 0.3));
      s.hand->forwardKinematics(x.wrist, x.joints, one);
      poses.insert(poses.end(), one.begin(), one.end());
    }
    std::vector<double> fast(g.size()), ref(g.size());
    const ExpertBatch b{0, g.data(), g.size(), poses.data(), nullptr, 0};
    prepared->evaluate(b, fast.data());
    prepared->evaluateReference(b, ref.data());
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(fast[i], ref[i]) << type << " " << i;
      open += fast[i] < 0 && fast[i] > -o.weight - o.required_weight;
      ++n;
    }
  }
  EXPECT_GT(open, n / 4) << "too few grasps touch in part: the comparison tests little";
  // The lookups themselves, at points spread over the cloud's box grown by 2 cm: every answer is
  // the scan's (a value above can hide a different nearest point that is on the same side).
  const Scene& s = sceneOf("handle");
  const auto prepared = experts::EnclosureExpert(o).prepare(s.scene);
  Eigen::AlignedBox3d box;
  for (const auto& f : s.scene.features.features) box.extend(f.p);
  std::vector<Vec3> points(20000);
  for (auto& x : points)
    for (int a = 0; a < 3; ++a) x[a] = rng.uniform(box.min()[a] - 0.02, box.max()[a] + 0.02);
  std::size_t found = 0;
  EXPECT_EQ(experts::enclosureLookupMismatches(*prepared, points, &found), 0u);
  EXPECT_GT(found, points.size() / 10);
}
