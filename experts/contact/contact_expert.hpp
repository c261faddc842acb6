// The contact expert: L_Q(h) = prod_i Q_i(k_i^for(h)), the query densities of a grasp type
// evaluated at the poses of their links (Eq. 21, 23).
#pragma once
#include "poegrasp/expert/expert.hpp"

namespace poegrasp::experts {

struct ContactExpertOptions {
  /// Scale each density by its raw weight sum relative to the type's largest (the original's
  /// way of comparing densities within a type, reference-parameters.md). Off: the paper's Eq. 23.
  bool weight_by_match = false;
};

class ContactExpert : public Expert {
 public:
  explicit ContactExpert(ContactExpertOptions options = {}) : options_(options) {}
  ExpertTerm term() const override { return ExpertTerm::Contact; }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const override;

 private:
  ContactExpertOptions options_;
};

}  // namespace poegrasp::experts
