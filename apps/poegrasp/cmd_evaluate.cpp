// poegrasp evaluate: the benchmark of the paper's experiment in simulation (docs/evaluation.md):
// scan, plan and execute every object with every configuration, and write the report.
// Exit 0 whatever the success rates; 2 for bad input; 130 after Ctrl-C (the report of the
// finished trials is written first; --resume continues).
#include <cstdio>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/evaluation/evaluation.hpp"

namespace poegrasp::app {
namespace {

std::string quoteArg(const std::string& a) {
  if (!a.empty() && a.find_first_of(" \t\"'$\\") == std::string::npos) return a;
  std::string o = "'";
  for (char c : a) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

void setupEvaluate(CLI::App& root) {
  auto* c = root.add_subcommand("evaluate", "Benchmark: scan, plan and execute every object; write a report (docs/evaluation.md)");
  struct Args {
    std::vector<std::string> objects, configs, overrides;
    int views = 0, seeds = 1, first_seed = 1, threads = 0, workers = 0;
    std::string model, out, hand, driver = "mujoco_driver";
    bool resume = false, ablations = false, no_ablations = false, no_pictures = false, save_grasps = false;
  };
  auto a = std::make_shared<Args>();
  c->add_option("--objects", a->objects,
                "Object directories, directories of them (expanded), or bare mesh files (.stl/.obj/.ply)")
      ->required();
  c->add_option("--views", a->views, "Condition: 1 or 7 camera views (presets one-view / seven-views)")->required();
  c->add_option("--seeds", a->seeds, "N seeds per object: 1..N, or FIRST..FIRST+N-1 with --first-seed")
      ->check(CLI::Range(1, 1000));
  c->add_option("--first-seed", a->first_seed,
                "The first seed (default 1): a trial depends only on its seed and object, so runs can be split or extended")
      ->check(CLI::Range(1, 1000000));
  c->add_option("--model", a->model, "Model file (default: learn the shipped demonstrations into REPORT_DIR/model.json)");
  c->add_option("--config", a->configs, "NAME=GRAPH.yaml: a planner configuration to run side by side (repeatable)");
  c->add_option("--set", a->overrides,
                "Override NAME.params.KEY=VALUE in every configuration (driver.params.* goes to the driver)");
  c->add_flag("--ablations", a->ablations, "Add the ablations and the friction row (default without --config)");
  c->add_flag("--no-ablations", a->no_ablations, "Run only the condition's preset or the --config graphs");
  c->add_option("--threads", a->threads, "Planner threads (results do not depend on it)")->check(CLI::Range(1, 256));
  c->add_option("--workers", a->workers, "Concurrent executions (default: --threads, else 1)")->check(CLI::Range(1, 256));
  c->add_flag("--resume", a->resume, "Keep finished trials stored in REPORT_DIR/results.jsonl and run only the rest");
  c->add_flag("--no-pictures", a->no_pictures, "Do not draw the first-choice grasps");
  c->add_flag("--save-grasps", a->save_grasps,
              "Write every plan to REPORT_DIR/grasps/CONFIG/INDEX_OBJECT_sSEED.json (replay with poegrasp execute)");
  c->add_option("--hand", a->hand, "The driver's hand URDF (default: the DLR-HIT II)");
  c->add_option("--driver", a->driver, "Hand driver plugin class");
  c->add_option("--out", a->out, "Report directory")->required();
  c->callback([a] {
    if (a->ablations && a->no_ablations) throw InputError("evaluate: give --ablations or --no-ablations, not both");
    interrupt::install();
    eval::EvalOptions o;
    o.objects = a->objects;
    o.views = a->views;
    o.seeds = a->seeds;
    o.first_seed = a->first_seed;
    o.model_path = a->model;
    std::vector<std::pair<std::string, std::string>> user;
    for (const auto& s : a->configs) user.push_back(eval::parseConfigArgument(s));
    const bool ablations = a->ablations || (!a->no_ablations && user.empty());
    o.configurations = eval::makeConfigurations(a->views, user, ablations, a->overrides);
    if (a->threads > 0) o.threads = a->threads;
    o.workers = a->workers;
    o.resume = a->resume;
    o.pictures = !a->no_pictures;
    o.save_grasps = a->save_grasps;
    o.out_dir = a->out;
    o.hand_urdf = a->hand;
    o.driver_class = a->driver;
    o.command_line = "poegrasp evaluate";
    for (const auto& s : a->objects) o.command_line += " --objects " + quoteArg(s);
    o.command_line += " --views " + std::to_string(a->views) + " --seeds " + std::to_string(a->seeds);
    if (a->first_seed != 1) o.command_line += " --first-seed " + std::to_string(a->first_seed);
    if (!a->model.empty()) o.command_line += " --model " + quoteArg(a->model);
    for (const auto& s : a->configs) o.command_line += " --config " + quoteArg(s);
    for (const auto& s : a->overrides) o.command_line += " --set " + quoteArg(s);
    if (a->ablations) o.command_line += " --ablations";
    if (a->no_ablations) o.command_line += " --no-ablations";
    if (a->threads > 0) o.command_line += " --threads " + std::to_string(a->threads);
    if (a->workers > 0) o.command_line += " --workers " + std::to_string(a->workers);
    if (a->no_pictures) o.command_line += " --no-pictures";
    if (a->save_grasps) o.command_line += " --save-grasps";
    if (!a->hand.empty()) o.command_line += " --hand " + quoteArg(a->hand);
    if (a->driver != "mujoco_driver") o.command_line += " --driver " + quoteArg(a->driver);
    o.command_line += " --out " + quoteArg(a->out);
    const PluginHost host = makePluginHost();
    const eval::EvalResult r = eval::runEvaluation(o, host);
    for (const auto& s : r.summaries) {
      std::printf("%-18s first choice %d/%d", s.configuration.c_str(), s.first_success, s.trials);
      if (s.trials) std::printf(" = %.1f %%", 100.0 * s.first_success / s.trials);
      std::printf(", 1st or 2nd %d/%d, disturbance %d/%d\n", s.either_success, s.trials, s.disturbance_success, s.trials);
    }
    std::printf("report: %s (%zu of %zu trials, %.1f s)\n", r.report_md.c_str(), r.records.size(), r.trials_total,
                r.wall_seconds);
    if (r.interrupted) throw Interrupted();
  });
}
POEGRASP_COMMAND(setupEvaluate);

}  // namespace
}  // namespace poegrasp::app
