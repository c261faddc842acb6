#include "configuration_expert.hpp"

namespace poegrasp::experts {
namespace {

class PreparedConfiguration : public PreparedExpert {
 public:
  explicit PreparedConfiguration(const PlanningScene& scene) : scene_(scene) {}
  void evaluate(const ExpertBatch& b, double* out) const override {
    const ConfigurationModel& c = scene_.model->types[static_cast<std::size_t>(b.type)].configuration;
    for (std::size_t k = 0; k < b.size; ++k) out[k] = c.logDensity(b.grasps[k].joints);
  }
  /// Every kernel, exact (ConfigurationModel::logDensityReference).
  void evaluateReference(const ExpertBatch& b, double* out) const override {
    const ConfigurationModel& c = scene_.model->types[static_cast<std::size_t>(b.type)].configuration;
    for (std::size_t k = 0; k < b.size; ++k) out[k] = c.logDensityReference(b.grasps[k].joints);
  }

 private:
  const PlanningScene& scene_;
};

}  // namespace

std::shared_ptr<const PreparedExpert> ConfigurationExpert::prepare(const PlanningScene& scene) const {
  return std::make_shared<PreparedConfiguration>(scene);
}

}  // namespace poegrasp::experts
