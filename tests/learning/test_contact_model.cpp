// Contact models (Eq. 11-13): a fingertip resting on a plane, the marginal and conditional
// densities (Eq. 6-7) against the joint, links far from the object.
#include <gtest/gtest.h>

#include <cmath>

#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/contact_model.hpp"

using namespace poegrasp;

namespace {

// A planar patch z = 0, 2 mm grid, frames aligned with the world (normal +z), zero curvature.
FeatureCloud plane(double half = 0.06, double step = 0.002) {
  FeatureCloud f;
  for (double x = -half; x <= half + 1e-12; x += step)
    for (double y = -half; y <= half + 1e-12; y += step) {
      SurfaceFeature s;
      s.p = Vec3(x, y, 0.0);
      f.features.push_back(s);
    }
  return f;
}

struct RestingFinger {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  int link = hand->description().linkIndex("index_distal");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(20);
  Pose s;  // the distal link: frame aligned with the world, its pad 0.5 mm above the plane
  std::vector<Pose> poses;
  RestingFinger() {
    s = Pose(Vec3(0.0, 0.0, 0.0105), Quat::Identity());
    std::vector<Pose> at_identity;
    hand->forwardKinematics(Pose::identity(), q, at_identity);
    const Pose wrist = s * at_identity[static_cast<std::size_t>(link)].inverse();
    hand->forwardKinematics(wrist, q, poses);
  }
};

}  // namespace

TEST(ContactModel, FingertipOnAPlaneHasItsModeAtTheDemonstratedPose) {
  RestingFinger r;
  ASSERT_GE(r.link, 0);
  EXPECT_LT((r.poses[static_cast<std::size_t>(r.link)].p - r.s.p).norm(), 1e-12);
  const FeatureCloud f = plane();
  const auto model = learnContactModel(*r.hand, r.poses, r.link, f, ContactModelOptions{});
  ASSERT_TRUE(model.has_value());
  EXPECT_GE(model->kernels().size(), 50u);
  // Every planar feature sees the link 10.5 mm above it with the same orientation (Eq. 12), so
  // the density over u, at the demonstrated height and orientation, is the mode in z and angle.
  const Eigen::Vector2d r0(0, 0);
  const Pose u_demo(Vec3(0, 0, 0.0105), Quat::Identity());
  const double at_mode = model->logConditional(u_demo, r0);
  for (double dz : {-0.004, -0.002, 0.002, 0.004}) {
    Pose u = u_demo;
    u.p.z() += dz;
    EXPECT_LT(model->logConditional(u, r0), at_mode) << "dz " << dz;
  }
  // Every kernel has the demonstrated orientation, so turning u by an angle a lowers the log
  // density by the vMF term kappa (1 - cos(a / 2)) (0.25 at 0.1 rad, 1.0 at 0.2 rad, kappa 200).
  for (double angle : {0.1, 0.2}) {
    Pose u = u_demo;
    u.q = Quat(Eigen::AngleAxisd(angle, Vec3::UnitX()));
    const double expected_drop = 200.0 * (1.0 - std::cos(angle / 2.0));
    EXPECT_NEAR(at_mode - model->logConditional(u, r0), expected_drop, 1e-6) << "angle " << angle;
  }
  // The kernels' weights decrease with distance to the link (Eq. 11): the heaviest kernel's
  // feature lies under the link's footprint.
  const auto& k = model->kernels();
  std::size_t best = 0;
  for (std::size_t i = 1; i < k.size(); ++i)
    if (k[i].weight > k[best].weight) best = i;
  EXPECT_NEAR(k[best].u.p.z(), 0.0105, 1e-12);
  EXPECT_LT(std::abs(k[best].u.p.x()), 0.011);  // the link is +-10 mm wide
}

TEST(ContactModel, LinksFarFromTheObjectGetNoModel) {
  RestingFinger r;
  const FeatureCloud f = plane();
  const auto& d = r.hand->description();
  int models = 0;
  for (int l = 0; l < d.numLinks(); ++l) {
    const auto m = learnContactModel(*r.hand, r.poses, l, f, ContactModelOptions{});
    // The ground truth: the link's nearest feature, by brute force.
    double nearest = 1e9;
    if (d.links[static_cast<std::size_t>(l)].hasGeometry())
      for (const auto& s : f.features)
        nearest = std::min(nearest, distanceToLink(d.links[static_cast<std::size_t>(l)], r.poses[static_cast<std::size_t>(l)], s.p, nullptr));
    if (nearest > 0.01) {
      EXPECT_FALSE(m.has_value()) << d.links[static_cast<std::size_t>(l)].name;
    }
    if (m) ++models;
  }
  EXPECT_GE(models, 1);
  EXPECT_FALSE(learnContactModel(*r.hand, r.poses, d.linkIndex("thumb_distal"), f, ContactModelOptions{}).has_value());
}

