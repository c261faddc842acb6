// Every fast path of the hot loop against its brute-force reference (issue 7), and the
// objective's independence of the thread count. Tolerances are the documented ones
// (docs/performance.md): the query density index applies exactly the reference's cut-off, so it
// differs only by summation order (1e-12 relative here, 1e-6 promised); the configuration model
// prunes at most K_C e^-25 of the density (absolute log difference below 1e-7).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "experts/collision/collision_expert.hpp"
#include "experts/configuration/configuration_expert.hpp"
#include "experts/contact/contact_expert.hpp"
#include "optimisers/simulated_annealing/simulated_annealing.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/approach.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/inference/query_density.hpp"
#include "poegrasp/learning/configuration_model.hpp"
#include "poegrasp/learning/contact_model.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/objects/object_model.hpp"

using namespace poegrasp;

namespace {

Quat neg(const Quat& q) { return Quat(-q.w(), -q.x(), -q.y(), -q.z()); }

QueryDensity randomDensity(int n, double sigma_p, double kappa, std::uint64_t seed, double cutoff = 25.0) {
  Rng rng(seed);
  std::vector<Pose> poses;
  std::vector<double> w;
  for (int i = 0; i < n; ++i) {
    // An object-sized shell (radius 5 cm), random orientations and weights.
    poses.emplace_back(0.05 * rng.unitVector() + Vec3(0.001 * rng.normal(), 0, 0), rng.uniformRotation());
    w.push_back(0.1 + rng.uniform());
  }
  return QueryDensity(0, poses, w, sigma_p, kappa, cutoff);
}

// Poses anywhere around the shell (even i) or near a kernel (odd i).
Pose testPose(const QueryDensity& d, Rng& rng, int i) {
  if (i % 2 == 0) return Pose(0.07 * rng.unitVector() * rng.uniform(), rng.uniformRotation());
  const Pose& k = d.kernels()[rng.index(d.size())];
  return Pose(sampleGaussian3(rng, k.p, d.sigmaP()), sampleVmf(rng, k.q, d.kappa()));
}

void expectClose(double fast, double ref, double rel) {
  EXPECT_NEAR(fast, ref, rel * std::max(1.0, std::abs(ref))) << "fast " << fast << " reference " << ref;
}

}  // namespace

TEST(QueryDensityFast, MatchesBruteForceOnRandomAndNearKernelPoses) {
  for (double sigma : {0.002, 0.005, 0.008, 0.02}) {
    const QueryDensity d = randomDensity(3000, sigma, 200.0, 7);
    Rng rng(11);
    for (int i = 0; i < 400; ++i) {
      Pose s;
      if (i % 2 == 0) {
        s = Pose(0.07 * rng.unitVector() * rng.uniform(), rng.uniformRotation());  // anywhere
      } else {
        const Pose& k = d.kernels()[rng.index(d.size())];  // near a kernel
        s = Pose(sampleGaussian3(rng, k.p, sigma), sampleVmf(rng, k.q, 200.0));
      }
      const double ref = d.logDensityReference(s);
      expectClose(d.logDensity(s), ref, 1e-12);
      // q and -q are the same rotation: identical value (sign-invariant embedding).
      const Pose t(s.p, neg(s.q));
      expectClose(d.logDensity(t), ref, 1e-12);
      expectClose(d.logDensityReference(t), ref, 1e-12);
      EXPECT_GE(d.logDensity(s), d.floorLog());
    }
  }
}

// The default cut-off (e^-12) and the original's (e^-25), with orientations concentrated as on a
// real object (kappa 200 kernels around a few directions) as well as uniform: the tree's
// orientation cones must never drop a kernel the reference keeps.
TEST(QueryDensityFast, MatchesBruteForceAtBothCutoffsAndClusteredOrientations) {
  for (double cutoff : {12.0, 25.0}) {
    Rng rng(13);
    std::vector<Pose> poses;
    std::vector<double> w;
    const Quat axes[3] = {Quat::Identity(), rng.uniformRotation(), rng.uniformRotation()};
    for (int i = 0; i < 4000; ++i)
      poses.emplace_back(0.05 * rng.unitVector(), sampleVmf(rng, axes[i % 3], i % 2 ? 200.0 : 50.0)),
          w.push_back(0.1 + rng.uniform());
    const QueryDensity d(0, poses, w, 0.006, 200.0, cutoff);
    for (int i = 0; i < 600; ++i) {
      const Pose s = testPose(d, rng, i);
      expectClose(d.logDensity(s), d.logDensityReference(s), 1e-12);
    }
  }
}

// Neighbour lists (QueryDensity::Neighbourhood): around random anchors (anywhere, and near
// kernels), at poses moved within the list's radius, the list's value is the tree search's bit
// for bit, and making a list returns the value at its anchor bit for bit. A kernel within the
// cut-off missing from a list would change the sum by >= 1e-9 relative (its term is >= e^-12 w_j,
// weights within a factor 11 of each other), far above the last bit. Poses reach the radius's
// edge (a move bisected to d2 = (1 - 1e-9) R^2 from the anchor), where the list's margin is spent:
// a list made for a radius 10 % smaller fails it.
TEST(QueryDensityFast, NeighbourhoodEqualsTheSearchBitForBit) {
  Rng rng(29);
  std::size_t covered = 0, uncovered = 0, edge = 0;
  for (const double sigma : {0.004, 0.008}) {
    const QueryDensity d = randomDensity(5000, sigma, 200.0, 17, 12.0);
    const double a = 1.0 / (2.0 * sigma * sigma);
    auto dist = [&](const Pose& x, const Pose& y) {
      return a * (x.p - y.p).squaredNorm() + d.kappa() * (1.0 - std::min(1.0, std::abs(x.q.dot(y.q))));
    };
    QueryDensity::Neighbourhood hood;
    for (int i = 0; i < 200; ++i) {
      const Pose anchor = testPose(d, rng, i);
      const double reach = (i % 4) * 0.01, turn = (i % 3) * 0.15;
      ASSERT_EQ(d.neighbourhood(anchor, reach, turn, hood), d.logDensity(anchor)) << i;
      ASSERT_TRUE(d.covers(hood, anchor));
      EXPECT_TRUE(std::is_sorted(hood.kernels.begin(), hood.kernels.end()));
      for (int k = 0; k < 10; ++k) {
        // A move of random direction as far as the margins, then shortened (position and
        // rotation together) to a distance d2 from the anchor of (1 - 1e-9) R^2 (k = 0), a
        // random fraction of R^2, or of 2 R^2 (k = 9: some poses outside).
        const Vec3 dp = (reach + 0.002) * rng.unitVector();
        const Quat q1 = (anchor.q * Quat(Eigen::AngleAxisd(turn + 0.05, rng.unitVector()))).normalized();
        auto at = [&](double t) { return Pose(anchor.p + t * dp, anchor.q.slerp(t, q1).normalized()); };
        const double want = hood.radius2 * (k == 0 ? 1.0 - 1e-9 : k == 9 ? 2.0 * rng.uniform() : rng.uniform());
        double lo = 0.0, hi = 1.0;
        for (int it = 0; it < 60; ++it) (dist(at(0.5 * (lo + hi)), anchor) > want ? hi : lo) = 0.5 * (lo + hi);
        const Pose s = at(k == 9 ? hi : lo);
        if (!d.covers(hood, s)) {
          ++uncovered;
          continue;
        }
        ++covered;
        edge += k == 0;
        ASSERT_EQ(d.logDensityIn(hood, s), d.logDensity(s)) << i << " " << k;
      }
    }
    // Far from every kernel: the floor, from the list as from the tree.
    const Pose far(Vec3(1.0, 0, 0), Quat::Identity());
    EXPECT_EQ(d.neighbourhood(far, 0.01, 0.1, hood), d.floorLog());
    EXPECT_TRUE(hood.kernels.empty());
    EXPECT_EQ(d.logDensityIn(hood, far), d.floorLog());
  }
  EXPECT_GT(covered, 3000u);
  EXPECT_GT(edge, 300u);
  EXPECT_GT(uncovered, 50u);
  const QueryDensity d = randomDensity(100, 0.005, 200.0, 3);
  QueryDensity::Neighbourhood hood;
  EXPECT_FALSE(d.covers(hood, Pose()));  // an empty list covers nothing
  EXPECT_THROW(d.neighbourhood(Pose(), -0.01, 0.1, hood), InputError);
  EXPECT_THROW(d.neighbourhood(Pose(), 0.01, 4.0, hood), InputError);
}

