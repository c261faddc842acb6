#include "poegrasp/inference/plan_session.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>

#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/core/log.hpp"

namespace poegrasp {

namespace fs = std::filesystem;

std::vector<std::string> presetNames() { return {"one-view", "seven-views"}; }

std::string presetPath(const std::string& name) {
  for (const auto& n : presetNames())
    if (n == name) return (fs::path(POEGRASP_SOURCE_DIR) / "plugins" / "planner" / "presets" / (name + ".yaml")).string();
  throw InputError("unknown preset '" + name + "' (known: one-view, seven-views)");
}

PlanSetup setupPlanner(const PlanRequest& r, const PluginHost& host) {
  std::vector<std::string> overrides = r.overrides;
  if (r.threads) overrides.push_back(r.planner + ".params.threads=" + std::to_string(*r.threads));
  PlanSetup s;
  s.config_source = r.config.empty() ? presetPath(r.preset) : r.config;
  const ComponentGraph graph = ComponentGraph::loadFile(s.config_source, host, overrides);
  if (!graph.has(r.planner))
    throw InputError(s.config_source + ": no component named '" + r.planner + "' (the planner; choose it with --planner)");
  s.planner = graph.instantiateAs<Planner>(r.planner);
  s.config_yaml = graph.toYaml();
  return s;
}

void readScanSidecar(const std::string& cloud_path, GraspsFile& out) {
  const std::string side = cloud_path + ".json";
  std::error_code ec;
  if (!fs::exists(side, ec)) return;
  try {
    const auto j = nlohmann::json::parse(readFile(side));
    if (j.contains("object_pose")) {
      const auto p = j["object_pose"]["position"].get<std::vector<double>>();
      const auto q = j["object_pose"]["quaternion_wxyz"].get<std::vector<double>>();
      out.object_pose = Pose(Vec3(p.at(0), p.at(1), p.at(2)), Quat(q.at(0), q.at(1), q.at(2), q.at(3)).normalized());
    }
    out.object_path = j.value("object", "");
  } catch (const std::exception& e) {
    throw InputError(side + ": unreadable scan sidecar (" + e.what() + ")");
  }
}

GraspsFile runPlan(const PlanSetup& setup, std::shared_ptr<const ModelFile> model, const std::string& model_path,
                   const PointCloud& cloud, const std::string& cloud_path, const PlanRequest& r) {
  const Hand& hand = setup.planner->hand();
  checkModelHand(*model, hand, model_path);
  FeatureStats stats;
  const FeatureCloud features = computeFeatures(cloud, r.features, r.seed, &stats);
  log::info("features: " + stats.brief());
  // Ctrl-C between stages; the planner's own loops do not poll yet (docs/robustness.md).
  interrupt::throwIfRequested();
  const PlanResult result = setup.planner->plan(model, features, r.seed);
  GraspsFile f;
  f.hand = hand.description().name;
  for (const auto& j : hand.description().joints) f.joint_names.push_back(j.name);
  f.seed = r.seed;
  f.threads = setup.planner->options().objective.threads;
  f.model_path = model_path;
  f.cloud_path = cloud_path;
  f.preset = r.config.empty() ? r.preset : "";
  f.config_yaml = setup.config_yaml;
  readScanSidecar(cloud_path, f);
  f.seconds_query = result.seconds_query;
  f.seconds_optimisation = result.seconds_optimisation;
  f.seconds_total = result.seconds_total;
  f.candidates_final = result.candidates_final;
  f.candidates_collision_free = result.candidates_collision_free;
  f.stages = result.stages;
  for (const auto& t : model->types) f.type_names.push_back(t.name);
  f.density_weight_sums = result.density_weight_sums;
  f.seeds_per_type = result.seeds_per_type;
  f.grasps = result.grasps;
  return f;
}

}  // namespace poegrasp
