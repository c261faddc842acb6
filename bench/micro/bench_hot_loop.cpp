// Google Benchmark micro-benchmarks of the hot loop of Eq. 23 (issue 7): query density
// evaluation (index and brute force), configuration density (ball tree and brute force), the
// collision expert of Eq. 24-25 (grid and brute force), the contact model marginal of Alg. 1 and its conditional draw (single, double precision and reference). Synthetic inputs of the paper's sizes (K_Q = 5000 on an
// object-sized shell, K_C = 1000 in 20 joints).
#include <benchmark/benchmark.h>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/objects/object_model.hpp"
#include "poegrasp/inference/query_density.hpp"
#include "poegrasp/learning/configuration_model.hpp"
#include "poegrasp/learning/contact_model.hpp"
#include "poegrasp/inference/planner.hpp"
#include "experts/collision/collision_expert.hpp"

using namespace poegrasp;

namespace {
QueryDensity shell(int n, double sigma) {
  Rng rng(7);
  std::vector<Pose> p;
  std::vector<double> w;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(0.05 * rng.unitVector(), rng.uniformRotation());
    w.push_back(0.1 + rng.uniform());
  }
  return QueryDensity(0, p, w, sigma, 200.0, QueryDensityOptions{}.cutoff);
}
std::vector<Pose> nearPoses(const QueryDensity& d, int n) {
  Rng rng(3);
  std::vector<Pose> s;
  for (int i = 0; i < n; ++i) {
    const Pose& k = d.kernels()[rng.index(d.size())];
    s.emplace_back(sampleGaussian3(rng, k.p, d.sigmaP()), sampleVmf(rng, k.q, 200.0));
  }
  return s;
}
// Args: K_Q, sigma_p in mm, neighbour cap (0: none).
void queryDensity(benchmark::State& st, bool reference) {
  const QueryDensity d = shell(static_cast<int>(st.range(0)), 1e-3 * static_cast<double>(st.range(1)));
  const int cap = st.range(2);
  const auto s = nearPoses(d, 1024);
  std::size_t i = 0;
  for (auto _ : st) {
    const Pose& x = s[i++ & 1023];
    benchmark::DoNotOptimize(reference ? d.logDensityReference(x, cap) : d.logDensity(x, cap));
  }
}
// The real thing: the query densities of all five shipped grasp types on a 1-view scan of
// ../shared's mug (the one-view preset's K_Q = 5000), queried at poses drawn from each density
// (where annealing spends its evaluations). Built once; time per link evaluation, averaged over
// every link of every type.
struct RealDensities {
  std::vector<QueryDensity> densities;
  std::vector<std::vector<Pose>> poses;
};
const RealDensities& realDensities() {
  static const RealDensities r = [] {
    RealDensities out;
    const auto hand = loadUrdfHand(defaultHandUrdfPath());
    std::vector<Demonstration> demos;
    for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, hand->description().numJoints()));
    const ModelFile model = learnModel(*hand, demos, LearningOptions{}, FeatureOptions{});
    ScanOptions so;
    so.views = 1;
    const ScanResult scan = scanMesh(loadObjectDir(std::string(POEGRASP_SOURCE_DIR) + "/../shared/data/objects/ycb/025_mug").mesh, 0.0, so, 1);
    const FeatureCloud features = computeFeatures(scan.cloud, FeatureOptions{}, 1);
    std::uint64_t seed = 1;
    for (const auto& type : model.types)
      for (const auto& contact : type.contacts) {
        out.densities.push_back(buildQueryDensity(contact, features, QueryDensityOptions{}, seed++));
        Rng rng(seed);
        std::vector<Pose> poses;
        for (int k = 0; k < 64; ++k) poses.push_back(out.densities.back().sample(rng));
        out.poses.push_back(poses);
      }
    return out;
  }();
  return r;
}
void queryDensityReal(benchmark::State& st, bool reference) {
  const RealDensities& r = realDensities();
  std::size_t i = 0, n = 0;
  for (auto _ : st) {
    const std::size_t d = (i / 64) % r.densities.size();
    const Pose& x = r.poses[d][i & 63];
    benchmark::DoNotOptimize(reference ? r.densities[d].logDensityReference(x) : r.densities[d].logDensity(x));
    ++i, ++n;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
  // Kernels within the cut-off per query (what any exact method must sum), and K_Q.
  double within = 0.0, total = 0.0;
  for (std::size_t d = 0; d < r.densities.size(); ++d) {
    const QueryDensity& q = r.densities[d];
    const double a = 1.0 / (2.0 * q.sigmaP() * q.sigmaP());
    for (const Pose& x : r.poses[d]) {
      for (const Pose& k : q.kernels()) {
        const double d2 = a * (k.p - x.p).squaredNorm() + q.kappa() * (1.0 - std::min(1.0, std::abs(k.q.dot(x.q))));
        within += d2 <= QueryDensityOptions{}.cutoff;
      }
      total += 1.0;
    }
  }
  st.counters["within"] = within / total;
  double sp = 0.0;
  for (const auto& q : r.densities) sp += q.sigmaP();
  st.counters["sigma_p_mm"] = 1e3 * sp / static_cast<double>(r.densities.size());
}
// The bounded (approximate) search on the same densities and poses, at a budget of range(0)
// leaves and a cap of range(1) kernels (0: none); its mean and largest absolute error in log Q
// against the exact search with the same cap, over every pose of every density.
void queryDensityRealBounded(benchmark::State& st) {
  const RealDensities& r = realDensities();
  const int leaves = static_cast<int>(st.range(0)), cap = static_cast<int>(st.range(1));
  std::size_t i = 0, n = 0;
  for (auto _ : st) {
    const std::size_t d = (i / 64) % r.densities.size();
    benchmark::DoNotOptimize(r.densities[d].logDensityBounded(r.poses[d][i & 63], cap, leaves));
    ++i, ++n;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
  double err = 0.0, worst = 0.0, exact = 0.0, count = 0.0;
  for (std::size_t d = 0; d < r.densities.size(); ++d)
    for (const Pose& x : r.poses[d]) {
      bool e = false;
      const double v = r.densities[d].logDensityBounded(x, cap, leaves, &e);
      const double diff = std::abs(v - r.densities[d].logDensity(x, cap));
      err += diff, worst = std::max(worst, diff), exact += e, count += 1.0;
    }
  st.counters["mean_abs_err"] = err / count;
  st.counters["max_abs_err"] = worst;
  st.counters["exact_share"] = exact / count;
}
// Neighbour lists (QueryDensity::Neighbourhood) on the same densities and poses, reach range(0)
// mm and 0.3 rad (the contact expert's default turn): "gather" times making a list around a pose (and
// the value there), "in_hood" the evaluation at a pose
// moved by half the reach (and 0.15 rad) from the list's anchor, the case an annealing proposal
// hits; counter "listed": the kernels per list.
void queryDensityRealHood(benchmark::State& st, bool gather) {
  const RealDensities& r = realDensities();
  const double reach = 1e-3 * static_cast<double>(st.range(0)), turn = 0.3;
  std::vector<std::vector<QueryDensity::Neighbourhood>> hoods(r.densities.size());
  std::vector<std::vector<Pose>> moved(r.densities.size());
  Rng rng(11);
  double listed = 0.0, count = 0.0;
  for (std::size_t d = 0; d < r.densities.size(); ++d)
    for (const Pose& x : r.poses[d]) {
      hoods[d].emplace_back();
      r.densities[d].neighbourhood(x, reach, turn, hoods[d].back());
      listed += static_cast<double>(hoods[d].back().kernels.size()), count += 1.0;
      Pose y(x.p + 0.5 * reach * rng.unitVector(), (x.q * Quat(Eigen::AngleAxisd(0.15, rng.unitVector()))).normalized());
      if (!r.densities[d].covers(hoods[d].back(), y)) throw std::runtime_error("bench: moved pose not covered");
      moved[d].push_back(y);
    }
  std::size_t i = 0, n = 0;
  QueryDensity::Neighbourhood scratch;
  for (auto _ : st) {
    const std::size_t d = (i / 64) % r.densities.size();
    if (gather) {
      benchmark::DoNotOptimize(r.densities[d].neighbourhood(r.poses[d][i & 63], reach, turn, scratch));
    } else {
      benchmark::DoNotOptimize(r.densities[d].logDensityIn(hoods[d][i & 63], moved[d][i & 63]));
    }
    ++i, ++n;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
  st.counters["listed"] = listed / count;
}
// The gradient of log Q_i (QueryDensity::logDensityGradient, for the gradient-based refinements)
// over the same neighbour lists and moved poses as queryDensityRealHood/in_hood (reach 10 mm):
// what a call costs against the value alone.
void queryDensityRealGradient(benchmark::State& st) {
  const RealDensities& r = realDensities();
  const double reach = 0.01, turn = 0.3;
  std::vector<std::vector<QueryDensity::Neighbourhood>> hoods(r.densities.size());
  std::vector<std::vector<Pose>> moved(r.densities.size());
  Rng rng(11);
  for (std::size_t d = 0; d < r.densities.size(); ++d)
    for (const Pose& x : r.poses[d]) {
      hoods[d].emplace_back();
      r.densities[d].neighbourhood(x, reach, turn, hoods[d].back());
      moved[d].emplace_back(x.p + 0.5 * reach * rng.unitVector(), (x.q * Quat(Eigen::AngleAxisd(0.15, rng.unitVector()))).normalized());
    }
  std::size_t i = 0;
  Vec3 dp, dw;
  for (auto _ : st) {
    const std::size_t d = (i / 64) % r.densities.size();
    benchmark::DoNotOptimize(r.densities[d].logDensityGradient(moved[d][i & 63], 0, &hoods[d][i & 63], dp, dw));
    benchmark::DoNotOptimize(dp);
    ++i;
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(i));
}
// The collision expert (Eq. 24-25 with the original's four approach checks) on the seed grasps
// of the one-view mug scene, all five types (what a selection step evaluates): time per grasp.
// "grid" is the expert's fast path, "brute_force" its reference (every feature, on every 50th grasp).
struct CollisionBench {
  std::shared_ptr<const Hand> hand;
  PlanningScene scene;
  std::shared_ptr<const PreparedExpert> expert;
  std::shared_ptr<const PreparedExpert> point_sum;  // penetration: point_sum (the original's cost)
  std::vector<Grasp> grasps;  // grouped by type
  std::vector<Pose> poses;    // their link poses, grasp-major
};
const CollisionBench& collisionBench() {
  static const CollisionBench c = [] {
    CollisionBench out;
    out.hand = loadUrdfHand(defaultHandUrdfPath());
    std::vector<Demonstration> demos;
    for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, out.hand->description().numJoints()));
    auto model = std::make_shared<const ModelFile>(learnModel(*out.hand, demos, LearningOptions{}, FeatureOptions{}));
    ScanOptions so;
    so.views = 1;
    const ScanResult scan = scanMesh(loadObjectDir(std::string(POEGRASP_SOURCE_DIR) + "/../shared/data/objects/ycb/025_mug").mesh, 0.0, so, 1);
    const FeatureCloud features = computeFeatures(scan.cloud, FeatureOptions{}, 1);
    auto collision = std::make_shared<experts::CollisionExpert>();
    const Planner planner(out.hand, {collision}, {}, PlannerOptions{});
    out.scene = planner.buildScene(model, features, 1);
    out.grasps = planner.seedGrasps(out.scene, 2000, 2);
    std::stable_sort(out.grasps.begin(), out.grasps.end(), [](const Grasp& a, const Grasp& b) { return a.type < b.type; });
    std::vector<Pose> one;
    for (const Grasp& g : out.grasps) {
      out.hand->forwardKinematics(g.wrist, g.joints, one);
      out.poses.insert(out.poses.end(), one.begin(), one.end());
    }
    out.expert = collision->prepare(out.scene);
    experts::CollisionExpertOptions sum;
    sum.penetration = experts::CollisionExpertOptions::Penetration::PointSum;
    out.point_sum = experts::CollisionExpert(sum).prepare(out.scene);
    return out;
  }();
  return c;
}
void collisionExpert(benchmark::State& st, bool reference, bool point_sum = false) {
  const CollisionBench& c = collisionBench();
  const PreparedExpert& expert = point_sum ? *c.point_sum : *c.expert;
  const std::size_t links = static_cast<std::size_t>(c.hand->description().numLinks());
  // Batches of up to 64 grasps of one type, as the objective hands them over (the brute force:
  // one grasp in 50).
  const std::size_t stride = reference ? 50 : 1, batch_size = reference ? 1 : 64;
  std::vector<double> out(c.grasps.size());
  std::size_t n = 0;
  for (auto _ : st) {
    for (std::size_t k = 0; k < c.grasps.size(); k += stride) {
      std::size_t m = 1;
      while (m < batch_size && k + m < c.grasps.size() && c.grasps[k + m].type == c.grasps[k].type) ++m;
      ExpertBatch batch{c.grasps[k].type, &c.grasps[k], m, c.poses.data() + k * links};
      if (reference) expert.evaluateReference(batch, out.data() + k);
      else expert.evaluate(batch, out.data() + k);
      n += m;
      k += m - 1;
    }
    benchmark::DoNotOptimize(out.data());
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(n));
  std::size_t penetrating = 0;
  for (std::size_t k = 0; k < c.grasps.size(); k += stride) penetrating += out[k] < 0.0;
  st.counters["penetrating_share"] = static_cast<double>(penetrating) / static_cast<double>((c.grasps.size() + stride - 1) / stride);
}
// Preparing the collision expert for the scene (its nearest-feature grid), once per plan, on
// range(0) threads.
void collisionPrepare(benchmark::State& st) {
  PlanningScene scene = collisionBench().scene;
  scene.threads = static_cast<int>(st.range(0));
  const experts::CollisionExpert expert;
  for (auto _ : st) benchmark::DoNotOptimize(expert.prepare(scene));
}
ConfigurationModel configModel() {
  Rng rng(5);
  Eigen::VectorXd a(20), b(20);
  for (int i = 0; i < 20; ++i) a[i] = rng.uniform(-0.5, 0.5), b[i] = rng.uniform(-0.5, 0.5);
  std::vector<Eigen::VectorXd> k;
  std::vector<double> w;
  for (int j = 0; j < 1000; ++j) {
    const double g = -1.0 + 2.0 * j / 999.0;
    k.push_back((1 - g) * a + g * b);
    w.push_back(std::exp(-(k.back() - a).squaredNorm()));
  }
  return ConfigurationModel(k, w, 0.015708, a);
}
// The configuration density (Eq. 16) near its kernels: the fast path (mode 0: the runs of a
// learned model, ConfigurationModel::runCount), every kernel (1),
// and its gradient (2: ConfigurationModel::logDensityGradient), on the same configurations.
void configuration(benchmark::State& st, int mode) {
  const ConfigurationModel m = configModel();
  Rng rng(1);
  std::vector<Eigen::VectorXd> q;
  for (int i = 0; i < 256; ++i) {
    Eigen::VectorXd x = m.kernels()[rng.index(1000)];
    for (int j = 0; j < 20; ++j) x[j] += 0.015 * rng.normal();
    q.push_back(x);
  }
  std::vector<double> g(20);
  std::size_t i = 0;
  for (auto _ : st) {
    const Eigen::VectorXd& x = q[i++ & 255];
    if (mode == 2) {
      benchmark::DoNotOptimize(m.logDensityGradient(x.data(), g.data()));
      benchmark::DoNotOptimize(g.data());
    } else {
      benchmark::DoNotOptimize(mode == 1 ? m.logDensityReference(x) : m.logDensity(x));
    }
  }
}
void marginal(benchmark::State& st, bool reference) {
  Rng rng(9);
  std::vector<ContactKernel> ks(static_cast<std::size_t>(st.range(0)));
  for (auto& k : ks) k.r = Eigen::Vector2d(rng.normal(20, 10), rng.normal(0, 10)), k.weight = 1.0;
  KernelBandwidth bw;
  bw.sigma_r = Eigen::Vector2d(5, 5);
  const ContactModel m(0, "l", ks, bw);
  const Eigen::Vector2d r(15, 3);
  for (auto _ : st) benchmark::DoNotOptimize(reference ? m.logMarginalReference(r) : m.logMarginal(r));
}
// Alg. 1's draw u ~ M_i(u | r) with its weight M_i(r): the single-precision scratch pass (what
// buildQueryDensity uses), the double-precision pass, and the reference; 1000 kernels (a contact
// model of the shipped demonstrations has 890 on average), r drawn around them.
void conditional(benchmark::State& st, int mode) {
  Rng rng(9);
  std::vector<ContactKernel> ks(static_cast<std::size_t>(st.range(0)));
  for (auto& k : ks) {
    k.u = Pose(0.01 * rng.unitVector(), rng.uniformRotation());
    k.r = Eigen::Vector2d(rng.normal(20, 10), rng.normal(0, 10));
    k.weight = 0.5 + rng.uniform();
  }
  KernelBandwidth bw;
  bw.sigma_r = Eigen::Vector2d(5, 5);
  const ContactModel m(0, "l", ks, bw);
  std::vector<Eigen::Vector2d> rs;
  for (int i = 0; i < 256; ++i) rs.emplace_back(rng.normal(20, 15), rng.normal(0, 15));
  ContactModel::Scratch scratch;
  Rng draw(3);
  Pose u;
  double log_m = 0.0;
  std::size_t i = 0;
  for (auto _ : st) {
    const Eigen::Vector2d& r = rs[i++ & 255];
    if (mode == 2) benchmark::DoNotOptimize(m.sampleConditionalReference(r, draw, u));
    else benchmark::DoNotOptimize(m.sampleConditional(r, draw, u, 1.0, &log_m, mode == 0 ? &scratch : nullptr));
    benchmark::DoNotOptimize(log_m);
  }
}
// Forward kinematics of all links of the DLR-HIT II (Eq. 22).
void forwardKinematics(benchmark::State& st) {
  const auto hand = loadUrdfHand(defaultHandUrdfPath());
  const Eigen::VectorXd q = hand->clampAndCouple(Eigen::VectorXd::Constant(hand->description().numJoints(), 0.3));
  std::vector<Pose> out;
  Pose w(Vec3(0.1, 0.0, 0.1), Quat::Identity());
  for (auto _ : st) {
    hand->forwardKinematics(w, q, out);
    benchmark::DoNotOptimize(out.data());
  }
}
}  // namespace