TEST(ContactModel, TooFewFeaturesGiveNoModel) {
  RestingFinger r;
  FeatureCloud f = plane();
  ContactModelOptions o;
  o.min_features = 100000;
  EXPECT_FALSE(learnContactModel(*r.hand, r.poses, r.link, f, o).has_value());
}

// Eq. 6-7: integrating the joint density over poses gives the marginal, and the conditional
// integrates to one. Monte Carlo over a box of positions and uniform rotations, on a small model
// with broad kernels so that uniform sampling sees them.
TEST(ContactModel, MarginalAndConditionalAgreeWithTheJoint) {
  std::vector<ContactKernel> kernels;
  Rng rng(3);
  for (int i = 0; i < 3; ++i) {
    ContactKernel k;
    k.u = Pose(Vec3(0.01 * i, 0.0, 0.005 * i), rng.uniformRotation());
    k.r = Eigen::Vector2d(10.0 * i, -5.0 * i);
    k.weight = 1.0 + i;
    kernels.push_back(k);
  }
  KernelBandwidth bw;
  bw.sigma_p = 0.01;
  bw.kappa_q = 2.0;
  bw.sigma_r = Eigen::Vector2d(8.0, 8.0);
  const ContactModel m(0, "test", kernels, bw);
  EXPECT_NEAR(m.weightSum(), 6.0, 1e-12);
  // Importance sampling: positions from the kernels' Gaussians widened 1.5x (heavier tails than
  // the target, so the ratio is bounded), rotations uniform on S^3 (area 2 pi^2).
  auto proposalLog = [&](const Vec3& p) {
    double s = 0.0;
    for (const auto& k : kernels) s += std::exp(logGaussianIso((p - k.u.p).squaredNorm(), 1.5 * bw.sigma_p, 3)) / 3.0;
    return std::log(s) - std::log(2.0 * M_PI * M_PI);
  };
  for (const Eigen::Vector2d r : {Eigen::Vector2d(0, 0), Eigen::Vector2d(12, -4)}) {
    const int n = 200000;
    double joint = 0.0, cond = 0.0;
    Rng mc(7);
    for (int i = 0; i < n; ++i) {
      const auto& k = kernels[mc.index(3)];
      const Pose u(sampleGaussian3(mc, k.u.p, 1.5 * bw.sigma_p), mc.uniformRotation());
      const double g = proposalLog(u.p);
      joint += std::exp(m.logDensity(u, r) - g);
      cond += std::exp(m.logConditional(u, r) - g);
    }
    const double marginal = std::exp(m.logMarginal(r));
    // The importance weights are bounded (<= 1.5^3 e^{kappa} / normaliser ratio): relative
    // standard error well below 1 % at this n; 3 % bounds.
    EXPECT_NEAR(joint / n / marginal, 1.0, 0.03) << r.transpose();
    EXPECT_NEAR(cond / n, 1.0, 0.03) << r.transpose();
  }
  // The marginal itself integrates to one over r (grid, 0.25 1/m cells).
  double total = 0.0;
  for (double a = -60; a < 80; a += 0.25)
    for (double b = -70; b < 50; b += 0.25) total += std::exp(m.logMarginal(Eigen::Vector2d(a + 0.125, b + 0.125))) * 0.0625;
  EXPECT_NEAR(total, 1.0, 1e-3);
}

TEST(ContactModel, ConditionalSamplesFollowTheCurvatureWeights) {
  // Two kernels with distinct curvatures: sampling at r = the first one's draws from it.
  std::vector<ContactKernel> k(2);
  k[0].u = Pose(Vec3(0, 0, 0.01), Quat::Identity());
  k[0].r = Eigen::Vector2d(0, 0);
  k[0].weight = 1;
  k[1].u = Pose(Vec3(0, 0, 0.05), Quat::Identity());
  k[1].r = Eigen::Vector2d(100, 100);
  k[1].weight = 1;
  KernelBandwidth bw;
  bw.sigma_r = Eigen::Vector2d(5, 5);
  const ContactModel m(0, "t", k, bw);
  Rng rng(1);
  int near_first = 0;
  for (int i = 0; i < 1000; ++i) {
    Pose u;
    ASSERT_TRUE(m.sampleConditional(Eigen::Vector2d(0, 0), rng, u));
    if (std::abs(u.p.z() - 0.01) < 0.02) ++near_first;
  }
  EXPECT_EQ(near_first, 1000);  // the other kernel's weight is e^-400 relative
  // A curvature matching no kernel has a marginal that underflows: Alg. 1 gives it no weight.
  EXPECT_EQ(std::exp(m.logMarginal(Eigen::Vector2d(1e6, 1e6))), 0.0);
}

TEST(ContactModel, OptionsAreValidated) {
  ContactModelOptions o;
  o.cutoff = -1;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cutoff"), std::string::npos);
  }
}
