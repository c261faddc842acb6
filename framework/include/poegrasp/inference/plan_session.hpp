// One planning run as the CLI and the benchmarks do it: a config graph (a preset or the user's)
// with overrides, the planner component it names, a model file and a cloud; the result written
// as a grasps file carrying the resolved config, the seed and the timings.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/plugin/host.hpp"

namespace poegrasp {

/// Path of a shipped preset ("one-view", "seven-views"); InputError listing them if unknown.
std::string presetPath(const std::string& name);
std::vector<std::string> presetNames();

struct PlanRequest {
  std::string preset = "one-view";   ///< used when config is empty
  std::string config;                ///< a config graph file (replaces the preset)
  std::vector<std::string> overrides;  ///< "name.params.key=value"
  std::string planner = "planner";   ///< the planner component's name in the graph
  std::optional<int> threads;        ///< overrides <planner>.params.threads
  std::uint64_t seed = 1;
  FeatureOptions features;
};

/// Builds the planner from the graph (threads override applied), checks the model's hand.
struct PlanSetup {
  std::shared_ptr<const Planner> planner;
  std::string config_yaml;  ///< the resolved graph
  std::string config_source;
};
PlanSetup setupPlanner(const PlanRequest& request, const PluginHost& host);

/// The object pose and path from a scan's sidecar (<cloud>.json), if there is one.
void readScanSidecar(const std::string& cloud_path, GraspsFile& out);

/// Plans and fills a grasps file (not written).
GraspsFile runPlan(const PlanSetup& setup, std::shared_ptr<const ModelFile> model, const std::string& model_path,
                   const PointCloud& cloud, const std::string& cloud_path, const PlanRequest& request);

}  // namespace poegrasp
