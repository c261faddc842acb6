// The grasps file written by `poegrasp plan` and read by execute, render and view
// (docs/grasps-format.md): JSON, metres and radians, quaternions as (w, x, y, z).
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "poegrasp/inference/planner.hpp"

namespace poegrasp {

struct GraspsFile {
  static constexpr int kVersion = 1;
  std::string hand;
  std::vector<std::string> joint_names;
  std::uint64_t seed = 0;
  int threads = 1;
  std::string model_path, cloud_path, preset;
  std::string config_yaml;           ///< the resolved config graph
  std::optional<Pose> object_pose;   ///< from the scan's sidecar, when there is one
  std::string object_path;           ///< from the sidecar, when there is one
  double seconds_query = 0, seconds_optimisation = 0, seconds_total = 0;
  std::size_t candidates_final = 0, candidates_collision_free = 0;
  /// Each optimiser of the chain, in order: its time, evaluations and candidates in and out
  /// (`timings.stages`; absent from files written before session 21, then empty).
  std::vector<OptimiserReport> stages;
  std::vector<std::string> type_names;
  /// Raw weight sum of every query density, [type][contact model] (Alg. 1's sum of M_i(r)):
  /// how well the object's curvatures match each contact model.
  std::vector<std::vector<double>> density_weight_sums;
  std::vector<std::size_t> seeds_per_type;  ///< initial candidates of each type, in grasp_types order
  std::vector<PlannedGrasp> grasps;  ///< ranked, best first
};

std::string graspsToJson(const GraspsFile& file);
void saveGrasps(const std::string& path, const GraspsFile& file);
/// InputError naming the file and the problem (not JSON, wrong format/version, missing field).
GraspsFile loadGrasps(const std::string& path);

}  // namespace poegrasp
