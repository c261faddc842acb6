#include "contact_expert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poegrasp/core/error.hpp"
#include "poegrasp/inference/query_density.hpp"

namespace poegrasp::experts {

void ContactExpertOptions::validate() const {
  if (max_neighbours < 0 || max_neighbours > QueryDensity::kMaxNeighbours)
    throw InputError("contact expert 'max_neighbours': must be in [0, " + std::to_string(QueryDensity::kMaxNeighbours) + "]");
  if (max_leaves < 0) throw InputError("contact expert 'max_leaves': must be >= 0 (0: exact search)");
}

namespace {

class PreparedContact : public PreparedExpert {
 public:
  PreparedContact(const PlanningScene& scene, ContactExpertOptions o) : scene_(scene), cap_(o.max_neighbours), leaves_(o.max_leaves) {
    for (const auto& type : scene.densities) {
      double mx = 0.0;
      for (const auto& q : type) mx = std::max(mx, q.rawWeightSum());
      std::vector<double> offsets;
      for (const auto& q : type) offsets.push_back(o.weight_by_match && mx > 0 ? std::log(q.rawWeightSum() / mx) : 0.0);
      // Upper bounds of the links still to come: rest[i] bounds the sum of terms i, i+1, ...
      std::vector<double> rest(type.size() + 1, 0.0);
      for (std::size_t i = type.size(); i-- > 0;) rest[i] = rest[i + 1] + offsets[i] + type[i].maxLog();
      offsets_.push_back(offsets);
      rest_.push_back(rest);
    }
    links_ = static_cast<std::size_t>(scene.hand->description().numLinks());
  }
  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false, nullptr); }
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true, nullptr); }
  double upperBound(int type) const override { return rest_[static_cast<std::size_t>(type)][0]; }
  bool prunes() const override { return true; }
  void evaluateAbove(const ExpertBatch& b, const double* floors, double* out) const override { run(b, out, false, floors); }

 private:
  // With floors: a candidate stops being evaluated once its partial sum plus the bound of the
  // links left is below its floor (log Q_i <= maxLog() for every link: the terms can only fall),
  // and gets -inf; the others add the same links in the same order, so their values are those
  // of evaluate(), bit for bit.
  void run(const ExpertBatch& b, double* out, bool reference, const double* floors) const {
    const auto& dens = scene_.densities[static_cast<std::size_t>(b.type)];
    const auto& off = offsets_[static_cast<std::size_t>(b.type)];
    const auto& rest = rest_[static_cast<std::size_t>(b.type)];
    const double ninf = -std::numeric_limits<double>::infinity();
    auto below = [&](std::size_t k, std::size_t i) {
      // The partial sum and the bound are each rounded (a few ulps of sums of ~100); the slack
      // keeps the test conservative.
      return floors && out[k] + rest[i] + 1e-9 * (1.0 + std::abs(out[k]) + std::abs(rest[i])) < floors[k];
    };
    // Link-major: one query density's kernels (a few hundred kB) stay in cache across the whole
    // batch instead of all of a type's densities being streamed for every candidate. Each
    // candidate still adds its links in ascending order, so the sums are the same as
    // candidate-major ones, bit for bit.
    for (std::size_t k = 0; k < b.size; ++k) {
      out[k] = 0.0;
      if (below(k, 0)) out[k] = ninf;
    }
    for (std::size_t i = 0; i < dens.size(); ++i) {
      const std::size_t link = static_cast<std::size_t>(dens[i].link());
      for (std::size_t k = 0; k < b.size; ++k) {
        if (out[k] == ninf) continue;  // below its floor (never -inf otherwise: log Q_i is finite)
        const Pose& p = b.link_poses[k * links_ + link];
        out[k] += off[i] + (reference    ? dens[i].logDensityReference(p, cap_)
                            : leaves_ > 0 ? dens[i].logDensityBounded(p, cap_, leaves_)
                                          : dens[i].logDensity(p, cap_));
        if (i + 1 < dens.size() && below(k, i + 1)) out[k] = ninf;
      }
    }
  }
  const PlanningScene& scene_;
  std::vector<std::vector<double>> offsets_, rest_;
  std::size_t links_ = 0;
  int cap_ = 0;
  int leaves_ = 0;
};

}  // namespace

std::shared_ptr<const PreparedExpert> ContactExpert::prepare(const PlanningScene& scene) const {
  return std::make_shared<PreparedContact>(scene, options_);
}

}  // namespace poegrasp::experts
