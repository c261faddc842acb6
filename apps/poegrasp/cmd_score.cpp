// poegrasp score: the saved grasps of a plan, evaluated by every expert of a config graph, one
// column per expert. Compares experts on the same grasps (an expert added, a weight changed)
// without planning again. With --links, also each contact link's query density value log Q_i
// (Eq. 21) at the grasp, and whether it is at the density's floor (no kernel within the cut-off):
// which links a grasp places on matching surface and which it leaves off.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/cloud/cloud_checks.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/inference/plan_session.hpp"
#include "poegrasp/inference/query_density.hpp"

namespace poegrasp::app {
namespace {

const char* termName(ExpertTerm t) {
  switch (t) {
    case ExpertTerm::Contact: return "contact";
    case ExpertTerm::Configuration: return "configuration";
    case ExpertTerm::Collision: return "collision";
  }
  return "?";
}

// The experts' component names, from the planner's `experts` list ("@name"); "expert<i>" where
// the graph does not say.
std::vector<std::string> expertNames(const std::string& yaml, const std::string& planner, std::size_t n) {
  std::vector<std::string> names;
  try {
    const YAML::Node list = YAML::Load(yaml)["components"][planner]["params"]["experts"];
    if (list && list.IsSequence())
      for (const auto& e : list) {
        std::string s = e.as<std::string>();
        names.push_back(!s.empty() && s[0] == '@' ? s.substr(1) : s);
      }
  } catch (const YAML::Exception&) {
    names.clear();
  }
  if (names.size() != n) {
    names.clear();
    for (std::size_t i = 0; i < n; ++i) names.push_back("expert" + std::to_string(i));
  }
  return names;
}

void setupScore(CLI::App& root) {
  auto* c = root.add_subcommand("score", "Evaluate saved grasps with every expert of a config graph, one column each");
  struct Args {
    std::string grasps, model, cloud, preset = "one-view", config, planner = "planner";
    std::vector<std::string> overrides;
    std::size_t top = 10;
    bool json = false, links = false;
  };
  auto a = std::make_shared<Args>();
  c->add_option("--grasps", a->grasps, "Grasps file (poegrasp plan)")->required();
  c->add_option("--model", a->model, "Model file (default: the one the grasps file names)");
  c->add_option("--cloud", a->cloud, "Point cloud (default: the one the grasps file names)");
  auto* preset = c->add_option("--preset", a->preset,
                               "Table 1 parameterisation whose experts score: one-view or seven-views (default: the grasps "
                               "file's preset, else one-view)");
  c->add_option("--config", a->config, "Config graph file (replaces the preset)");
  c->add_option("--set", a->overrides, "Override a parameter: NAME.params.KEY=VALUE (repeatable)");
  c->add_option("--planner", a->planner, "Name of the planner component in the graph");
  c->add_option("--top", a->top, "Grasps scored, best first (0: all)");
  c->add_flag("--json", a->json, "Print the scores as JSON");
  c->add_flag("--links", a->links,
              "Also each contact link's log Q_i (Eq. 21) at the grasp, and whether it is at the floor (no kernel within the "
              "cut-off)");
  c->callback([a, preset] {
    const GraspsFile file = loadGrasps(a->grasps);
    if (a->config.empty() && preset->count() == 0 && !file.preset.empty()) a->preset = file.preset;
    const std::string model_path = a->model.empty() ? file.model_path : a->model;
    const std::string cloud_path = a->cloud.empty() ? file.cloud_path : a->cloud;
    if (model_path.empty()) throw InputError(a->grasps + ": names no model file; give --model");
    if (cloud_path.empty()) throw InputError(a->grasps + ": names no cloud file; give --cloud");
    const PluginHost host = makePluginHost();
    PlanRequest r;
    r.preset = a->preset;
    r.config = a->config;
    r.overrides = a->overrides;
    r.planner = a->planner;
    r.seed = file.seed;
    const PlanSetup setup = setupPlanner(r, host);
    const Planner& planner = *setup.planner;
    auto model = std::make_shared<const ModelFile>(loadModel(model_path));
    checkModelHand(*model, planner.hand(), model_path);
    if (file.type_names.size() != model->types.size())
      throw InputError(a->grasps + ": " + std::to_string(file.type_names.size()) + " grasp types, the model " + model_path + " has " +
                       std::to_string(model->types.size()));
    for (std::size_t t = 0; t < model->types.size(); ++t)
      if (file.type_names[t] != model->types[t].name)
        throw InputError(a->grasps + ": grasp type " + std::to_string(t) + " is '" + file.type_names[t] + "', the model's is '" +
                         model->types[t].name + "'");
    PointCloud cloud = loadPointCloud(cloud_path);
    checkCloud(cloud, cloud_path);
    cloud = limitCloudSize(std::move(cloud), cloud_path);
    const FeatureCloud features = computeFeatures(cloud, r.features, file.seed);
    const PlanningScene scene = planner.buildScene(model, features, file.seed);
    const auto& experts = planner.experts();
    const std::vector<std::string> names = expertNames(setup.config_yaml, a->planner, experts.size());
    std::vector<std::shared_ptr<const PreparedExpert>> prepared;
    for (const auto& e : experts) prepared.push_back(e->prepare(scene));
    const std::size_t n = a->top == 0 ? file.grasps.size() : std::min(a->top, file.grasps.size());
    const int joints = planner.hand().description().numJoints();
    nlohmann::json rows = nlohmann::json::array();
    if (!a->json) {
      std::printf("%-5s %-20s %12s", "rank", "type", "log||L|| (file)");
      for (std::size_t e = 0; e < experts.size(); ++e) std::printf("  %s (%s)", names[e].c_str(), termName(experts[e]->term()));
      std::printf("\n");
    }
    std::vector<Pose> poses;
    for (std::size_t i = 0; i < n; ++i) {
      const PlannedGrasp& p = file.grasps[i];
      if (p.grasp.joints.size() != joints)
        throw InputError(a->grasps + ": grasp " + std::to_string(i + 1) + " has " + std::to_string(p.grasp.joints.size()) +
                         " joints, the hand " + std::to_string(joints));
      planner.hand().forwardKinematics(p.grasp.wrist, p.grasp.joints, poses);
      const ExpertBatch batch{p.grasp.type, &p.grasp, 1, poses.data(), nullptr, 0};
      nlohmann::json row{{"rank", i + 1}, {"type", p.type_name}, {"log_normalised_file", p.grasp.log_normalised}};
      nlohmann::json values = nlohmann::json::object();
      if (!a->json) std::printf("%-5zu %-20s %12.3f", i + 1, p.type_name.c_str(), p.grasp.log_normalised);
      for (std::size_t e = 0; e < experts.size(); ++e) {
        double v = 0.0;
        prepared[e]->evaluate(batch, &v);
        values[names[e]] = v;
        if (!a->json) std::printf("  %*.3f", static_cast<int>(names[e].size() + std::string(termName(experts[e]->term())).size() + 3), v);
      }
      if (!a->json) std::printf("\n");
      row["experts"] = values;
      if (a->links) {
        // The exact search, as the contact expert's default (no cap, no weighting by match): the
        // values sum, in this order, to its column.
        const auto& dens = scene.densities[static_cast<std::size_t>(p.grasp.type)];
        const auto& links = planner.hand().description().links;
        nlohmann::json per = nlohmann::json::array();
        if (!a->json) std::printf("      ");
        for (const QueryDensity& q : dens) {
          const double v = q.logDensity(poses[static_cast<std::size_t>(q.link())]);
          const bool floor = v <= q.floorLog();
          const std::string& name = links[static_cast<std::size_t>(q.link())].name;
          per.push_back({{"link", name}, {"log_q", v}, {"floor", q.floorLog()}, {"at_floor", floor}});
          if (!a->json) std::printf(" %s %.2f%s", name.c_str(), v, floor ? " (floor)" : "");
        }
        if (!a->json) std::printf("\n");
        row["links"] = per;
      }
      rows.push_back(row);
    }
    if (a->json) {
      nlohmann::json out{{"grasps", a->grasps}, {"model", model_path}, {"cloud", cloud_path}, {"config", setup.config_source}};
      nlohmann::json terms = nlohmann::json::object();
      for (std::size_t e = 0; e < experts.size(); ++e) terms[names[e]] = termName(experts[e]->term());
      out["terms"] = terms;
      out["scores"] = rows;
      std::printf("%s\n", out.dump(2).c_str());
    }
  });
}
POEGRASP_COMMAND(setupScore);

}  // namespace
}  // namespace poegrasp::app
