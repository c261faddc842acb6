// poegrasp bench: the performance benchmark of issue 7 (docs/performance.md). On fixed inputs
// (the five shipped demonstrations, learned in-process, and a seeded 1- or 7-view scan of the YCB
// mug) it times the query densities and the optimisation of a preset, counts evaluations of
// Eq. 23, reports peak memory, and runs the brute-force reference evaluator on a sample of the
// same kind of evaluations (speed ratio, largest difference, top-10 ranking). --sweep prints the
// time per evaluation over candidates x K_Q.
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/inference/plan_session.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/math/statistics.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp::app {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
double peakMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is KiB on Linux
}
struct BenchArgs {
  std::string preset = "one-view", object, model;
  bool json = false, sweep = false, scaling = false;
  int threads = 2, runs = 1, reference_sample = 1000;
  std::uint64_t seed = 1;
  std::vector<std::string> overrides;
};

// The reference comparison: the same seeded candidates evaluated by the fast experts and by
// every expert's brute-force reference (Objective::evaluateSelectionReference).
nlohmann::json referenceCheck(const Planner& planner, const PlanningScene& scene, int n, std::uint64_t seed) {
  const Objective objective(scene, planner.experts(), planner.options().objective);
  std::vector<Grasp> fast = planner.seedGrasps(scene, n, seed);
  std::vector<Grasp> ref = fast;
  auto t = Clock::now();
  objective.evaluateSelection(fast);
  const double tf = since(t);
  t = Clock::now();
  objective.evaluateSelectionReference(ref);
  const double tr = since(t);
  double max_rel = 0.0, max_abs = 0.0;
  std::vector<double> abs_diff;  // its median and 95th percentile tell an approximation's typical error
  for (std::size_t i = 0; i < fast.size(); ++i) {
    const double a = fast[i].log_normalised, b = ref[i].log_normalised;
    abs_diff.push_back(std::abs(a - b));
    max_abs = std::max(max_abs, std::abs(a - b));
    max_rel = std::max(max_rel, std::abs(a - b) / std::max(1.0, std::abs(b)));
  }
  auto rank = [](std::vector<Grasp> g) {
    std::stable_sort(g.begin(), g.end(), [](const Grasp& a, const Grasp& b) {
      return a.log_normalised != b.log_normalised ? a.log_normalised > b.log_normalised : a.id < b.id;
    });
    std::vector<std::uint64_t> ids;
    for (std::size_t i = 0; i < std::min<std::size_t>(10, g.size()); ++i) ids.push_back(g[i].id);
    return ids;
  };
  const std::size_t m = fast.size();
  return {{"candidates", m},
          {"fast_us_per_eval", 1e6 * tf / static_cast<double>(m)},
          {"reference_us_per_eval", 1e6 * tr / static_cast<double>(m)},
          {"speed_ratio", tr / std::max(1e-12, tf)},
          {"max_abs_diff", max_abs},
          {"median_abs_diff", median(abs_diff)},
          {"p95_abs_diff", nearestRankPercentile(abs_diff, 0.95)},
          {"max_rel_diff", max_rel},
          {"same_top10", rank(fast) == rank(ref)}};
}