// Lists at the cut-off's edge where the expanded distance c + a|x|^2 - P.x - |Q.q| cancels the
// most: kernels far from the densities' centre (c = a |p|^2 ~ 1e4 with sigma 2 mm at 0.3 m) and
// poses that put a heavy kernel just inside the cut-off, 1e-4 to 1e-8 below it. The list's value
// must be the tree's bit for bit and the reference's to 1e-12 (dropping the heavy kernel moves it
// by more than 1e-6). A single-precision prefilter of the rows without a rounding margin (tried
// in session 15, docs/performance.md Update 15) failed this test.
TEST(QueryDensityFast, NeighbourhoodKeepsKernelsAtTheCutOffFarFromTheCentre) {
  Rng rng(41);
  const double sigma = 0.002, kappa = 200.0, cutoff = 12.0, a = 1.0 / (2.0 * sigma * sigma);
  std::vector<Pose> poses;
  std::vector<double> w;
  for (int i = 0; i < 400; ++i) {
    const double side = i % 2 ? 0.3 : -0.3;
    poses.emplace_back(Vec3(side, 0.0, 0.0) + 0.02 * rng.unitVector(), rng.uniformRotation());
    w.push_back(i < 2 ? 1000.0 : 1.0);  // kernels 0 and 1 are heavy
  }
  const QueryDensity d(0, poses, w, sigma, kappa, cutoff);
  QueryDensity::Neighbourhood hood;
  int counted = 0;
  for (int i = 0; i < 400; ++i) {
    const Pose& k = poses[static_cast<std::size_t>(i % 2)];
    const double below = std::pow(10.0, -4.0 - 4.0 * rng.uniform());  // 1e-4 .. 1e-8
    // Position only (the same orientation): a |dx|^2 = cutoff - below.
    const Pose s(k.p + std::sqrt((cutoff - below) / a) * rng.unitVector(), k.q);
    d.neighbourhood(s, 0.002, 0.05, hood);
    const double in = d.logDensityIn(hood, s);
    ASSERT_EQ(in, d.logDensity(s)) << i;
    expectClose(in, d.logDensityReference(s), 1e-12);
    counted += in > d.floorLog() + 1.0;  // the heavy kernel's term is ~1000x the floor's
  }
  EXPECT_EQ(counted, 400);
}

// The neighbour cap (the paper's k nearest): the tree's k-nearest search equals the brute-force
// selection of the k smallest distances, whether or not the cap binds, and a cap above the count
// within the cut-off changes nothing.
TEST(QueryDensityFast, CappedMatchesCappedReference) {
  const QueryDensity d = randomDensity(20000, 0.008, 200.0, 17, 12.0);
  Rng rng(19);
  int bound = 0;
  for (int i = 0; i < 300; ++i) {
    const Pose s = testPose(d, rng, i);
    const double all = d.logDensityReference(s);
    for (int k : {1, 3, 20, 100}) {
      const double ref = d.logDensityReference(s, k);
      expectClose(d.logDensity(s, k), ref, 1e-12);
      EXPECT_LE(ref, all + 1e-12);  // fewer terms, never more density
      bound += k == 20 && ref < all;
    }
    expectClose(d.logDensity(s, QueryDensity::kMaxNeighbours), d.logDensityReference(s, QueryDensity::kMaxNeighbours), 1e-12);
    EXPECT_EQ(d.logDensityReference(s, 100000), all);
  }
  EXPECT_GT(bound, 50);  // the cap really binds on near-kernel poses
}

// The bounded (approximate) search: whenever it reports that it finished within its leaf budget,
// its value is the exact one (capped or not); it never exceeds the uncapped density (it sums a
// subset of the kernels within the cut-off); a budget of every leaf is always exact; and the
// approximation error falls as the budget grows.
TEST(QueryDensityFast, BoundedSearchIsExactWhenItSaysSoAndNeverAbove) {
  const QueryDensity d = randomDensity(20000, 0.008, 200.0, 23, 12.0);
  Rng rng(29);
  int exact_small = 0, total_small = 0;
  double err[3] = {0, 0, 0};
  const int budgets[3] = {2, 8, 32};
  for (int i = 0; i < 300; ++i) {
    const Pose s = testPose(d, rng, i);
    const double all = d.logDensityReference(s);
    for (int k : {0, 10, 100}) {
      const double ref = d.logDensityReference(s, k);
      for (int b = 0; b < 3; ++b) {
        bool exact = false;
        const double v = d.logDensityBounded(s, k, budgets[b], &exact);
        if (exact) expectClose(v, ref, 1e-12);
        EXPECT_LE(v, all + 1e-12);
        EXPECT_GE(v, d.floorLog());
        if (k == 10) err[b] += std::abs(v - ref);
        if (b == 2) exact_small += exact, ++total_small;
      }
      bool exact = false;
      expectClose(d.logDensityBounded(s, k, 1000000, &exact), ref, 1e-12);
      EXPECT_TRUE(exact);
    }
  }
  EXPECT_GT(exact_small, 0);            // some searches end within 32 leaves ...
  EXPECT_LT(exact_small, total_small);  // ... not all
  std::printf("exact within 32 leaves: %d of %d; mean |error| (k = 10) at 2 / 8 / 32 leaves: %.3g %.3g %.3g\n",
              exact_small, total_small, err[0] / 300, err[1] / 300, err[2] / 300);
  EXPECT_GT(err[0], err[1]);
  EXPECT_GE(err[1], err[2]);
  EXPECT_THROW(d.logDensityBounded(Pose(), 0, 0), InputError);
}

TEST(QueryDensityFast, FarPoseGetsTheFloor) {
  const QueryDensity d = randomDensity(500, 0.005, 200.0, 3);
  const Pose far(Vec3(1.0, 1.0, 1.0), Quat::Identity());
  EXPECT_EQ(d.logDensity(far), d.floorLog());
  EXPECT_EQ(d.logDensityReference(far), d.floorLog());
}

