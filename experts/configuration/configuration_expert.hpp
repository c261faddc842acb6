// The configuration expert: L_C(h) = C^g(h_c), the hand configuration model of Eq. 16.
#pragma once
#include "poegrasp/expert/expert.hpp"

namespace poegrasp::experts {

class ConfigurationExpert : public Expert {
 public:
  ExpertTerm term() const override { return ExpertTerm::Configuration; }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const override;
};

}  // namespace poegrasp::experts