BENCHMARK(forwardKinematics);
BENCHMARK_CAPTURE(queryDensity, index, false)
    ->Args({5000, 5, 0})->Args({5000, 8, 0})->Args({500, 8, 0})->Args({2000, 8, 0})->Args({20000, 8, 0});
BENCHMARK_CAPTURE(queryDensity, index_cap100, false)
    ->Args({500, 8, 100})->Args({2000, 8, 100})->Args({5000, 8, 100})->Args({20000, 8, 100});
BENCHMARK_CAPTURE(queryDensity, index_cap20, false)
    ->Args({500, 8, 20})->Args({2000, 8, 20})->Args({5000, 8, 20})->Args({20000, 8, 20});
BENCHMARK_CAPTURE(queryDensityReal, index, false);
BENCHMARK_CAPTURE(queryDensityReal, brute_force, true);
BENCHMARK_CAPTURE(queryDensityRealHood, gather, true)->Arg(0)->Arg(10)->Arg(30);
BENCHMARK_CAPTURE(queryDensityRealHood, in_hood, false)->Arg(0)->Arg(10)->Arg(30);
BENCHMARK(queryDensityRealBounded)->Args({4, 0})->Args({8, 0})->Args({16, 0})->Args({32, 0})->Args({8, 10})->Args({16, 10});
BENCHMARK_CAPTURE(queryDensity, brute_force, true)->Args({5000, 5, 0})->Args({5000, 8, 0});
BENCHMARK_CAPTURE(collisionExpert, grid, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(collisionExpert, brute_force, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(collisionExpert, point_sum_grid, false, true)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(collisionExpert, point_sum_brute_force, true, true)->Unit(benchmark::kMicrosecond);
BENCHMARK(collisionPrepare)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(configuration, ball_tree, 0);
BENCHMARK_CAPTURE(configuration, brute_force, 1);
BENCHMARK_CAPTURE(configuration, gradient, 2);
BENCHMARK(queryDensityRealGradient);
BENCHMARK_CAPTURE(marginal, fast, false)->Arg(1000);
BENCHMARK_CAPTURE(marginal, reference, true)->Arg(1000);
BENCHMARK_CAPTURE(conditional, single_precision, 0)->Arg(1000);
BENCHMARK_CAPTURE(conditional, double_precision, 1)->Arg(1000);
BENCHMARK_CAPTURE(conditional, reference, 2)->Arg(1000);