TEST(ConfigurationModelFast, MatchesReferenceNearAndFarFromTheCurve) {
  const int dim = 20;
  Rng rng(5);
  Eigen::VectorXd a(dim), b(dim);
  for (int i = 0; i < dim; ++i) {
    a[i] = rng.uniform(-0.5, 0.5);
    b[i] = rng.uniform(-0.5, 0.5);
  }
  std::vector<Eigen::VectorXd> kernels;
  std::vector<double> w;
  for (int k = 0; k < 1000; ++k) {
    const double g = -1.0 + 2.0 * k / 999.0;
    Eigen::VectorXd h = (1 - g) * a + g * b;
    for (int i = 0; i < dim; ++i) h[i] = std::clamp(h[i], -0.6, 0.6);  // a clamped segment
    kernels.push_back(h);
    w.push_back(std::exp(-(h - a).squaredNorm()));
  }
  // The clamped segment is a few runs of collinear kernels (the runs path); the same kernels
  // moved off their line by 1e-6 rad are not (the ball tree). Both against the reference.
  std::vector<Eigen::VectorXd> jittered = kernels;
  for (auto& k : jittered)
    for (int i = 0; i < dim; ++i) k[i] += 1e-6 * rng.normal();
  const ConfigurationModel runs(kernels, w, 0.015708, a), tree(jittered, w, 0.015708, a);
  EXPECT_GE(runs.runCount(), 2u);
  EXPECT_LE(runs.runCount(), 2u * dim + 1);
  EXPECT_EQ(tree.runCount(), 0u);
  for (const ConfigurationModel* m : {&runs, &tree}) {
    for (int i = 0; i < 300; ++i) {
      Eigen::VectorXd q = kernels[rng.index(kernels.size())];
      const double spread = i < 100 ? 0.01 : (i < 200 ? 0.05 : 0.5);  // on, near and far from the curve
      for (int j = 0; j < dim; ++j) q[j] += spread * rng.normal();
      const double ref = m->logDensityReference(q);
      EXPECT_NEAR(m->logDensity(q), ref, 1e-7) << "spread " << spread << " runs " << m->runCount();
      EXPECT_NEAR(m->logDensity(q.data()), ref, 1e-7);
    }
    // The gradient (the runs' windows, or every kernel) against the softmax over every kernel:
    // d log C / dq = -sum_j s_j (q - k_j) / sigma^2.
    for (int i = 0; i < 60; ++i) {
      Eigen::VectorXd q = kernels[rng.index(kernels.size())];
      for (int j = 0; j < dim; ++j) q[j] += (i < 30 ? 0.01 : 0.04) * rng.normal();
      std::vector<double> t(kernels.size());
      double top = -1e300;
      for (std::size_t k = 0; k < kernels.size(); ++k) {
        t[k] = std::log(m->weights()[k]) - (q - m->kernels()[k]).squaredNorm() / (2 * 0.015708 * 0.015708);
        top = std::max(top, t[k]);
      }
      Eigen::VectorXd want = Eigen::VectorXd::Zero(dim);
      double z = 0.0;
      for (std::size_t k = 0; k < kernels.size(); ++k) {
        const double s = std::exp(t[k] - top);
        z += s;
        want -= s * (q - m->kernels()[k]) / (0.015708 * 0.015708);
      }
      want /= z;
      std::vector<double> got(dim);
      const double v = m->logDensityGradient(q.data(), got.data());
      EXPECT_NEAR(v, m->logDensityReference(q), 1e-7) << "runs " << m->runCount();
      for (int j = 0; j < dim; ++j) EXPECT_NEAR(got[static_cast<std::size_t>(j)], want[j], 1e-6 * (1.0 + want.norm())) << j;
    }
    // At a kernel and halfway between two: where the window's edges matter least and most.
    for (std::size_t k = 0; k + 1 < kernels.size(); k += 37) {
      const Eigen::VectorXd mid = 0.5 * (kernels[k] + kernels[k + 1]);
      EXPECT_NEAR(m->logDensity(kernels[k]), m->logDensityReference(kernels[k]), 1e-7) << k;
      EXPECT_NEAR(m->logDensity(mid), m->logDensityReference(mid), 1e-7) << k;
    }
  }
}

TEST(ContactModelFast, MarginalAndConditionalMatchReference) {
  Rng rng(9);
  std::vector<ContactKernel> ks;
  for (int i = 0; i < 400; ++i) {
    ContactKernel k;
    k.u = Pose(0.01 * rng.unitVector(), rng.uniformRotation());
    k.r = Eigen::Vector2d(rng.normal(20, 10), rng.normal(-5, 10));
    k.weight = 0.1 + rng.uniform();
    ks.push_back(k);
  }
  KernelBandwidth bw;
  bw.sigma_r = Eigen::Vector2d(5.0, 6.0);
  const ContactModel m(0, "link", ks, bw);
  int draws = 0, single_precision_mismatches = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector2d r(rng.normal(20, 40), rng.normal(0, 40));
    const double ref = m.logMarginalReference(r);
    expectClose(m.logMarginal(r), ref, 1e-12);
    for (double scale : {1.0, 4.0}) {
      // Without the scratch buffers (double precision: the reference's values and picks up to
      // rounding) and with them (single precision: Alg. 1's fast pass).
      for (bool with_scratch : {false, true}) {
        Rng a(100, static_cast<std::uint64_t>(i)), b(100, static_cast<std::uint64_t>(i));
        Pose ua, ub;
        double log_m = 0.0;
        ContactModel::Scratch scratch;
        const bool fa = m.sampleConditional(r, a, ua, scale, &log_m, with_scratch ? &scratch : nullptr),
                   fb = m.sampleConditionalReference(r, b, ub, scale);
        ASSERT_EQ(fa, fb);
        // The marginal returned from the same pass is M(r) at the scale's bandwidth (Alg. 1's
        // weight): to rounding in double; in single precision each term moves by ~1e-7 relative
        // (its exponent, at most ~15 for the terms that count, to 6e-8 relative), hence 2e-6.
        if (fa && scale == 1.0) {
          // The terms' exponents are t_j - bound <= 0, dominated by about log M - bound: the
          // error grows with that distance (6e-8 relative), e.g. 1e-6 + 3e-6 at M = e^-10 bound.
          // log M <= log of the Gaussian's peak (the weights sum to 1).
          const double bound = -std::log(5.0) - std::log(6.0) - std::log(2.0 * M_PI);
          if (with_scratch) EXPECT_NEAR(log_m, ref, 1e-6 + 3e-7 * std::max(0.0, bound - ref)) << "bound - log M " << bound - ref;
          else expectClose(log_m, ref, 1e-12);
        }
        if (!fa) continue;
        // Same kernel picked, same perturbation: identical sample. In single precision the pick
        // differs only where the uniform falls within ~1e-6 of a cumulative weight: a chance of
        // ~1e-6 a draw, so at most one of these 400 (none with these seeds).
        const bool same = (ua.p - ub.p).norm() < 1e-12 && quatAngle(ua.q, ub.q) < 1e-6;
        if (with_scratch) {
          ++draws;
          single_precision_mismatches += same ? 0 : 1;
        } else {
          EXPECT_TRUE(same) << "draw " << i << " scale " << scale;
        }
      }
    }
  }
  EXPECT_GT(draws, 300);
  EXPECT_LE(single_precision_mismatches, 1);
}

