#include "configuration_expert.hpp"

#include <vector>

namespace poegrasp::experts {
namespace {

class PreparedConfiguration : public PreparedExpert {
 public:
  explicit PreparedConfiguration(const PlanningScene& scene) : scene_(scene) {}
  void evaluate(const ExpertBatch& b, double* out) const override {
    const ConfigurationModel& c = scene_.model->types[static_cast<std::size_t>(b.type)].configuration;
    for (std::size_t k = 0; k < b.size; ++k) out[k] = c.logDensity(b.grasps[k].joints);
  }
  bool differentiable() const override { return true; }
  void addGradient(const ExpertBatch& b, LinkGradient*, double* joint_grad) const override {
    const ConfigurationModel& c = scene_.model->types[static_cast<std::size_t>(b.type)].configuration;
    const Eigen::VectorXd& q = b.grasps[0].joints;
    // A local buffer, not a thread_local one: a plugin's thread-local state would outlive the
    // library if it were unloaded first (docs/plugins.md, lifetime rules).
    std::vector<double> g(static_cast<std::size_t>(q.size()), 0.0);
    c.logDensityGradient(q.data(), g.data());
    for (std::size_t j = 0; j < g.size(); ++j) joint_grad[j] += g[j];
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
