// Grasp inference for a novel object (Sec. 4): query densities (Alg. 1), seed grasps, the
// optimiser chain (Alg. 2 and any local refinement), final ranking by Eq. 26 with table
// collisions removed, and near-duplicates merged so the top of the list shows real alternatives.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/expert/expert.hpp"
#include "poegrasp/inference/objective.hpp"
#include "poegrasp/optimiser/optimiser.hpp"

namespace poegrasp {

struct PlannerOptions {
  QueryDensityOptions query;          ///< K_Q and the query density's bandwidth rule
  int initial_candidates = 50000;     ///< total over all grasp types (Table 1), [1, 10000000]
  /// Seeds shared out by a pilot (not in the paper; 0: every type gets an equal share, as Sec. 4.2
  /// and Table 1). With f > 0, P = round(f initial_candidates) of the initial candidates are drawn
  /// in equal shares first and put through a selection step (keep seed_pilot_keep of them,
  /// Eq. 24-26); each type's share of the other initial_candidates - P follows its count among
  /// those kept, above a floor of seed_floor of an equal share. [0, 1)
  double seed_pilot_fraction = 0.0;
  double seed_pilot_keep = 0.1;       ///< (0, 1]
  double seed_floor = 0.25;           ///< [0, 1]
  ObjectiveOptions objective;
  double cluster_position = 0.01;     ///< m: same-type grasps whose wrists are this close...
  double cluster_angle = 0.2618;      ///< rad: ...and turned less than this are one grasp, [0, pi]
  int max_output = 100;               ///< grasps returned after clustering, [1, 1e7]
  void validate() const;
};

/// One planned grasp as returned: the ranked grasp and its approach path.
struct PlannedGrasp {
  Grasp grasp;
  std::string type_name;
  std::vector<Waypoint> approach;  ///< pre-grasp first, the grasp last
};

struct PlanResult {
  std::vector<PlannedGrasp> grasps;  ///< ranked, best first
  std::size_t candidates_final = 0;  ///< after optimisation, before table filter and clustering
  std::size_t candidates_collision_free = 0;  ///< after the table filter
  double seconds_query = 0.0, seconds_optimisation = 0.0, seconds_total = 0.0;
  std::vector<OptimiserReport> stages;
  std::vector<std::vector<double>> density_weight_sums;  ///< [type][density] raw weight sums
  std::vector<std::size_t> seeds_per_type;  ///< initial candidates of each type (the pilot's included)
};

class Planner : public Component {
 public:
  Planner(std::shared_ptr<const Hand> hand, std::vector<std::shared_ptr<const Expert>> experts,
          std::vector<std::shared_ptr<const Optimiser>> chain, PlannerOptions options);
  ComponentKind kind() const override { return ComponentKind::Planner; }

  const Hand& hand() const { return *hand_; }
  std::shared_ptr<const Hand> handPtr() const { return hand_; }
  const PlannerOptions& options() const { return options_; }
  const std::vector<std::shared_ptr<const Expert>>& experts() const { return experts_; }

  /// Plans grasps of every type of `model` for the object seen as `features`. Same seed, same
  /// result, whatever options.objective.threads is.
  PlanResult plan(std::shared_ptr<const ModelFile> model, const FeatureCloud& features, std::uint64_t seed) const;

  /// Builds the query densities of every type (Alg. 1) into a scene.
  PlanningScene buildScene(std::shared_ptr<const ModelFile> model, const FeatureCloud& features, std::uint64_t seed) const;
  /// Seed grasps (Sec. 4.2): per type, a link uniformly, its pose from its query density, a
  /// configuration from C, the wrist placed so that the link lands on the sampled pose.
  std::vector<Grasp> seedGrasps(const PlanningScene& scene, int total, std::uint64_t seed) const;
  /// The same with counts[g] seeds of type g (counts has one entry per type; a type without a
  /// contact model must get 0). Seed k of the list has id first_id + k and its own random
  /// stream Rng(seed, first_id + k), so seedGrasps(scene, total, seed) is
  /// seedGrasps(scene, equal counts, seed, 0) exactly.
  std::vector<Grasp> seedGrasps(const PlanningScene& scene, const std::vector<std::size_t>& counts, std::uint64_t seed,
                                std::size_t first_id) const;
  /// Every type's share of `total` seeds: equal (Table 1) unless options().seed_pilot_fraction > 0, in
  /// which case the pilot's seeds come first in the list (see PlannerOptions::seed_pilot_fraction).
  std::vector<Grasp> initialCandidates(const PlanningScene& scene, const Objective& objective, std::uint64_t seed) const;
  /// The approach path of a transferred grasp: the demonstration's, relative to its grasp.
  std::vector<Waypoint> approachPath(const GraspTypeModel& type, const Grasp& g) const;

 private:
  std::shared_ptr<const Hand> hand_;
  std::vector<std::shared_ptr<const Expert>> experts_;
  std::vector<std::shared_ptr<const Optimiser>> chain_;
  PlannerOptions options_;
};

/// Merges near-duplicates: walking the ranked list, a grasp is dropped if a better one of the
/// same type is within the position and angle thresholds.
std::vector<Grasp> clusterGrasps(const std::vector<Grasp>& ranked, double position, double angle, std::size_t max_output);

}  // namespace poegrasp