namespace {

// A real scene: the DLR-HIT II, one shipped demonstration, a 1-view scan of the YCB mug.
struct Fixture {
  std::shared_ptr<const Hand> hand;
  std::shared_ptr<const ModelFile> model;
  FeatureCloud features;
  std::vector<std::shared_ptr<const Expert>> experts;
  PlannerOptions options;
  Fixture() {
    hand = loadUrdfHand(defaultHandUrdfPath());
    const auto paths = shippedDemonstrationPaths();
    std::vector<Demonstration> demos{loadDemonstration(paths.at(0), hand->description().numJoints())};
    model = std::make_shared<const ModelFile>(learnModel(*hand, demos, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 1;
    const ScanResult scan =
        scanMesh(loadObjectDir(std::string(POEGRASP_SHARED_DIR) + "/data/objects/ycb/025_mug").mesh, 0.0, so, 1);
    features = computeFeatures(scan.cloud, FeatureOptions{}, 1);
    experts = {std::make_shared<experts::ContactExpert>(), std::make_shared<experts::ConfigurationExpert>(),
               std::make_shared<experts::CollisionExpert>()};
    options.query.num_kernels = 1000;
  }
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

/// The fixture's hand, model and mug features, without query densities (the collision expert
/// needs no more).
PlanningScene collisionScene(const Fixture& f) {
  PlanningScene scene;
  scene.hand = f.hand;
  scene.model = f.model;
  scene.features = f.features;
  return scene;
}

}  // namespace

TEST(ObjectiveFast, FastExpertsMatchReferencesOnRealCandidates) {
  const Fixture& f = fixture();
  const Planner planner(f.hand, f.experts, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  const Objective objective(scene, f.experts, f.options.objective);
  std::vector<Grasp> fast = planner.seedGrasps(scene, 300, 4);
  std::vector<Grasp> ref = fast;
  objective.evaluateSelection(fast);
  objective.evaluateSelectionReference(ref);
  for (std::size_t i = 0; i < fast.size(); ++i) {
    expectClose(fast[i].log_contact, ref[i].log_contact, 1e-10);
    EXPECT_NEAR(fast[i].log_configuration, ref[i].log_configuration, 1e-7);
    // The collision grid finds the same nearest feature as the full scan: identical.
    EXPECT_EQ(fast[i].log_collision, ref[i].log_collision);
    expectClose(fast[i].log_normalised, ref[i].log_normalised, 1e-6);
  }
}

// The table test visits a link's vertices only when its bounding sphere reaches below the
// table: the same verdict as every vertex of every link, on real candidates moved down through
// the table in 1 mm steps (so that every link crosses the limit somewhere).
TEST(ObjectiveFast, TableTestEqualsEveryVertex) {
  const Fixture& f = fixture();
  const Planner planner(f.hand, f.experts, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  const Objective objective(scene, f.experts, f.options.objective);
  const std::vector<Grasp> seeds = planner.seedGrasps(scene, 40, 6);
  std::vector<Pose> poses;
  int hits = 0, misses = 0;
  for (const Grasp& g0 : seeds) {
    for (int dz = 0; dz <= 250; ++dz) {
      Grasp g = g0;
      g.wrist.p.z() -= 0.001 * dz;
      f.hand->forwardKinematics(g.wrist, g.joints, poses);
      const bool ref = objective.collidesWithTableReference(poses.data());
      ASSERT_EQ(objective.collidesWithTable(poses.data()), ref) << "dz " << dz << " mm";
      (ref ? hits : misses) += 1;
    }
  }
  EXPECT_GT(hits, 100);
  EXPECT_GT(misses, 100);
}

// The same with the contact expert's neighbour cap: fast and reference apply one rule, so the
// values agree and the top-10 ranking is the same.
TEST(ObjectiveFast, CappedContactExpertMatchesReference) {
  const Fixture& f = fixture();
  experts::ContactExpertOptions co;
  co.max_neighbours = 10;
  const std::vector<std::shared_ptr<const Expert>> ex{std::make_shared<experts::ContactExpert>(co),
                                                      std::make_shared<experts::ConfigurationExpert>()};
  const Planner planner(f.hand, ex, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  const Objective objective(scene, ex, f.options.objective);
  std::vector<Grasp> fast = planner.seedGrasps(scene, 300, 4);
  std::vector<Grasp> ref = fast;
  objective.evaluateSelection(fast);
  objective.evaluateSelectionReference(ref);
  for (std::size_t i = 0; i < fast.size(); ++i) expectClose(fast[i].log_normalised, ref[i].log_normalised, 1e-10);
  auto top10 = [](std::vector<Grasp> g) {
    std::stable_sort(g.begin(), g.end(), [](const Grasp& a, const Grasp& b) { return a.log_normalised > b.log_normalised; });
    std::vector<std::uint64_t> ids;
    for (std::size_t i = 0; i < 10; ++i) ids.push_back(g[i].id);
    return ids;
  };
  EXPECT_EQ(top10(fast), top10(ref));
  co.max_neighbours = QueryDensity::kMaxNeighbours + 1;
  EXPECT_THROW(experts::ContactExpert{co}, InputError);
}

// The contact expert's approximate search (max_leaves): with a budget of every leaf it is the
// exact expert; with a small one, each candidate's contact term is at most the exact one (a
// subset of the kernels, no cap) and the reference evaluator stays exact.
TEST(ObjectiveFast, BoundedContactExpertIsExactWithAFullBudgetAndNeverAbove) {
  const Fixture& f = fixture();
  auto values = [&](int leaves, bool reference) {
    experts::ContactExpertOptions co;
    co.max_leaves = leaves;
    const std::vector<std::shared_ptr<const Expert>> ex{std::make_shared<experts::ContactExpert>(co)};
    const Planner planner(f.hand, ex, {}, f.options);
    const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
    const Objective objective(scene, ex, f.options.objective);
    std::vector<Grasp> g = planner.seedGrasps(scene, 300, 4);
    reference ? objective.evaluateSelectionReference(g) : objective.evaluateSelection(g);
    std::vector<double> v;
    for (const Grasp& x : g) v.push_back(x.log_contact);
    return v;
  };
  const std::vector<double> exact = values(0, true), full = values(1000000, false), small = values(2, false),
                            small_ref = values(2, true);
  int below = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    expectClose(full[i], exact[i], 1e-10);
    EXPECT_LE(small[i], exact[i] + 1e-9 * std::max(1.0, std::abs(exact[i])));
    EXPECT_EQ(small_ref[i], exact[i]);
    below += small[i] < exact[i] - 1e-6;
  }
  EXPECT_GT(below, 0);  // a 2-leaf budget does lose kernels on some candidates
  experts::ContactExpertOptions bad;
  bad.max_leaves = -1;
  EXPECT_THROW(experts::ContactExpert{bad}, InputError);
}

TEST(ObjectiveFast, IdenticalWithOneAndTwoThreads) {
  const Fixture& f = fixture();
  const Planner planner(f.hand, f.experts, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  ObjectiveOptions o1 = f.options.objective, o2 = o1;
  o1.threads = 1;
  o2.threads = 2;
  const Objective one(scene, f.experts, o1), two(scene, f.experts, o2);
  std::vector<Grasp> a = planner.seedGrasps(scene, 500, 4), b = a;
  one.evaluateSelection(a);
  two.evaluateSelection(b);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].log_normalised, b[i].log_normalised);
    EXPECT_EQ(a[i].table_collision, b[i].table_collision);
  }
  // A short anneal with a selection step: same grasps, bit for bit.
  optimisers::SimulatedAnnealingOptions so;
  so.steps = 10;
  so.selection_steps = {1};
  so.keep_fraction = 0.5;
  const optimisers::SimulatedAnnealing sa(so);
  sa.optimise(one, a, 77);
  sa.optimise(two, b, 77);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].id, b[i].id);
    EXPECT_EQ(a[i].log_normalised, b[i].log_normalised);
    EXPECT_EQ((a[i].wrist.p - b[i].wrist.p).norm(), 0.0);
    EXPECT_EQ((a[i].joints - b[i].joints).norm(), 0.0);
  }
}

namespace {
// The fixture's planner, its scene (seed 3) and an objective on 2 threads. Not copyable: the
// objective refers to the scene.
// Two optimiser outputs are the same grasps, in the same order, bit for bit.
void expectSameGrasps(const std::vector<Grasp>& a, const std::vector<Grasp>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].id, b[i].id) << i;
    EXPECT_EQ(a[i].log_normalised, b[i].log_normalised);
    EXPECT_EQ((a[i].wrist.p - b[i].wrist.p).norm(), 0.0);
    EXPECT_EQ((a[i].joints - b[i].joints).norm(), 0.0);
  }
}

