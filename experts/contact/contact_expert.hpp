// The contact expert: L_Q(h) = prod_i Q_i(k_i^for(h)), the query densities of a grasp type
// evaluated at the poses of their links (Eq. 21, 23).
#pragma once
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
