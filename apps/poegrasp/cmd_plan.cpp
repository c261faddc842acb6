// poegrasp plan: ranked grasps of every learned type for a new object's cloud (Sec. 4).
#include <cstdio>
#include <iostream>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/cloud/cloud_checks.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/inference/plan_session.hpp"

namespace poegrasp::app {

/// One line per grasp: rank, type, normalised log-likelihood, terms, wrist position.
void printGraspSummary(const GraspsFile& f, std::size_t top) {
  for (std::size_t i = 0; i < std::min(top, f.grasps.size()); ++i) {
    const PlannedGrasp& p = f.grasps[i];
    const Grasp& g = p.grasp;
    std::printf("#%zu %-18s log||L|| %9.2f  contact %9.2f  config %8.2f  collision %7.2f  wrist (%.3f, %.3f, %.3f) m\n",
                i + 1, p.type_name.c_str(), g.log_normalised, g.log_contact, g.log_configuration, g.log_collision,
                g.wrist.p.x(), g.wrist.p.y(), g.wrist.p.z());
  }
}

namespace {

void setupPlan(CLI::App& root) {
  auto* c = root.add_subcommand("plan", "Plan ranked grasps for an object's point cloud (Sec. 4)");
  struct Args {
    std::string model, cloud, out, preset = "one-view", config, planner = "planner";
    std::vector<std::string> overrides;
    std::uint64_t seed = 1;
    int threads = 0;
    std::size_t top = 5;
  };
  auto a = std::make_shared<Args>();
  c->add_option("--model", a->model, "Model file (poegrasp learn)")->required();
  c->add_option("--cloud", a->cloud, "Object point cloud (.pcd or .ply), world frame, table at z = 0")->required();
  c->add_option("--preset", a->preset, "Table 1 parameterisation: one-view or seven-views");
  c->add_option("--config", a->config, "Config graph file (replaces the preset)");
  c->add_option("--set", a->overrides, "Override a parameter: NAME.params.KEY=VALUE (repeatable)");
  c->add_option("--planner", a->planner, "Name of the planner component in the graph");
  c->add_option("--seed", a->seed, "Random seed (same seed, same grasps)");
  c->add_option("--threads", a->threads, "Worker threads (default: the config's; results do not depend on it)")
      ->check(CLI::Range(1, 256));
  c->add_option("--top", a->top, "Grasps summarised on stdout");
  c->add_option("--out", a->out, "Grasps file to write (JSON)")->required();
  c->callback([a] {
    checkOutputWritable(a->out);
    const PluginHost host = makePluginHost();
    PlanRequest r;
    r.preset = a->preset;
    r.config = a->config;
    r.overrides = a->overrides;
    r.planner = a->planner;
    r.seed = a->seed;
    if (a->threads > 0) r.threads = a->threads;
    // Ctrl-C is honoured between stages (interrupt.hpp); nothing is written before the last one,
    // so an interrupted plan leaves the previous grasps file, if any, untouched.
    const PlanSetup setup = setupPlanner(r, host);
    interrupt::throwIfRequested();
    auto model = std::make_shared<const ModelFile>(loadModel(a->model));
    interrupt::throwIfRequested();
    CloudReadInfo info;
    PointCloud cloud = loadPointCloud(a->cloud, &info);
    if (info.skipped_nonfinite) log::info(a->cloud + ": skipped " + std::to_string(info.skipped_nonfinite) + " NaN/Inf points");
    checkCloud(cloud, a->cloud);
    cloud = limitCloudSize(std::move(cloud), a->cloud);
    interrupt::throwIfRequested();
    const GraspsFile f = runPlan(setup, model, a->model, cloud, a->cloud, r);
    interrupt::throwIfRequested();
    saveGrasps(a->out, f);
    log::info("query densities " + std::to_string(f.seconds_query) + " s, optimisation " +
              std::to_string(f.seconds_optimisation) + " s; " + std::to_string(f.candidates_final) + " final candidates, " +
              std::to_string(f.candidates_collision_free) + " clear of the table, " + std::to_string(f.grasps.size()) +
              " after merging near-duplicates; wrote " + a->out);
    printGraspSummary(f, a->top);
  });
}
POEGRASP_COMMAND(setupPlan);

}  // namespace
}  // namespace poegrasp::app