struct TwoThreadObjective {
  static ObjectiveOptions twoThreads(ObjectiveOptions o) {
    o.threads = 2;
    return o;
  }
  explicit TwoThreadObjective(const Fixture& f)
      : planner(f.hand, f.experts, {}, f.options),
        scene(planner.buildScene(f.model, f.features, 3)),
        objective(scene, f.experts, twoThreads(f.options.objective)) {}
  TwoThreadObjective(const TwoThreadObjective&) = delete;
  const Planner planner;
  const PlanningScene scene;
  const Objective objective;
};
}  // namespace

// A selection step computes the collision expert only where it can change what is kept
// (Objective::selectTop): the kept grasps, their order and every value equal those of the full
// evaluation, sort and truncation, at several keep fractions.
TEST(ObjectiveFast, SelectTopEqualsFullSelection) {
  const Fixture& f = fixture();
  const TwoThreadObjective t(f);
  const Planner& planner = t.planner;
  const PlanningScene& scene = t.scene;
  const Objective& objective = t.objective;
  std::vector<Grasp> seeds = planner.seedGrasps(scene, 4000, 4);
  objective.evaluateLikelihood(seeds);  // the state selectTop expects: Eq. 23 current
  for (const std::size_t keep : {std::size_t{1}, std::size_t{40}, std::size_t{400}, std::size_t{2000}, seeds.size()}) {
    std::vector<Grasp> full = seeds, fast = seeds;
    objective.evaluateSelection(full);
    std::stable_sort(full.begin(), full.end(), [](const Grasp& a, const Grasp& b) {
      if (a.log_normalised != b.log_normalised) return a.log_normalised > b.log_normalised;
      return a.id < b.id;
    });
    full.resize(keep);
    const std::size_t evaluated = objective.selectTop(fast, keep);
    std::printf("keep %zu of %zu: collision expert evaluated on %zu\n", keep, seeds.size(), evaluated);
    ASSERT_EQ(fast.size(), keep);
    for (std::size_t i = 0; i < keep; ++i) {
      ASSERT_EQ(fast[i].id, full[i].id) << "keep " << keep << ", rank " << i;
      EXPECT_EQ(fast[i].log_normalised, full[i].log_normalised);
      EXPECT_EQ(fast[i].log_collision, full[i].log_collision);
      EXPECT_EQ(fast[i].log_likelihood, full[i].log_likelihood);
    }
    if (keep == seeds.size()) EXPECT_EQ(evaluated, seeds.size());
    if (keep <= 400) EXPECT_LT(evaluated, seeds.size()) << "keep " << keep << ": nothing was skipped";
  }
}

// Alg. 2's acceptance step needs a proposal's exact value only where it clears a threshold
// (Objective::evaluateLikelihoodAbove): above its floor a grasp gets exactly evaluateLikelihood's
// values; below it, or through the table where the table rejects, log_likelihood = -inf. Floors
// straddle the exact values (some a hair above and below) so both sides are exercised, and the
// contact expert's partial-sum bound really stops early somewhere.
TEST(ObjectiveFast, BoundedLikelihoodExactAboveTheFloorAndMarkedBelow) {
  const Fixture& f = fixture();
  const TwoThreadObjective t(f);
  const Planner& planner = t.planner;
  const PlanningScene& scene = t.scene;
  const Objective& objective = t.objective;
  std::vector<Grasp> exact = planner.seedGrasps(scene, 3000, 5);
  std::vector<Grasp> bounded = exact;
  objective.evaluateLikelihood(exact);
  Rng rng(11);
  std::vector<double> floors(exact.size());
  std::vector<char> table(exact.size());
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const double l = exact[i].log_likelihood;
    switch (i % 5) {
      case 0: floors[i] = -std::numeric_limits<double>::infinity(); break;
      case 1: floors[i] = l + 1e-9; break;  // just above: must be marked
      case 2: floors[i] = l - 1e-9; break;  // just below: must be exact
      case 3: floors[i] = l + rng.uniform(-50.0, 50.0); break;
      default: floors[i] = l + 200.0; break;  // far above: stops at an early link
    }
    table[i] = i % 3 == 0;
  }
  objective.evaluateLikelihoodAbove(bounded, floors, table);
  std::size_t marked = 0, kept = 0;
  for (std::size_t i = 0; i < exact.size(); ++i) {
    const bool below = exact[i].log_likelihood < floors[i] || (table[i] && exact[i].table_collision);
    if (below) {
      EXPECT_EQ(bounded[i].log_likelihood, -std::numeric_limits<double>::infinity()) << i;
      ++marked;
    } else {
      ASSERT_EQ(bounded[i].log_likelihood, exact[i].log_likelihood) << i;
      EXPECT_EQ(bounded[i].log_contact, exact[i].log_contact);
      EXPECT_EQ(bounded[i].log_configuration, exact[i].log_configuration);
      ++kept;
    }
    EXPECT_EQ(bounded[i].table_collision, exact[i].table_collision);
  }
  EXPECT_GT(marked, exact.size() / 4);
  EXPECT_GT(kept, exact.size() / 4);
  EXPECT_THROW(objective.evaluateLikelihoodAbove(bounded, std::vector<double>(3), table), InternalError);
}

// Annealing with bounded acceptance (the default) takes exactly the steps of annealing that
// evaluates every proposal in full.
TEST(ObjectiveFast, BoundedAcceptanceAnnealsIdentically) {
  const Fixture& f = fixture();
  const TwoThreadObjective t(f);
  const Planner& planner = t.planner;
  const PlanningScene& scene = t.scene;
  const Objective& objective = t.objective;
  std::vector<Grasp> a = planner.seedGrasps(scene, 600, 6), b = a;
  optimisers::SimulatedAnnealingOptions so;
  so.steps = 40;
  so.selection_steps = {1, 20};
  so.keep_fraction = 0.5;
  so.bounded_acceptance = true;
  const optimisers::SimulatedAnnealing fast(so);
  so.bounded_acceptance = false;
  const optimisers::SimulatedAnnealing full(so);
  fast.optimise(objective, a, 91);
  full.optimise(objective, b, 91);
  expectSameGrasps(a, b);
}

// The contact expert's neighbour lists change the cost of annealing, not its steps: the same
// grasps as annealing without them (neighbourhood_reach = 0), bit for bit, with 1 and 2 threads.
TEST(ObjectiveFast, NeighbourListsAnnealIdentically) {
  const Fixture& f = fixture();
  experts::ContactExpertOptions off;
  off.neighbourhood_reach = 0.0;
  experts::ContactExpertOptions small;  // lists that miss often: remade around many proposals
  small.neighbourhood_reach = 0.002;
  small.neighbourhood_turn = 0.02;
  experts::ContactExpertOptions tight;  // a memory budget that drops most lists
  tight.neighbourhood_budget = 100 * 1000;  // 333-667 indices a slot: a few lists each
  const TwoThreadObjective t(f);
  std::vector<Grasp> seeds = t.planner.seedGrasps(t.scene, 600, 6);
  optimisers::SimulatedAnnealingOptions so;
  so.steps = 40;
  so.selection_steps = {1, 20};
  so.keep_fraction = 0.5;
  const optimisers::SimulatedAnnealing sa(so);
  std::vector<Grasp> with = seeds;
  sa.optimise(t.objective, with, 91);
  for (const auto& o : {off, small, tight}) {
    for (int threads : {1, 2}) {
      const std::vector<std::shared_ptr<const Expert>> ex{std::make_shared<experts::ContactExpert>(o), f.experts[1], f.experts[2]};
      ObjectiveOptions oo = f.options.objective;
      oo.threads = threads;
      const Objective objective(t.scene, ex, oo);
      EXPECT_EQ(objective.makeCache(10)->slots(), 10u);
      std::vector<Grasp> g = seeds;
      sa.optimise(objective, g, 91);
      expectSameGrasps(g, with);
    }
  }
  // A cache too small for the batch is refused, not overrun.
  std::vector<Grasp> g(seeds.begin(), seeds.begin() + 20);
  t.objective.evaluateLikelihood(g);
  const auto cache = t.objective.makeCache(10);
  EXPECT_THROW(t.objective.evaluateLikelihoodAbove(g, std::vector<double>(20), std::vector<char>(20), *cache), InternalError);
  // Another objective's cache (its lists index that scene's densities) is refused too.
  const Objective other(t.scene, f.experts, f.options.objective);
  const auto foreign = other.makeCache(20);
  EXPECT_THROW(t.objective.evaluateLikelihoodAbove(g, std::vector<double>(20), std::vector<char>(20), *foreign), InternalError);
}

