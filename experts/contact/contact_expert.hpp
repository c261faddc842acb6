// The contact expert: L_Q(h) = prod_i Q_i(k_i^for(h)), the query densities of a grasp type
// evaluated at the poses of their links (Eq. 21, 23).
#pragma once
#include <cstdint>

#include "poegrasp/expert/expert.hpp"

namespace poegrasp::experts {

struct ContactExpertOptions {
  /// Scale each density by its raw weight sum relative to the type's largest (the original's
  /// way of comparing densities within a type, reference-parameters.md). Off: the paper's Eq. 23.
  bool weight_by_match = false;
  /// Sum only the k kernels nearest to each link pose (among those within the cut-off), the
  /// paper's suggestion for speed (Sec. 4.2, 8.1) and the original code's k-d radius search with
  /// at most 100 results; 0 sums every kernel within the cut-off (Eq. 21 as written). [0, 1000]
  int max_neighbours = 0;
  /// Approximate search: visit at most this many leaves of each density's tree, nearest bound
  /// first (QueryDensity::logDensityBounded), so the cost per link grows with log K_Q; with a cap,
  /// the k nearest of the kernels found are summed. 0: the exact search (default). The reference
  /// evaluator stays exact, so `poegrasp bench` reports the approximation's largest difference.
  int max_leaves = 0;
  /// Neighbour lists for the exact search (QueryDensity::Neighbourhood): for an optimiser that
  /// evaluates the same candidate slots again (annealing), each link of each slot keeps the
  /// kernels that can be within the cut-off of any pose within this distance (m) and this
  /// rotation (rad) of where the list was made; poses inside skip the tree, a pose outside makes
  /// a new list around itself. The values are those of the plain search, bit for bit; only the
  /// time changes (docs/performance.md). reach 0: no lists. Used only with max_neighbours = 0
  /// and max_leaves = 0.
  double neighbourhood_reach = 0.03;  ///< m, [0, 1]
  double neighbourhood_turn = 0.3;   ///< rad, [0, pi]
  /// The lists' memory: at most this many kernel indices (4 bytes each) over all slots, an equal
  /// share per slot; a list that would take its slot over its share is not kept. [0, 2^31]
  std::int64_t neighbourhood_budget = std::int64_t(64) << 20;
  void validate() const;
};

class ContactExpert : public Expert {
 public:
  explicit ContactExpert(ContactExpertOptions options = {}) : options_(options) { options_.validate(); }
  ExpertTerm term() const override { return ExpertTerm::Contact; }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const override;

 private:
  ContactExpertOptions options_;
};

}  // namespace poegrasp::experts
