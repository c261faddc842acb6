#include "contact_expert.hpp"

#include <algorithm>
#include <cmath>

namespace poegrasp::experts {
namespace {

class PreparedContact : public PreparedExpert {
 public:
  PreparedContact(const PlanningScene& scene, ContactExpertOptions o) : scene_(scene) {
    for (const auto& type : scene.densities) {
      double mx = 0.0;
      for (const auto& q : type) mx = std::max(mx, q.rawWeightSum());
      std::vector<double> offsets;
      for (const auto& q : type) offsets.push_back(o.weight_by_match && mx > 0 ? std::log(q.rawWeightSum() / mx) : 0.0);
      offsets_.push_back(offsets);
    }
    links_ = static_cast<std::size_t>(scene.hand->description().numLinks());
  }
  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false); }
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true); }

 private:
  void run(const ExpertBatch& b, double* out, bool reference) const {
    const auto& dens = scene_.densities[static_cast<std::size_t>(b.type)];
    const auto& off = offsets_[static_cast<std::size_t>(b.type)];
    for (std::size_t k = 0; k < b.size; ++k) {
      const Pose* poses = b.link_poses + k * links_;
      double s = 0.0;
      for (std::size_t i = 0; i < dens.size(); ++i) {
        const Pose& p = poses[static_cast<std::size_t>(dens[i].link())];
        s += off[i] + (reference ? dens[i].logDensityReference(p) : dens[i].logDensity(p));
      }
      out[k] = s;
    }
  }
  const PlanningScene& scene_;
  std::vector<std::vector<double>> offsets_;
  std::size_t links_ = 0;
};

}  // namespace

std::shared_ptr<const PreparedExpert> ContactExpert::prepare(const PlanningScene& scene) const {
  return std::make_shared<PreparedContact>(scene, options_);
}

}  // namespace poegrasp::experts