namespace {
// A collision expert that breaks the contract (log W > 0).
struct PositiveCollision final : Expert {
  struct Prepared final : PreparedExpert {
    void evaluate(const ExpertBatch& b, double* out) const override { std::fill(out, out + b.size, 1.0); }
  };
  ExpertTerm term() const override { return ExpertTerm::Collision; }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene&) const override { return std::make_shared<Prepared>(); }
};
}  // namespace

TEST(ObjectiveFast, SelectTopRefusesAPositiveCollisionTerm) {
  const Fixture& f = fixture();
  const std::vector<std::shared_ptr<const Expert>> ex{f.experts[0], f.experts[1], std::make_shared<PositiveCollision>()};
  const Planner planner(f.hand, ex, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  const Objective objective(scene, ex, f.options.objective);
  std::vector<Grasp> g = planner.seedGrasps(scene, 100, 4);
  objective.evaluateLikelihood(g);
  EXPECT_THROW(objective.selectTop(g, 10), InternalError);
}

// The densities of a plan are built one per worker (Planner::buildScene): each has its own seed,
// so 1 and 2 threads give the same kernels, weights and bandwidths, bit for bit.
// The three bandwidth rules: Silverman's, within its clamp; the clamp closed to one value fixes
// the bandwidth there (bandwidth_min = bandwidth_max); `fixed`, the contact model's own sigma_p.
TEST(QueryDensityFast, BandwidthRules) {
  const Fixture& f = fixture();
  auto sigmas = [&](double lo, double hi, bool silverman) {
    PlannerOptions o = f.options;
    o.query.sigma_p_min = lo;
    o.query.sigma_p_max = hi;
    o.query.silverman = silverman;
    const PlanningScene sc = Planner(f.hand, f.experts, {}, o).buildScene(f.model, f.features, 3);
    std::vector<double> v;
    for (const auto& type : sc.densities)
      for (const auto& q : type) v.push_back(q.sigmaP());
    return v;
  };
  const std::vector<double> free = sigmas(1e-4, 1.0, true), clamped = sigmas(0.002, 0.02, true),
                            pinned = sigmas(0.0035, 0.0035, true), fixed = sigmas(0.0035, 0.0035, false);
  ASSERT_FALSE(free.empty());
  std::size_t k = 0;
  for (std::size_t t = 0; t < f.model->types.size(); ++t)
    for (const auto& contact : f.model->types[t].contacts) {
      EXPECT_EQ(clamped[k], std::clamp(free[k], 0.002, 0.02));
      EXPECT_GT(free[k], 0.002);  // Silverman's rule on an object-sized spread: millimetres
      EXPECT_EQ(pinned[k], 0.0035);
      EXPECT_EQ(fixed[k], contact.bandwidth().sigma_p);  // the clamp does not apply to `fixed`
      ++k;
    }
  EXPECT_EQ(k, free.size());
}

TEST(QueryDensityFast, SceneIdenticalWithOneAndTwoThreads) {
  const Fixture& f = fixture();
  PlannerOptions o1 = f.options, o2 = f.options;
  o1.objective.threads = 1;
  o2.objective.threads = 2;
  const PlanningScene a = Planner(f.hand, f.experts, {}, o1).buildScene(f.model, f.features, 3);
  const PlanningScene b = Planner(f.hand, f.experts, {}, o2).buildScene(f.model, f.features, 3);
  ASSERT_EQ(a.densities.size(), b.densities.size());
  std::size_t checked = 0;
  for (std::size_t g = 0; g < a.densities.size(); ++g) {
    ASSERT_EQ(a.densities[g].size(), b.densities[g].size());
    for (std::size_t i = 0; i < a.densities[g].size(); ++i) {
      const QueryDensity &x = a.densities[g][i], &y = b.densities[g][i];
      ASSERT_EQ(x.size(), y.size());
      EXPECT_EQ(x.link(), y.link());
      EXPECT_EQ(x.sigmaP(), y.sigmaP());
      EXPECT_EQ(x.rawWeightSum(), y.rawWeightSum());
      for (std::size_t j = 0; j < x.size(); ++j) {
        EXPECT_EQ(x.weights()[j], y.weights()[j]);
        EXPECT_EQ((x.kernels()[j].p - y.kernels()[j].p).norm(), 0.0);
        EXPECT_EQ((x.kernels()[j].q.coeffs() - y.kernels()[j].q.coeffs()).norm(), 0.0);
      }
      ++checked;
    }
  }
  EXPECT_GT(checked, 1u);
}

TEST(CollisionFast, GridEqualsBruteForcePenetration) {
  const Fixture& f = fixture();
  const PlanningScene scene = collisionScene(f);
  const auto prepared = experts::CollisionExpert().prepare(scene);
  Rng rng(21);
  const std::size_t links = static_cast<std::size_t>(f.hand->description().numLinks());
  std::vector<Grasp> g(400);
  std::vector<Pose> poses, one;
  const Eigen::VectorXd q = f.model->types.at(0).configuration.grasp();
  for (std::size_t i = 0; i < g.size(); ++i) {
    Grasp& x = g[i];
    // Wrists around and inside the mug (the cloud is near the origin): many penetrations. The
    // second half spreads 3x wider, so that whole links also lie outside the cloud's grid (where
    // the grid answers "free" without a lookup) and away from the table.
    const double spread = i < 200 ? 0.05 : 0.15;
    x.wrist = Pose(Vec3(rng.normal(0, spread), rng.normal(0, spread), rng.uniform(0.0, 0.12)), rng.uniformRotation());
    x.joints = q;
    f.hand->forwardKinematics(x.wrist, q, one);
    poses.insert(poses.end(), one.begin(), one.end());
  }
  ASSERT_EQ(poses.size(), g.size() * links);
  ExpertBatch b{0, g.data(), g.size(), poses.data()};
  std::vector<double> fast(g.size()), ref(g.size()), threaded(g.size());
  prepared->evaluate(b, fast.data());
  prepared->evaluateReference(b, ref.data());
  // The grid built in slabs on 3 threads is the same grid.
  PlanningScene scene3 = scene;
  scene3.threads = 3;
  experts::CollisionExpert().prepare(scene3)->evaluate(b, threaded.data());
  int penetrating = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(fast[i], ref[i]);
    EXPECT_EQ(threaded[i], ref[i]);
    penetrating += ref[i] < 0;
  }
  EXPECT_GT(penetrating, 10);  // the test exercises real penetrations
}

