// Everything the experts and optimisers see of one planning problem: the hand, the learned
// models, the test object's cloud and features, and the query densities (Sec. 4.1). Built once
// per plan, then read-only: safe to share between threads.
#pragma once
#include <memory>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/query_density.hpp"
#include "poegrasp/learning/grasp_model.hpp"

namespace poegrasp {

struct PlanningScene {
  std::shared_ptr<const Hand> hand;
  std::shared_ptr<const ModelFile> model;
  FeatureCloud features;  ///< the test object's features
  /// densities[g][i] is the query density of the i-th contact model of grasp type g.
  std::vector<std::vector<QueryDensity>> densities;
  double table_height = 0.0;  ///< the table top, z in the world frame (m)
  /// Threads a component may use while it prepares for this scene (Expert::prepare), as many as
  /// the objective evaluates with (API 5). What it builds must not depend on the number.
  int threads = 1;

  int numTypes() const { return static_cast<int>(densities.size()); }
  /// N_Q^max of Eq. 26: the largest number of query densities of any grasp type.
  int maxDensities() const;
};

}  // namespace poegrasp