void setupBench(CLI::App& root) {
  auto* c = root.add_subcommand("bench", "Performance benchmark of planning (docs/performance.md)");
  auto a = std::make_shared<BenchArgs>();
  c->add_option("--preset", a->preset, "Preset: one-view or seven-views");
  c->add_option("--object", a->object, "Object directory (default: the shared YCB 025_mug)");
  c->add_option("--model", a->model, "Model file (default: learn the five shipped demonstrations)");
  c->add_option("--set", a->overrides, "Override a parameter: NAME.params.KEY=VALUE (repeatable)");
  c->add_option("--threads", a->threads, "Worker threads")->check(CLI::Range(1, 256));
  c->add_option("--runs", a->runs, "Timed planning runs (the median is reported)")->check(CLI::Range(1, 100));
  c->add_option("--reference-sample", a->reference_sample, "Candidates checked against the reference")
      ->check(CLI::Range(10, 1000000));
  c->add_option("--seed", a->seed, "Random seed");
  c->add_flag("--json", a->json, "Print one JSON object instead of text");
  c->add_flag("--sweep", a->sweep, "Time per evaluation over candidates x K_Q (no planning run)");
  c->add_flag("--scaling", a->scaling,
              "1 thread against --threads: --runs plans of each, alternated; the ratio of the median totals and "
              "whether the grasps are identical")
      ->excludes("--sweep");
  c->callback([a] {
    const PluginHost host = makePluginHost();
    PlanRequest r;
    r.preset = a->preset;
    r.overrides = a->overrides;
    r.threads = a->threads;
    r.seed = a->seed;
    const PlanSetup setup = setupPlanner(r, host);
    const Planner& planner = *setup.planner;
    // Fixed inputs.
    std::shared_ptr<const ModelFile> model;
    if (!a->model.empty()) {
      model = std::make_shared<const ModelFile>(loadModel(a->model));
    } else {
      std::vector<Demonstration> demos;
      for (const auto& p : shippedDemonstrationPaths())
        demos.push_back(loadDemonstration(p, planner.hand().description().numJoints()));
      model = std::make_shared<const ModelFile>(learnModel(planner.hand(), demos, LearningOptions{}, FeatureOptions{}));
    }
    checkModelHand(*model, planner.hand(), a->model.empty() ? "shipped" : a->model);
    const std::string object = a->object.empty() ? std::string(POEGRASP_SOURCE_DIR) + "/../shared/data/objects/ycb/025_mug" : a->object;
    ScanOptions so;
    so.views = a->preset == "seven-views" ? 7 : 1;
    const ScanResult scan = scanMesh(loadObjectDir(object).mesh, 0.0, so, a->seed);
    const FeatureCloud features = computeFeatures(scan.cloud, r.features, a->seed);
    nlohmann::json out;
    out["preset"] = a->preset;
    out["object"] = object;
    out["threads"] = a->threads;
    out["features"] = features.size();
    if (a->sweep) {
      // Time per evaluation of Eq. 23 (FK + contact + configuration experts) over candidates x
      // K_Q, the planner's other options unchanged.
      nlohmann::json rows = nlohmann::json::array();
      for (int kq : {500, 1000, 2000, 5000, 10000, 20000}) {
        PlannerOptions po = planner.options();
        po.query.num_kernels = kq;
        const Planner p(planner.handPtr(), planner.experts(), {}, po);
        const PlanningScene scene = p.buildScene(model, features, a->seed);
        const Objective objective(scene, p.experts(), po.objective);
        for (int n : {1000, 5000, 10000, 50000}) {
          std::vector<Grasp> g = p.seedGrasps(scene, n, a->seed);
          std::vector<double> ts;
          for (int rep = 0; rep < 3; ++rep) {
            const auto t = Clock::now();
            objective.evaluateLikelihood(g);
            ts.push_back(since(t));
          }
          const double us = 1e6 * median(ts) / static_cast<double>(g.size());
          rows.push_back({{"K_Q", kq}, {"candidates", g.size()}, {"us_per_eval", us}});
          if (!a->json) std::printf("K_Q %6d  candidates %6zu  %8.3f us/eval (wall, %d threads)\n", kq, g.size(), us, a->threads);
        }
      }
      out["sweep"] = rows;
      if (a->json) std::printf("%s\n", out.dump(2).c_str());
      return;
    }
    if (a->scaling) {
      // Issue 7's thread target: the same plan on 1 thread and on --threads, alternated so that
      // a machine's drift affects both alike; the grasps must be the same bit for bit.
      PlanRequest r1 = r;
      r1.threads = 1;
      const PlanSetup one = setupPlanner(r1, host);
      auto same = [](const PlanResult& x, const PlanResult& y) {
        if (x.grasps.size() != y.grasps.size()) return false;
        for (std::size_t i = 0; i < x.grasps.size(); ++i) {
          const Grasp &g = x.grasps[i].grasp, &h = y.grasps[i].grasp;
          if (g.id != h.id || g.type != h.type || g.wrist.p != h.wrist.p || g.wrist.q.coeffs() != h.wrist.q.coeffs() ||
              g.joints != h.joints || g.log_normalised != h.log_normalised)
            return false;
        }
        return true;
      };
      std::vector<double> t1, tn, pairs;
      bool identical = true;
      for (int run = 0; run < a->runs; ++run) {
        const PlanResult x = one.planner->plan(model, features, a->seed);
        const PlanResult y = planner.plan(model, features, a->seed);
        identical = identical && same(x, y);
        t1.push_back(x.seconds_query + x.seconds_optimisation);
        tn.push_back(y.seconds_query + y.seconds_optimisation);
        pairs.push_back(t1.back() / std::max(1e-12, tn.back()));
        if (!a->json)
          std::printf("run %d: 1 thread %.3f s, %d threads %.3f s (x%.2f)\n", run + 1, t1.back(), a->threads, tn.back(),
                      pairs.back());
      }
      const double ratio = median(t1) / std::max(1e-12, median(tn));
      out["scaling"] = {{"runs", a->runs},           {"seconds_total_1_thread", t1}, {"seconds_total_n_threads", tn},
                        {"median_1_thread", median(t1)}, {"median_n_threads", median(tn)}, {"ratio_of_medians", ratio},
                        {"ratio_per_pair", pairs},   {"identical_grasps", identical}};
      if (a->json) {
        std::printf("%s\n", out.dump(2).c_str());
      } else {
        std::printf("preset %s: median total 1 thread %.3f s, %d threads %.3f s: x%.2f (median pair x%.2f); grasps identical: %s\n",
                    a->preset.c_str(), median(t1), a->threads, median(tn), ratio, median(pairs), identical ? "yes" : "NO");
      }
      return;
    }
    std::vector<double> tq, to, tt, eps;
    std::vector<Grasp> top10;  // the first run's ten best, re-evaluated by the reference below
    std::size_t evals = 0, collision_evals = 0;
    for (int run = 0; run < a->runs; ++run) {
      const PlanResult res = planner.plan(model, features, a->seed);
      evals = 0;
      collision_evals = 0;
      for (const auto& s : res.stages) {
        evals += s.evaluations;
        collision_evals += s.collision_evaluations;
      }
      tq.push_back(res.seconds_query);
      to.push_back(res.seconds_optimisation);
      tt.push_back(res.seconds_query + res.seconds_optimisation);
      eps.push_back(static_cast<double>(evals) / std::max(1e-12, res.seconds_optimisation));
      if (run == 0 && !res.grasps.empty()) out["best_log_normalised"] = res.grasps.front().grasp.log_normalised;
      if (run == 0) {
        std::vector<double> top;
        for (std::size_t i = 0; i < std::min<std::size_t>(10, res.grasps.size()); ++i) {
          top.push_back(res.grasps[i].grasp.log_normalised);
          top10.push_back(res.grasps[i].grasp);
        }
        out["median_top10_log_normalised"] = median(top);
      }
    }
    out["runs"] = a->runs;
    out["seconds_query"] = median(tq);
    out["seconds_optimisation"] = median(to);
    out["seconds_total"] = median(tt);
    out["seconds_total_all_runs"] = tt;
    // The first run is what a single `poegrasp plan` sees: its memory is new to the process
    // (page faults) and its caches cold, so its query densities take ~1.5 times the median.
    out["seconds_query_all_runs"] = tq;
    out["evaluations"] = evals;
    out["collision_evaluations"] = collision_evals;
    out["evaluations_per_second"] = median(eps);
    out["peak_memory_mib"] = peakMiB();
    const PlanningScene scene = planner.buildScene(model, features, a->seed);
    out["reference"] = referenceCheck(planner, scene, a->reference_sample, a->seed ^ 0x2545F4914F6CDD1DULL);
    {
      // The plan's ten best by the exact reference: what an approximate evaluator (a contact
      // expert's max_leaves) costs in quality, on the grasps that matter.
      const Objective objective(scene, planner.experts(), planner.options().objective);
      objective.evaluateSelectionReference(top10);
      std::vector<double> v;
      for (const Grasp& g : top10) v.push_back(g.log_normalised);
      out["median_top10_log_normalised_reference"] = median(v);
    }
    if (a->json) {
      std::printf("%s\n", out.dump(2).c_str());
      return;
    }
    const auto& ref = out["reference"];
    std::printf("preset %s, %zu features, %d threads, median of %d run(s)\n", a->preset.c_str(), features.size(),
                a->threads, a->runs);
    std::printf("query densities   %8.3f s\noptimisation      %8.3f s\ntotal             %8.3f s\n", median(tq), median(to),
                median(tt));
    if (a->runs > 1)
      std::printf("first run         %8.3f s query densities, %.3f s total (new memory, cold caches)\n", tq.front(),
                  tt.front());
    std::printf("evaluations       %zu (%.0f per second); collision expert at selection steps: %zu\n", evals, median(eps),
                collision_evals);
    std::printf("top-10 median     %.3f (Eq. 26; by the reference evaluator %.3f)\n",
                out.value("median_top10_log_normalised", 0.0), out["median_top10_log_normalised_reference"].get<double>());
    std::printf("peak memory       %.0f MiB\n", peakMiB());
    std::printf("reference check   %zu candidates: fast %.2f us, reference %.2f us per evaluation (x%.1f), max rel diff %.3g, same top-10: %s\n",
                ref["candidates"].get<std::size_t>(), ref["fast_us_per_eval"].get<double>(),
                ref["reference_us_per_eval"].get<double>(), ref["speed_ratio"].get<double>(),
                ref["max_rel_diff"].get<double>(), ref["same_top10"].get<bool>() ? "yes" : "NO");
    std::printf("                  absolute diff median %.3g, 95th percentile %.3g, max %.3g\n",
                ref["median_abs_diff"].get<double>(), ref["p95_abs_diff"].get<double>(),
                ref["max_abs_diff"].get<double>());
  });
}
POEGRASP_COMMAND(setupBench);

}  // namespace
}  // namespace poegrasp::app