// Cloud points inside a link (points_in_links): the point grid gives the brute force's values
// exactly, the test only ever adds penalties, and it catches wrists whose link test points are
// all clear while an object point sits inside a link.
TEST(CollisionFast, PointsInsideLinksEqualBruteForceAndCatchFacePenetrations) {
  const Fixture& f = fixture();
  const PlanningScene scene = collisionScene(f);
  experts::CollisionExpertOptions inside;
  inside.points_in_links = true;
  const auto with = experts::CollisionExpert(inside).prepare(scene);
  const auto without = experts::CollisionExpert().prepare(scene);
  Rng rng(22);
  const std::size_t links = static_cast<std::size_t>(f.hand->description().numLinks());
  std::vector<Grasp> g(300);
  std::vector<Pose> poses, one;
  const Eigen::VectorXd q = f.model->types.at(0).configuration.grasp();
  for (auto& x : g) {
    x.wrist = Pose(Vec3(rng.normal(0, 0.06), rng.normal(0, 0.06), rng.uniform(0.0, 0.14)), rng.uniformRotation());
    x.joints = q;
    f.hand->forwardKinematics(x.wrist, q, one);
    poses.insert(poses.end(), one.begin(), one.end());
  }
  ExpertBatch b{0, g.data(), g.size(), poses.data()};
  std::vector<double> fast(g.size()), ref(g.size()), base(g.size());
  with->evaluate(b, fast.data());
  with->evaluateReference(b, ref.data());
  without->evaluate(b, base.data());
  int caught = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(fast[i], ref[i]) << i;
    EXPECT_LE(fast[i], base[i]) << i;
    caught += fast[i] < base[i];
  }
  EXPECT_GT(caught, 0) << "no candidate where a cloud point inside a link is deeper than the link-point test";
  // One point exactly: a link placed so that a cloud point is 3 mm inside its nearest face.
  const auto& hd = f.hand->description();
  std::size_t l = 0;
  while (l < links && hd.links[l].collision.empty()) ++l;
  ASSERT_LT(l, links);
  const ConvexPolytope& piece = hd.links[l].collision.front();
  const Vec3 x = scene.features.features.front().p;  // a cloud point
  // The face whose plane is nearest the piece's centroid: put the point 3 mm behind it.
  const Vec3 c = piece.centroid();
  std::size_t best = 0;
  for (std::size_t k = 1; k < piece.planes.size(); ++k)
    if (-(piece.planes[k].head<3>().dot(c) + piece.planes[k][3]) < -(piece.planes[best].head<3>().dot(c) + piece.planes[best][3]))
      best = k;
  const Vec3 n = piece.planes[best].head<3>();
  const double to_face = -(n.dot(c) + piece.planes[best][3]);
  ASSERT_GT(to_face, 0.003);
  const Vec3 local = c + n * (to_face - 0.003);  // 3 mm inside that face, the nearest one
  ASSERT_NEAR(piece.maxPlaneValue(local), -0.003, 1e-9);
  Grasp one_g;
  one_g.joints = q;
  one_g.wrist = Pose::identity();
  f.hand->forwardKinematics(one_g.wrist, q, one);
  // Move the whole hand so that link l's frame maps `local` onto the cloud point x.
  const Pose link_world = one[l];
  const Vec3 shift = x - link_world.transform(local);
  one_g.wrist = Pose(one_g.wrist.p + shift, one_g.wrist.q);
  f.hand->forwardKinematics(one_g.wrist, q, one);
  experts::CollisionExpertOptions only;
  only.points_in_links = true;
  only.approach_points.clear();
  only.approach_weights.clear();
  only.approach_inflation.clear();
  const auto e = experts::CollisionExpert(only).prepare(scene);
  ExpertBatch b1{0, &one_g, 1, one.data()};
  double v = 0.0, vr = 0.0;
  e->evaluate(b1, &v);
  e->evaluateReference(b1, &vr);
  EXPECT_EQ(v, vr);
  // At least this point's 3 mm: log W <= -(e^{rate 0.003} - 1).
  EXPECT_LE(v, -std::expm1(only.rate * 0.003) + 1e-12);
}

// The approach checks (the original's four path points with inflated links) only ever add a
// penalty, and they do catch seeds whose grasp pose is clear but whose approach is not.
TEST(CollisionFast, ApproachChecksOnlyAddPenaltiesAndCatchSome) {
  const Fixture& f = fixture();
  const PlanningScene scene = collisionScene(f);
  experts::CollisionExpertOptions grasp_only;
  grasp_only.approach_points.clear();
  grasp_only.approach_weights.clear();
  grasp_only.approach_inflation.clear();
  const auto with_path = experts::CollisionExpert().prepare(scene);
  const auto without = experts::CollisionExpert(grasp_only).prepare(scene);
  const Planner planner(f.hand, f.experts, {}, f.options);
  const PlanningScene full = planner.buildScene(f.model, f.features, 3);
  std::vector<Grasp> g = planner.seedGrasps(full, 400, 9);
  std::vector<Pose> poses, one;
  for (const Grasp& x : g) {
    f.hand->forwardKinematics(x.wrist, x.joints, one);
    poses.insert(poses.end(), one.begin(), one.end());
  }
  ExpertBatch b{0, g.data(), g.size(), poses.data()};
  std::vector<double> a(g.size()), c(g.size()), ref(g.size());
  with_path->evaluate(b, a.data());
  without->evaluate(b, c.data());
  with_path->evaluateReference(b, ref.data());
  int caught = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_EQ(a[i], ref[i]);  // the inflated free-cell bound skips nothing the reference counts
    EXPECT_LE(a[i], c[i]);
    caught += c[i] == 0.0 && a[i] < 0.0;
  }
  EXPECT_GT(caught, 0) << "no seed with a clear grasp pose but a colliding approach";
}

// The pre-grasp reachability limit only ever subtracts the fixed penalty, the same for the fast
// path and the reference, from more grasps the lower the limit.
TEST(CollisionFast, PregraspLimitSubtractsTheUnreachablePenalty) {
  const Fixture& f = fixture();
  const PlanningScene scene = collisionScene(f);
  experts::CollisionExpertOptions tight, loose;
  tight.pregrasp_limit = 0.002;
  loose.pregrasp_limit = 0.02;
  const auto off = experts::CollisionExpert().prepare(scene);
  const auto t = experts::CollisionExpert(tight).prepare(scene);
  const auto l = experts::CollisionExpert(loose).prepare(scene);
  const Planner planner(f.hand, f.experts, {}, f.options);
  const PlanningScene full = planner.buildScene(f.model, f.features, 3);
  std::vector<Grasp> g = planner.seedGrasps(full, 400, 9);
  std::stable_sort(g.begin(), g.end(), [](const Grasp& a, const Grasp& b) { return a.type < b.type; });
  int flagged_tight = 0, flagged_loose = 0;
  std::size_t i = 0;
  while (i < g.size()) {
    std::size_t j = i;
    while (j < g.size() && g[j].type == g[i].type) ++j;
    std::vector<Pose> poses, one;
    for (std::size_t k = i; k < j; ++k) {
      f.hand->forwardKinematics(g[k].wrist, g[k].joints, one);
      poses.insert(poses.end(), one.begin(), one.end());
    }
    ExpertBatch b{g[i].type, g.data() + i, j - i, poses.data()};
    std::vector<double> v0(j - i), vt(j - i), vtr(j - i), vl(j - i);
    off->evaluate(b, v0.data());
    t->evaluate(b, vt.data());
    t->evaluateReference(b, vtr.data());
    l->evaluate(b, vl.data());
    for (std::size_t k = 0; k < j - i; ++k) {
      EXPECT_EQ(vt[k], vtr[k]);
      const bool ft = vt[k] != v0[k], fl = vl[k] != v0[k];
      if (ft) EXPECT_EQ(vt[k], v0[k] - experts::CollisionExpertOptions::kUnreachablePenalty);
      if (fl) EXPECT_EQ(vl[k], v0[k] - experts::CollisionExpertOptions::kUnreachablePenalty);
      EXPECT_TRUE(ft || !fl) << "flagged at 20 mm but not at 2 mm";
      flagged_tight += ft;
      flagged_loose += fl;
    }
    i = j;
  }
  std::printf("pre-grasp deeper than 2 mm: %d of %zu seed grasps; deeper than 20 mm: %d\n", flagged_tight, g.size(), flagged_loose);
  EXPECT_GT(flagged_tight, flagged_loose);
  EXPECT_LT(flagged_tight, static_cast<int>(g.size()));
  experts::CollisionExpertOptions bad;
  bad.pregrasp_limit = -0.001;
  EXPECT_THROW(experts::CollisionExpert{bad}, InputError);
}

