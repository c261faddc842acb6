// The hand configuration model (Eq. 14-16).
#include <gtest/gtest.h>

#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/configuration_model.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/learning/learner.hpp"

using namespace poegrasp;

namespace {
struct Fixture {
  std::shared_ptr<UrdfHand> hand = UrdfHand::fromFile(defaultHandUrdfPath());
  Eigen::VectorXd pre = Eigen::VectorXd::Constant(20, 0.1);
  Eigen::VectorXd grasp;
  Fixture() {
    grasp = pre;
    for (int f = 0; f < 5; ++f) {
      grasp[4 * f + 1] = 0.6;
      grasp[4 * f + 2] = grasp[4 * f + 3] = 0.5;
    }
    pre = hand->clampAndCouple(pre);
    grasp = hand->clampAndCouple(grasp);
  }
};
}  // namespace

TEST(ConfigurationModel, PeaksAtTheDemonstratedGrasp) {
  Fixture f;
  const ConfigurationModel c = learnConfigurationModel(*f.hand, f.pre, f.grasp, ConfigurationModelOptions{});
  EXPECT_EQ(c.kernels().size(), 1000u);
  const double at_grasp = c.logDensity(f.grasp);
  Rng rng(2);
  for (int i = 0; i < 50; ++i) {
    Eigen::VectorXd q = f.grasp;
    for (int j = 0; j < q.size(); ++j) q[j] += rng.normal(0.0, 0.05);
    EXPECT_LT(c.logDensity(f.hand->clampAndCouple(q)), at_grasp);
  }
  // Along the path (Eq. 14) the density falls away from the grasp (Eq. 16's weights).
  const double halfway = c.logDensity(0.5 * (f.pre + f.grasp));
  EXPECT_LT(halfway, at_grasp);
  EXPECT_GT(halfway, c.logDensity(f.pre + 0.5 * Eigen::VectorXd::Constant(20, 0.3)));
  // The heaviest kernel is the grasp itself (gamma = 0).
  std::size_t best = 0;
  for (std::size_t k = 1; k < c.weights().size(); ++k)
    if (c.weights()[k] > c.weights()[best]) best = k;
  EXPECT_LT((c.kernels()[best] - f.grasp).norm(), 0.02);
}

TEST(ConfigurationModel, ExtrapolatedKernelsRespectLimitsAndCoupling) {
  Fixture f;
  ConfigurationModelOptions o;
  o.beta = 3.0;  // far past the grasp: clamping must act
  const ConfigurationModel c = learnConfigurationModel(*f.hand, f.pre, f.grasp, o);
  const auto& joints = f.hand->description().joints;
  for (const auto& k : c.kernels()) {
    for (std::size_t j = 0; j < joints.size(); ++j) {
      EXPECT_GE(k[static_cast<Eigen::Index>(j)], joints[j].lower - 1e-12);
      EXPECT_LE(k[static_cast<Eigen::Index>(j)], joints[j].upper + 1e-12);
      if (joints[j].mimic_of >= 0) {
        EXPECT_DOUBLE_EQ(k[static_cast<Eigen::Index>(j)], k[joints[j].mimic_of]);
      }
    }
  }
}

TEST(ConfigurationModel, SamplesStayNearTheKernels) {
  Fixture f;
  const ConfigurationModel c = learnConfigurationModel(*f.hand, f.pre, f.grasp, ConfigurationModelOptions{});
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const Eigen::VectorXd q = c.sample(rng);
    double nearest = 1e9;
    for (const auto& k : c.kernels()) nearest = std::min(nearest, (q - k).norm());
    // sigma = pi/200 per joint in 20 dimensions: |noise| ~ sigma sqrt(20) = 0.07; 6 sigma-ish bound.
    EXPECT_LT(nearest, 0.2);
  }
}

TEST(ConfigurationModel, OriginalWeightOption) {
  Fixture f;
  ConfigurationModelOptions o;
  o.weight = ConfigurationModelOptions::Weight::Original;
  const ConfigurationModel c = learnConfigurationModel(*f.hand, f.pre, f.grasp, o);
  // exp(-|gamma|): the ends (gamma = +-1) weigh e^-1 of the middle.
  EXPECT_NEAR(c.weights().front() / c.weights()[500], std::exp(-1.0), 0.01);
}

TEST(ConfigurationModel, BadOptionsAndJointCountsAreErrors) {
  Fixture f;
  ConfigurationModelOptions o;
  o.num_kernels = 1;
  try {
    learnConfigurationModel(*f.hand, f.pre, f.grasp, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("num_kernels"), std::string::npos);
  }
  try {
    learnConfigurationModel(*f.hand, Eigen::VectorXd::Zero(3), f.grasp, ConfigurationModelOptions{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("20 entries"), std::string::npos);
  }
}

// The shipped demonstrations' configuration models (Eq. 14's line, clamped where a joint meets a
// limit) take the runs path of logDensity, which equals the reference along and off the path.
TEST(ConfigurationModel, ShippedModelsTakeTheRunsPathAndMatchTheReference) {
  Fixture f;
  Rng rng(4);
  for (const auto& path : shippedDemonstrationPaths()) {
    const Demonstration demo = loadDemonstration(path, 20);
    const ConfigurationModel c = learnConfigurationModel(*f.hand, f.hand->clampAndCouple(demo.pregrasp().joints),
                                                         f.hand->clampAndCouple(demo.grasp().joints), ConfigurationModelOptions{});
    EXPECT_GE(c.runCount(), 1u) << path;
    for (int i = 0; i < 200; ++i) {
      Eigen::VectorXd q = c.kernels()[rng.index(c.kernels().size())];
      const double spread = i < 100 ? 0.01 : 0.05;
      for (int j = 0; j < q.size(); ++j) q[j] += rng.normal(0.0, spread);
      q = f.hand->clampAndCouple(q);
      EXPECT_NEAR(c.logDensity(q), c.logDensityReference(q), 1e-7) << path;
    }
  }
}
