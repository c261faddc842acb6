// The object model density of Eq. 9 and its marginal (Eq. 6) and conditional (Eq. 7).
#include "poegrasp/features/object_density.hpp"
#include "test_util.hpp"

namespace poegrasp {
namespace {

FeatureCloud smallCloud() {
  FeatureCloud f;
  Rng rng(21, 0);
  for (int i = 0; i < 12; ++i) {
    SurfaceFeature s;
    s.p = Vec3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(0, 0.1));
    s.q = rng.uniformRotation();
    s.r = Eigen::Vector2d(rng.uniform(0, 40), rng.uniform(-10, 10));
    if (s.r[1] > s.r[0]) std::swap(s.r[0], s.r[1]);
    f.features.push_back(s);
  }
  return f;
}

KernelBandwidth bandwidth() {
  KernelBandwidth bw;
  bw.sigma_p = 0.01;
  bw.kappa_q = 50;
  bw.sigma_r = Eigen::Vector2d(5, 5);
  return bw;
}

TEST(ObjectDensity, ConditionalTimesMarginalIsTheJoint) {
  const ObjectDensity o(smallCloud(), bandwidth());
  Rng rng(1, 0);
  for (int t = 0; t < 20; ++t) {
    const auto s = o.sample(rng);
    EXPECT_NEAR(o.logConditional(s.v, s.r) + o.logMarginal(s.r), o.logDensity(s.v, s.r), 1e-10);
  }
}

TEST(ObjectDensity, MarginalIsTheJointIntegratedOverPoses) {
  // Eq. 6 by Monte Carlo: with (p, q) drawn from g = (1/K) sum_j N_3(p | p_j) Theta(q | q_j)
  // (a kernel uniformly, a Gaussian position, a vMF orientation with a random sign: the antipodal
  // pair Theta of Eq. 5 on S^3), O(r) = E_g[O(p, q, r) / g(p, q)]. The ratio is a convex
  // combination of the N_2(r | r_j), so 20000 draws give well under 1 % standard error.
  const FeatureCloud fc = smallCloud();
  const KernelBandwidth bw = bandwidth();
  const ObjectDensity o(fc, bw);
  FeatureCloud zero_r = fc;  // the same kernels without the curvature factor give log g + log N2(0|0)
  for (auto& s : zero_r.features) s.r.setZero();
  const ObjectDensity g(zero_r, bw);
  const double log_n2_0 = logGaussianDiag2(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), bw.sigma_r);
  for (const Eigen::Vector2d r : {Eigen::Vector2d(20, 0), Eigen::Vector2d(5, -3), Eigen::Vector2d(35, 8)}) {
    Rng rng(2, 0);
    const int n = 20000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const auto& k = fc.features[rng.index(fc.size())];
      Pose v(sampleGaussian3(rng, k.p, bw.sigma_p), sampleVmf(rng, k.q, bw.kappa_q));
      if (rng.uniform() < 0.5) v.q.coeffs() = -v.q.coeffs();
      const double log_g = g.logDensity(v, Eigen::Vector2d::Zero()) - log_n2_0;
      sum += std::exp(o.logDensity(v, r) - log_g);
    }
    const double mc = sum / n, exact = std::exp(o.logMarginal(r));
    EXPECT_NEAR(mc / exact, 1.0, 0.03) << "r = " << r.transpose();
  }
}

TEST(ObjectDensity, SamplingFollowsTheKernels) {
  const FeatureCloud fc = smallCloud();
  const ObjectDensity o(fc, bandwidth());
  Rng rng(3, 0);
  Eigen::Vector2d mean_r = Eigen::Vector2d::Zero(), mean_k = Eigen::Vector2d::Zero();
  for (const auto& s : fc.features) mean_k += s.r / static_cast<double>(fc.size());
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto s = o.sample(rng);
    mean_r += s.r / n;
    EXPECT_LT((s.v.p - fc.features[s.kernel].p).norm(), 6 * bandwidth().sigma_p);
  }
  // Std error of the mean: sqrt(var(r_j) + 25) / sqrt(n) < 0.15 1/m.
  EXPECT_LT((mean_r - mean_k).norm(), 0.6);
  // Conditioning on one kernel's curvature far from the others picks (mostly) that kernel.
  FeatureCloud two;
  two.features = {fc.features[0], fc.features[1]};
  two.features[0].r = Eigen::Vector2d(40, 0);
  two.features[1].r = Eigen::Vector2d(0, -20);
  const ObjectDensity o2(two, bandwidth());
  int hits = 0;
  for (int i = 0; i < 1000; ++i) hits += o2.sampleConditional(Eigen::Vector2d(40, 0), rng).kernel == 0;
  EXPECT_GT(hits, 990);
  const auto w = o2.conditionalWeights(Eigen::Vector2d(20, -10));
  EXPECT_NEAR(w[0] + w[1], 1.0, 1e-12);
  EXPECT_NEAR(w[0], 0.5, 1e-9) << "equidistant in curvature: equal weights";
}

TEST(ObjectDensity, EmptyCloudOrBadBandwidthIsAnInputError) {
  test::expectInputError([] { ObjectDensity(FeatureCloud{}, KernelBandwidth{}); }, {"ObjectDensity", "empty"});
  KernelBandwidth bw;
  bw.sigma_p = 0;
  test::expectInputError([&] { ObjectDensity(smallCloud(), bw); }, {"bandwidth"});
}

}  // namespace
}  // namespace poegrasp