TEST(CollisionFast, ApproachListsMustMatch) {
  experts::CollisionExpertOptions o;
  o.approach_weights.pop_back();
  try {
    experts::CollisionExpert e(o);
    FAIL() << "mismatched approach lists accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("approach_weights"), std::string::npos);
  }
  o = {};
  o.approach_points[0] = 0.0;
  EXPECT_THROW(experts::CollisionExpert{o}, InputError);
}

// The path points the approach checks use lie on the transferred path the planner returns:
// fraction 1 is its pre-grasp, 0 the grasp, and a waypoint's own fraction gives that waypoint.
TEST(CollisionFast, PathPointsLieOnTheTransferredApproach) {
  const Fixture& f = fixture();
  const GraspTypeModel& type = f.model->types.at(0);
  ASSERT_GE(type.path.size(), 3u);
  Grasp g;
  g.wrist = Pose(Vec3(0.1, -0.2, 0.3), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())));
  g.joints = type.configuration.grasp();
  const std::vector<Waypoint> path = transferredApproach(*f.hand, type, g);
  ASSERT_EQ(path.size(), type.path.size());
  const std::size_t n = path.size() - 1;
  for (std::size_t k = 0; k <= n; ++k) {
    const Waypoint w = transferredPathPoint(*f.hand, type, g, static_cast<double>(n - k) / n);
    EXPECT_LT((w.wrist.p - path[k].wrist.p).norm(), 1e-12) << k;
    EXPECT_LT(quatAngle(w.wrist.q, path[k].wrist.q), 1e-7) << k;
    EXPECT_LT((w.joints - path[k].joints).norm(), 1e-12) << k;
  }
  EXPECT_EQ((path.back().wrist.p - g.wrist.p).norm(), 0.0);
}

// point_sum (the original implementation's collision cost: a sum over the cloud points inside the
// links): the grid gives the brute force's values up to the order of the sum, the approach checks
// only add to the penalty, and evaluateAbove is evaluate() above its floor, bit for bit, and below
// it where it stops early.
TEST(CollisionFast, PointSumMatchesBruteForceAndStopsOnlyBelowItsFloor) {
  const Fixture& f = fixture();
  const PlanningScene scene = collisionScene(f);
  experts::CollisionExpertOptions sum;
  sum.penetration = experts::CollisionExpertOptions::Penetration::PointSum;
  experts::CollisionExpertOptions with_path = sum;  // the default approach checks as well
  sum.approach_points = {};
  sum.approach_weights = {};
  sum.approach_inflation = {};
  const auto e = experts::CollisionExpert(sum).prepare(scene);
  const auto path = experts::CollisionExpert(with_path).prepare(scene);
  Rng rng(23);
  const std::size_t links = static_cast<std::size_t>(f.hand->description().numLinks());
  std::vector<Grasp> g(300);
  std::vector<Pose> poses, one;
  const Eigen::VectorXd q = f.model->types.at(0).configuration.grasp();
  for (std::size_t i = 0; i < g.size(); ++i) {
    Grasp& x = g[i];
    x.type = 0;
    x.wrist = Pose(Vec3(rng.normal(0, 0.06), rng.normal(0, 0.06), rng.uniform(0.0, 0.14)), rng.uniformRotation());
    x.joints = q;
    f.hand->forwardKinematics(x.wrist, q, one);
    poses.insert(poses.end(), one.begin(), one.end());
  }
  ExpertBatch b{0, g.data(), g.size(), poses.data()};
  std::vector<double> fast(g.size()), ref(g.size()), fast_path(g.size()), ref_path(g.size());
  e->evaluate(b, fast.data());
  e->evaluateReference(b, ref.data());
  path->evaluate(b, fast_path.data());
  path->evaluateReference(b, ref_path.data());
  int penetrating = 0, many = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    EXPECT_NEAR(fast[i], ref[i], 1e-12 * (1.0 + std::abs(ref[i]))) << i;
    EXPECT_NEAR(fast_path[i], ref_path[i], 1e-12 * (1.0 + std::abs(ref_path[i]))) << i;
    EXPECT_LE(fast_path[i], fast[i] + 1e-12 * (1.0 + std::abs(fast[i]))) << i;  // the path only adds
    EXPECT_LE(ref[i], 0.0);
    penetrating += ref[i] < 0;
    // Far more than one point's cost: a link resting inside the surface pays for every point.
    many += ref[i] < -10.0 * std::expm1(sum.rate * 0.005);
  }
  EXPECT_GT(penetrating, 20);
  EXPECT_GT(many, 5);
  // evaluateAbove: floors straddling the values (a hair above and below, and far below).
  std::vector<double> floors(g.size()), above(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double v = fast_path[i];
    floors[i] = i % 3 == 0 ? v + 1e-9 * (1.0 + std::abs(v)) : i % 3 == 1 ? v - 1e-9 * (1.0 + std::abs(v)) : v - 100.0;
  }
  path->evaluateAbove(b, floors.data(), above.data());
  int stopped = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (fast_path[i] >= floors[i]) {
      EXPECT_EQ(above[i], fast_path[i]) << i;
    } else {
      EXPECT_LT(above[i], floors[i]) << i;
      stopped += above[i] == -std::numeric_limits<double>::infinity();
    }
  }
  EXPECT_GT(stopped, 0);
}

// A selection step with point_sum prunes through evaluateAbove; it keeps exactly the grasps, the
// order and the values of the full evaluation.
TEST(ObjectiveFast, SelectTopWithPointSumEqualsFullSelection) {
  const Fixture& f = fixture();
  experts::CollisionExpertOptions sum;
  sum.penetration = experts::CollisionExpertOptions::Penetration::PointSum;
  const std::vector<std::shared_ptr<const Expert>> experts{f.experts.at(0), f.experts.at(1),
                                                           std::make_shared<experts::CollisionExpert>(sum)};
  const Planner planner(f.hand, experts, {}, f.options);
  const PlanningScene scene = planner.buildScene(f.model, f.features, 3);
  ObjectiveOptions oo = f.options.objective;
  oo.threads = 2;
  const Objective objective(scene, experts, oo);
  std::vector<Grasp> seeds = planner.seedGrasps(scene, 3000, 5);
  objective.evaluateLikelihood(seeds);
  std::vector<Grasp> all = seeds;
  objective.evaluateSelection(all);
  std::stable_sort(all.begin(), all.end(), [](const Grasp& a, const Grasp& b) {
    if (a.log_normalised != b.log_normalised) return a.log_normalised > b.log_normalised;
    return a.id < b.id;
  });
  for (const std::size_t keep : {std::size_t{30}, std::size_t{300}, std::size_t{1500}}) {
    std::vector<Grasp> fast = seeds;
    objective.selectTop(fast, keep);
    ASSERT_EQ(fast.size(), keep);
    for (std::size_t i = 0; i < keep; ++i) {
      ASSERT_EQ(fast[i].id, all[i].id) << "keep " << keep << ", rank " << i;
      EXPECT_EQ(fast[i].log_normalised, all[i].log_normalised);
      EXPECT_EQ(fast[i].log_collision, all[i].log_collision);
    }
  }
}
